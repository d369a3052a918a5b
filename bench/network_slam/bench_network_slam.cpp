// Benchmark of network_slam on the ACES CARMEN log (Radish) with its relations file:
//   ours:   the network SLAM per node update (IDC scan edges, odometry edges, loop closures,
//           Lu & Milios network solution) and per frame;
//   anchor: MRPT's CICP as scan-to-scan odometry (each scan against the previous one from the
//           odometry guess), per scan;
// both timed in this run (thread CPU time), with the ratio, and both scored against
// aces.relations (mean translational relation error, Kümmerle et al. 2009).
// Usage: bench_network_slam [--log FILE --relations FILE] [--out DIR] [--fov DEG]
//                           [--pairs [--pairs-dump FILE]] [key=value ...]
//   key=value: network_slam parameters (e.g. matcher=icp solver=mrpt_spa node_distance=0.3)
//   --pairs:   instead, the pairwise accuracy of IDC and CICP on the local relations
//   --out DIR: write both trajectories (TUM), the graph, its PNG and the relation errors
#include "carmen_source/carmen_frames.h"
#include "network_slam/graph_image.h"
#include "network_slam/options.h"
#include "network_slam/scan.h"

#include <strata/evaluation.h>
#include <strata/frame.h>

#include <mrpt/core/bits_math.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/slam/CICP.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

using namespace strata;
using namespace strata::network_slam;

namespace {

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timing {
  double total = 0, max = 0;
  std::size_t n = 0;
  void add(double s) {
    total += s;
    max = std::max(max, s);
    ++n;
  }
  double meanMs() const { return n ? 1e3 * total / static_cast<double>(n) : 0.0; }
  double maxMs() const { return 1e3 * max; }
};

struct FrameData {
  mrpt::Clock::time_point time;
  mrpt::obs::CObservation2DRangeScan::Ptr scan;
  std::optional<mrpt::poses::CPose2D> increment;
};

}  // namespace

