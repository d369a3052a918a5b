// Perception of one ~65,000-point 3D scan (urban paper, Sec. II: segmentation, object/ground
// classification, virtual landmark and obstacle scans), single thread, beside the 4.8 s the
// paper's scanner (SICK LMS 291 on a ScanDrive, 360 deg x 90 deg at 1 x 0.5 deg) needs to
// acquire it. With --rawlog, also every organised 3D scan of recorded rawlogs, timed like the
// plugin's frame: input adapter, eqs. 1-2 and the landmark/obstacle steps, the two 2D scans.
// Run: build/bin/bench_virtual_scans [repetitions] [--rawlog FILE]...
//   e.g. the Hannover1 scans (docs/scan-import.md), written as a rawlog by
//   build/bin/strata convert ../shared/datasets/hannover1 -o /tmp/hannover1.rawlog
//       --set "source.pose_correction=0 0 0 20.8 0 0"
#include "rawlog_source/rawlog_reader.h"
#include "synthetic_scene.h"
#include "virtual_scans/object_classification.h"
#include "virtual_scans/perception.h"
#include "virtual_scans/scan_adapter.h"
#include "virtual_scans/scan_output.h"

#ifdef STRATA_VS_BENCH_CAMPUS
#include "sim_world/rotating_laser.h"
#include "sim_world/route.h"
#include "sim_world/scene.h"
#include "sim_world/world_parser.h"
#endif

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

using namespace strata::virtual_scans;
using Clock = std::chrono::steady_clock;