int main(int argc, char** argv) {
  std::string dir = std::string(BENCH_SHARED_DATASETS) + "/radish";
  std::string log = dir + "/aces.clf.bz2", relationsPath = dir + "/aces.relations", out;
  std::map<std::string, std::string> overrides;
  bool pairs = false;
  // ACES's 180 beams span 180° (1.0056° apart): the matcher's rotation agrees with the relations
  // only then (see the README of this benchmark); the reader's field of view for an even beam
  // count N is F with beams F/N apart, so F = 180° * 180/179.
  double fovDeg = 180.0 * 180.0 / 179.0;
  std::string pairsDump;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--log" && i + 1 < argc)
      log = argv[++i];
    else if (a == "--relations" && i + 1 < argc)
      relationsPath = argv[++i];
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--pairs")
      pairs = true;
    else if (a == "--pairs-dump" && i + 1 < argc)
      pairsDump = argv[++i];
    else if (a == "--fov" && i + 1 < argc)
      fovDeg = std::atof(argv[++i]);
    else if (a.find('=') != std::string::npos)
      overrides[a.substr(0, a.find('='))] = a.substr(a.find('=') + 1);
    else {
      std::fprintf(stderr,
                   "usage: %s [--log F --relations F] [--out DIR] [--fov DEG] [--pairs "
                   "[--pairs-dump F]] [key=value ...]\n",
                   argv[0]);
      return 2;
    }
  }
  if (!std::filesystem::exists(log) || !std::filesystem::exists(relationsPath)) {
    std::printf("SKIP: %s or %s not found (../shared/datasets is not here)\n", log.c_str(),
                relationsPath.c_str());
    return 0;
  }
  Options options;
  try {
    options = defaultOptions(overrides);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bad parameter: %s\n", e.what());
    return 2;
  }

  // Read the whole log first so that neither side is timed reading it.
  carmen_source::CarmenFrameOptions co;
  co.scan.fov = mrpt::DEG2RAD(fovDeg);
  co.scan.maxRange = 49.99;  // ACES writes no return as 50 m
  carmen_source::CarmenFrameReader reader(log, co);
  std::vector<FrameData> frames;
  Frame f;
  while (reader.next(f)) {
    FrameData d;
    d.time = f.timestamp;
    d.scan = f.find<mrpt::obs::CObservation2DRangeScan>();
    if (f.odometryIncrement) d.increment = mrpt::poses::CPose2D(f.odometryIncrement->mean);
    frames.push_back(d);
    f = Frame();
  }
  const auto relations = loadRelations(relationsPath);
  std::printf("ACES: %zu frames, %zu relations\n", frames.size(), relations.size());

  if (pairs) {
    // Pairwise accuracy of the matchers on the local relations (scans < 30 s apart): the scan
    // at t2 matched against the scan at t1 from the odometry guess.
    std::map<double, std::size_t> byTime;
    for (std::size_t i = 0; i < frames.size(); ++i) byTime[toSeconds(frames[i].time)] = i;
    std::vector<mrpt::poses::CPose2D> odometry(frames.size());
    for (std::size_t i = 1; i < frames.size(); ++i)
      odometry[i] =
          odometry[i - 1] + (frames[i].increment ? *frames[i].increment : mrpt::poses::CPose2D());
    FILE* dump = pairsDump.empty() ? nullptr : std::fopen(pairsDump.c_str(), "w");
    for (const MatcherKind kind : {MatcherKind::Idc, MatcherKind::Cicp}) {
      Options o = options;
      o.matcher = kind;
      const auto matcher = makeMatcher(o);
      double sumT = 0, sumR = 0, cpu = 0;
      std::size_t n = 0, failed = 0;
      for (const auto& rel : relations) {
        if (std::abs(rel.t2 - rel.t1) >= 30) continue;
        auto a = byTime.lower_bound(rel.t1 - 1e-4), b = byTime.lower_bound(rel.t2 - 1e-4);
        if (a == byTime.end() || b == byTime.end()) continue;
        const ReferenceScan ref(makeScan(*frames[a->second].scan, o.filter));
        const Scan2D scan = makeScan(*frames[b->second].scan, o.filter);
        const double t0 = cpuSeconds();
        const MatchResult r = matcher->match(ref, scan, odometry[b->second] - odometry[a->second]);
        cpu += cpuSeconds() - t0;
        if (!r.ok) ++failed;
        const mrpt::poses::CPose3D e = mrpt::poses::CPose3D(r.pose) - rel.delta;
        if (dump)
          std::fprintf(dump, "P %d %.6f %.6f %.5f %.5f %.5f %.5f %.5f %.5f %.3f %.4f\n",
                       static_cast<int>(kind), rel.t1, rel.t2, rel.delta.x(), rel.delta.y(),
                       rel.delta.yaw(), r.pose.x(), r.pose.y(), r.pose.phi(), r.inlierFraction,
                       r.meanResidual);
        sumT += std::hypot(e.x(), e.y());
        sumR += std::abs(e.yaw());
        ++n;
      }
      std::printf(
          "pairwise %s on %zu local relations: translation error mean %.4f m, rotation "
          "%.3f deg, %zu not ok, %.3f ms per match\n",
          kind == MatcherKind::Idc ? "IDC " : "CICP", n, sumT / n, mrpt::RAD2DEG(sumR / n), failed,
          1e3 * cpu / n);
    }
    if (dump) std::fclose(dump);
    return 0;
  }

  // Ours.
  auto slam = makeSlam(options);
  Timing perNode, perFrame;
  std::vector<Scan2D> scans(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].scan) scans[i] = makeScan(*frames[i].scan, options.filter);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double t0 = cpuSeconds();
    const auto o = slam->process(frames[i].scan ? &scans[i] : nullptr, frames[i].increment);
    const double dt = cpuSeconds() - t0;
    perFrame.add(dt);
    if (o.node) perNode.add(dt);
  }
  const double tf0 = cpuSeconds();
  slam->finalize();
  const double finalSeconds = cpuSeconds() - tf0;
  std::vector<StampedPose> estimate;
  for (std::size_t i = 0; i < frames.size(); ++i)
    estimate.push_back({toSeconds(frames[i].time), mrpt::poses::CPose3D(slam->framePose(i))});
  const RelationResult ours = relationError(estimate, relations);

  // Anchor: MRPT CICP scan-to-scan odometry.
  mrpt::slam::CICP icp;
  icp.options = options.cicp.icp;
  icp.options.skip_cov_calculation = true;
  Timing perScan;
  std::vector<StampedPose> anchor;
  mrpt::poses::CPose2D pose, odomSince;
  mrpt::maps::CSimplePointsMap previous, current;
  bool havePrevious = false;
  for (const auto& fr : frames) {
    if (fr.increment) odomSince = odomSince + *fr.increment;
    if (!fr.scan) {
      anchor.push_back({toSeconds(fr.time), mrpt::poses::CPose3D(pose + odomSince)});
      continue;
    }
    const double t0 = cpuSeconds();
    const Scan2D s = makeScan(*fr.scan, options.filter);
    current.clear();
    for (const auto& p : s.points)
      current.insertPointFast(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
    current.mark_as_modified();
    if (havePrevious) {
      mrpt::slam::CICP::TReturnInfo info;
      const auto pdf = icp.Align(&previous, &current, odomSince, info);
      pose = pose + (info.goodness > 0.5 ? pdf->getMeanVal() : odomSince);
    }
    std::swap(previous, current);
    havePrevious = true;
    odomSince = mrpt::poses::CPose2D();
    perScan.add(cpuSeconds() - t0);
    anchor.push_back({toSeconds(fr.time), mrpt::poses::CPose3D(pose)});
  }
  const RelationResult anchorErr = relationError(anchor, relations);

  const auto& st = slam->statistics();
  const auto& g = slam->graph();
  std::printf(
      "\nnetwork_slam (%s, %s): %zu nodes, %zu edges (%zu odometry, %zu scan, %zu loop "
      "closures), %zu optimisations\n",
      options.matcher == MatcherKind::Idc ? "IDC" : "CICP",
      options.slam.solver.kind == SolverKind::LuMilios ? "Lu-Milios" : "MRPT SPA", g.nodes().size(),
      g.edges().size(), g.countEdges(EdgeKind::Odometry), g.countEdges(EdgeKind::Scan),
      g.countEdges(EdgeKind::LoopClosure), st.optimisations);
  std::printf("  frame matches accepted %zu/%zu, neighbour %zu/%zu, loop candidates %zu\n",
              st.frameMatchesAccepted, st.frameMatches, st.neighbourMatchesAccepted,
              st.neighbourMatches, st.loopCandidates);
  std::printf(
      "  wide-basin searches %zu (%.1f %% of the nodes; %zu not distinct, %zu ridges; %zu "
      "closures, %zu of them ridge closures), mean %.2f ms, max %.2f ms (CPU)\n",
      st.wideSearches,
      g.nodes().empty() ? 0.0 : 100.0 * st.wideSearches / static_cast<double>(g.nodes().size()),
      st.wideAmbiguous, st.wideRidges, st.wideClosures, st.wideRidgeClosures,
      st.wideSearches ? 1e3 * st.wideSeconds / static_cast<double>(st.wideSearches) : 0.0,
      1e3 * st.wideMaxSeconds);
  std::printf("  optimisation: total %.1f ms, mean %.2f ms, max %.2f ms (CPU); final %.1f ms\n",
              1e3 * st.optimisationSeconds,
              st.optimisations ? 1e3 * st.optimisationSeconds / st.optimisations : 0.0,
              1e3 * st.optimisationMaxSeconds, 1e3 * finalSeconds);
  std::printf("\n%-44s %12s %12s\n", "", "mean [ms]", "max [ms]");
  std::printf("%-44s %12.3f %12.3f\n", "network_slam per node update (ours)", perNode.meanMs(),
              perNode.maxMs());
  std::printf("%-44s %12.3f %12.3f\n", "network_slam per frame (ours)", perFrame.meanMs(),
              perFrame.maxMs());
  std::printf("%-44s %12.3f %12.3f\n", "MRPT CICP scan-to-scan odometry per scan", perScan.meanMs(),
              perScan.maxMs());
  std::printf("ratio per node update / CICP per scan: mean %.2f, max %.2f\n",
              perNode.meanMs() / perScan.meanMs(), perNode.maxMs() / perScan.maxMs());
  std::printf("ratio per frame / CICP per scan: mean %.2f\n", perFrame.meanMs() / perScan.meanMs());
  std::printf("\nrelation error vs aces.relations (%zu used, %zu skipped):\n", ours.used,
              ours.skipped);
  std::printf(
      "  network_slam:        translation mean %.4f m std %.4f m max %.3f m; rotation mean "
      "%.3f deg\n",
      ours.translation.mean, ours.translation.stddev, ours.translation.max,
      mrpt::RAD2DEG(ours.rotation.mean));
  std::printf(
      "  CICP scan-to-scan:   translation mean %.4f m std %.4f m max %.3f m; rotation mean "
      "%.3f deg\n",
      anchorErr.translation.mean, anchorErr.translation.stddev, anchorErr.translation.max,
      mrpt::RAD2DEG(anchorErr.rotation.mean));
  // The relations split by the time between their two scans: local ones (< 30 s) measure the
  // scan matching, the others (revisits) the loop closures.
  auto split = [&](const RelationResult& r, const char* name) {
    double sumLocal = 0, sumRevisit = 0;
    std::size_t nLocal = 0, nRevisit = 0, k = 0;
    for (const auto& rel : relations) {
      if (k >= r.translationErrors.size()) break;
      // relationError() lists the errors of used relations in input order; all are used here.
      const double e = r.translationErrors[k++];
      if (std::abs(rel.t2 - rel.t1) < 30) {
        sumLocal += e;
        ++nLocal;
      } else {
        sumRevisit += e;
        ++nRevisit;
      }
    }
    std::printf("  %-20s local (< 30 s apart, %zu): mean %.4f m; revisits (%zu): mean %.4f m\n",
                name, nLocal, nLocal ? sumLocal / nLocal : 0.0, nRevisit,
                nRevisit ? sumRevisit / nRevisit : 0.0);
  };
  if (ours.skipped == 0) split(ours, "network_slam:");
  if (anchorErr.skipped == 0) split(anchorErr, "CICP scan-to-scan:");
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    saveTum(out + "/network_slam.tum", estimate);
    saveTum(out + "/cicp_odometry.tum", anchor);
    g.toMrpt().saveToTextFile(out + "/graph.graph");
    drawGraph(g, slam->nodeScans(), GraphImageOptions{}).saveToFile(out + "/graph.png");
    FILE* fe = std::fopen((out + "/relation_errors.txt").c_str(), "w");
    if (fe) {
      for (std::size_t i = 0; i < ours.translationErrors.size(); ++i)
        std::fprintf(fe, "%zu %.6f %.6f\n", i, ours.translationErrors[i], ours.rotationErrors[i]);
      std::fclose(fe);
    }
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}