namespace {
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
/// CPU time of this thread (ms): the machine is shared, so wall time includes preemption.
double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Figures {
  std::size_t rows = 0, cols = 0, returns = 0, segments = 0, objects = 0, landmarks = 0,
              obstacles = 0;
  double cpu = 0, total = 0, totalMin = 0, edges = 0, seg = 0, cls = 0, land = 0, obst = 0,
         brute = 0, adapter = 0;
};

Figures runScenario(const mrpt::obs::CObservation3DRangeScan::Ptr& obs, int reps) {
  ScanAdapter adapter;
  RangeImage image;
  AdapterInfo info;
  adapter.convert(*obs, image, info);
  Perception perception;  // the plugin's default parameters
  PerceptionResult result;
  perception.run(image, result);  // warm-up: sizes every buffer once
  std::vector<double> total, edges, seg, cls, land, obst, adapt, cpu;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    adapter.convert(*obs, image, info);
    const auto t1 = Clock::now();
    const double c0 = threadCpuMs();
    perception.run(image, result);
    cpu.push_back(threadCpuMs() - c0);
    adapt.push_back(ms(t0, t1));
    total.push_back(result.times.total());
    edges.push_back(result.times.edges);
    seg.push_back(result.times.segmentation);
    cls.push_back(result.times.classification);
    land.push_back(result.times.landmarks);
    obst.push_back(result.times.obstacles);
  }
  std::vector<std::uint8_t> slow;
  const auto b0 = Clock::now();
  classifyObjectsBruteForce(image, perception.params().classification, slow);
  Figures f;
  f.brute = ms(b0, Clock::now());
  f.rows = image.rows;
  f.cols = image.cols;
  f.returns = result.validPoints;
  f.segments = result.segmentation.segments;
  f.objects = result.objectPoints;
  f.landmarks = result.landmarks.count();
  f.obstacles = result.obstacles.count();
  f.cpu = median(cpu);
  f.total = median(total);
  f.totalMin = *std::min_element(total.begin(), total.end());
  f.edges = median(edges);
  f.seg = median(seg);
  f.cls = median(cls);
  f.land = median(land);
  f.obst = median(obst);
  f.adapter = median(adapt);
  return f;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

/// Every organised 3D scan of a rawlog, each timed `reps` times (CPU time of this thread) as the
/// plugin's frame with its default parameters; the per-scan medians summarised over the scans.
bool runRecording(const std::string& path, int reps) {
  strata::rawlog_source::RawlogReader reader(path);
  ScanAdapter adapter;
  Perception perception;
  RangeImage image;
  AdapterInfo info;
  PerceptionResult result;
  std::vector<double> adapterMs, perceptionMs, outputMs, totalMs, landmarks, obstacles;
  strata::Frame frame;
  while (reader.next(frame)) {
    mrpt::obs::CObservation3DRangeScan::Ptr obs;
    for (const auto& o : frame.observations)
      if ((obs = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(o))) break;
    frame = strata::Frame();
    if (!obs) continue;
    std::vector<double> a, p, o;
    for (int r = 0; r < reps; ++r) {
      const double c0 = threadCpuMs();
      adapter.convert(*obs, image, info);
      const double c1 = threadCpuMs();
      perception.run(image, result);
      const double c2 = threadCpuMs();
      ScanOutputOptions so;
      so.timestamp = obs->timestamp;
      so.keepNearest = false;
      const auto landmarkScan = toRangeScan(image, result.landmarks, so);
      so.keepNearest = true;
      const auto obstacleScan = toRangeScan(image, result.obstacles, so);
      const double c3 = threadCpuMs();
      a.push_back(c1 - c0);
      p.push_back(c2 - c1);
      o.push_back(c3 - c2);
    }
    adapterMs.push_back(median(a));
    perceptionMs.push_back(median(p));
    outputMs.push_back(median(o));
    totalMs.push_back(adapterMs.back() + perceptionMs.back() + outputMs.back());
    landmarks.push_back(static_cast<double>(result.landmarks.count()));
    obstacles.push_back(static_cast<double>(result.obstacles.count()));
  }
  std::printf("\n[%s] %zu organised 3D scans, %d repetitions each, 1 thread, CPU time\n",
              path.c_str(), totalMs.size(), reps);
  if (totalMs.empty()) {
    std::printf("  no CObservation3DRangeScan with a range image\n");
    return false;
  }
  auto row = [](const char* what, const std::vector<double>& v) {
    std::printf("  %-46s median %7.3f  p90 %7.3f  max %7.3f\n", what, median(v), percentile(v, 0.9),
                *std::max_element(v.begin(), v.end()));
  };
  row("input adapter (ms)", adapterMs);
  row("perception: eqs. 1-2, landmark/obstacle (ms)", perceptionMs);
  row("the two 2D scans (ms)", outputMs);
  row("the plugin's frame (ms)", totalMs);
  row("landmark rays per scan", landmarks);
  row("obstacle rays per scan", obstacles);
  const double worst = *std::max_element(perceptionMs.begin(), perceptionMs.end());
  std::printf("  %-46s %7.3f ms   (goal < 5 ms: %s)\n", "ours: perception, slowest scan", worst,
              worst < 5.0 ? "met" : "NOT met");
  std::printf("  %-46s %7.0f x\n", "ratio acquisition / perception (median)",
              4800.0 / median(perceptionMs));
  return worst < 5.0;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 200;
  std::vector<std::string> recordings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--rawlog" && i + 1 < argc)
      recordings.push_back(argv[++i]);
    else if (std::atoi(argv[i]) > 0)
      reps = std::atoi(argv[i]);
    else {
      std::fprintf(stderr, "usage: bench_virtual_scans [repetitions] [--rawlog FILE]...\n");
      return 2;
    }
  }
  const double anchor = 4800.0;  // ms: the paper's acquisition time of one scan (Sec. IV)
  // The open street (sky above: about 70 % of the rays return) and the same street closed in by
  // 30 m facades, so that all 65,160 rays return, as the paper's "65000 range measurements".
  synth::Scene open = synth::urbanScene();
  synth::Scene closed = open;
  closed.addBox({-20.5, -20.5, 0.0}, {20.5, -20.0, 30.0}, synth::kWall);
  closed.addBox({-20.5, 20.0, 0.0}, {20.5, 20.5, 30.0}, synth::kWall);
  closed.addBox({-20.5, -20.5, 0.0}, {-20.0, 20.5, 30.0}, synth::kWall);
  closed.addBox({20.0, -20.5, 0.0}, {20.5, 20.5, 30.0}, synth::kWall);
  synth::SensorConfig cfg;
  cfg.noiseSigma = 0.01;
  std::vector<std::pair<std::string, mrpt::obs::CObservation3DRangeScan::Ptr>> scans = {
      {"open street (tests' synthetic scene)", synth::renderObservation(open, cfg, true, true)},
      {"enclosed street (tests' synthetic scene)",
       synth::renderObservation(closed, cfg, true, true)}};
#ifdef STRATA_VS_BENCH_CAMPUS
  {  // sim_world's campus (the simulated world), first acquisition position
    namespace sw = strata::sim_world;
    const sw::Scene campus(sw::loadWorld(STRATA_VS_CAMPUS_WORLD));
    const auto pos = sw::samplePositions(*campus.world().route("acquisition"));
    const auto robot = sw::robotPoseOnGround(campus.world(), pos[0].x, pos[0].y, pos[0].yaw);
    scans.emplace_back(
        "campus.world, position 0 (sim_world)",
        sw::simulateRotatingScan(campus, robot, sw::RotatingLaserConfig{}, 1000, mrpt::Clock::now())
            .obs);
  }
#endif
  std::printf("virtual_scans benchmark: perception of one 3D scan, %d repetitions, 1 thread\n",
              reps);
  bool met = true;
  for (const auto& [name, obs] : scans) {
    const Figures f = runScenario(obs, reps);
    std::printf("\n[%s] %zu x %zu range image, %zu returns\n", name.c_str(), f.rows, f.cols,
                f.returns);
    std::printf("  result: %zu segments, %zu object points, %zu landmark rays, %zu obstacle rays\n",
                f.segments, f.objects, f.landmarks, f.obstacles);
    std::printf(
        "  median per stage (ms): edges (eq. 1) %.3f | segmentation %.3f | "
        "classification (eq. 2) %.3f | landmark scan %.3f | obstacle scan %.3f\n",
        f.edges, f.seg, f.cls, f.land, f.obst);
    std::printf("  eq. 2 pair by pair (O(rows^2) per column), for comparison: %.3f ms\n", f.brute);
    std::printf(
        "  input adapter (CObservation3DRangeScan -> range image, outside the goal): "
        "%.3f ms\n",
        f.adapter);
    std::printf("  %-42s %10.1f ms\n", "anchor: paper's acquisition of one scan", anchor);
    std::printf("  %-42s %10.3f ms   (goal < 5 ms: %s)\n", "ours: perception, median CPU time",
                f.cpu, f.cpu < 5.0 ? "met" : "NOT met");
    std::printf("  %-42s %10.3f ms\n", "ours: perception, median wall time", f.total);
    std::printf("  %-42s %10.3f ms\n", "ours: perception, fastest wall time", f.totalMin);
    std::printf("  %-42s %10.0f x\n", "ratio acquisition / perception (CPU)", anchor / f.cpu);
    met = met && f.cpu < 5.0;
  }
  for (const auto& path : recordings) met = runRecording(path, std::max(1, reps / 20)) && met;
  return met ? 0 : 1;
}
