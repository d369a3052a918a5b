// model_localizer against the indoor paper's Table I (the anchor) on the simulated office:
// 140 test positions (office_test.rawlog.gz from datasets/worlds/generate_rawlogs.sh), model
// files of the office (by default built from the world's true walls and furniture with
// simulator-rendered textures; --model DIR reads a modelling run's instead), every Table I row
// computed from one run, printed beside the paper's figures with the ratio.
//
//   bench_model_localizer [--rawlog FILE] [--model DIR] [--stereo sgbm|truth|none]
//                         [--out DIR] [--texture-render N] [--set key=value]...
#include "model_localizer/localizer_core.h"
#include "model_localizer/model_files.h"
#include "model_localizer/plugin.h"
#include "office_model.h"

#include "rawlog_source/rawlog_reader.h"
#include "sim_world/world_parser.h"

#if BENCH_HAVE_OMNISTEREO_POINTS
#include "omnistereo_points/disparity.h"
#include "omnistereo_points/image_input.h"
#include "omnistereo_points/range_scan_output.h"
#include "omnistereo_points/triangulation.h"
#endif

#include <strata/camera_models.h>
#include <strata/errors.h>
#include <strata/testing.h>

#include <mrpt/obs/CObservationStereoImages.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

namespace ml = strata::model_localizer;
namespace sw = strata::sim_world;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct PaperRow {
  std::size_t candidates, kept, correctGeometry, correctTexture;
  double success;
};
// Indoor paper, Table I (140 test positions).
const PaperRow kPaper[] = {
    {50, 5, 89, 84, 60}, {50, 10, 114, 104, 74}, {100, 10, 119, 112, 80}, {100, 20, 128, 122, 87}};

}  // namespace

int main(int argc, char** argv) {
  std::string rawlog =
      std::string(BENCH_SOURCE_DIR) + "/datasets/worlds/generated/office_test.rawlog.gz";
  std::string modelDir, out = "/tmp/bench_model_localizer";
#if BENCH_HAVE_OMNISTEREO_POINTS
  std::string stereo = "sgbm";
#else
  std::string stereo = "truth";
#endif
  int textureRender = 64;
  std::map<std::string, std::string> params;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--rawlog")
      rawlog = value();
    else if (a == "--model")
      modelDir = value();
    else if (a == "--stereo")
      stereo = value();
    else if (a == "--out")
      out = value();
    else if (a == "--texture-render")
      textureRender = std::stoi(value());
    else if (a == "--set") {
      const std::string kv = value();
      const auto eq = kv.find('=');
      if (eq == std::string::npos) {
        std::cerr << "--set expects key=value\n";
        return 2;
      }
      params[kv.substr(0, eq)] = kv.substr(eq + 1);
    } else {
      std::cerr << "usage: bench_model_localizer [--rawlog FILE] [--model DIR] "
                   "[--stereo sgbm|truth|none] [--out DIR] [--texture-render N] [--set k=v]...\n";
      return 2;
    }
  }
#if !BENCH_HAVE_OMNISTEREO_POINTS
  if (stereo == "sgbm") {
    std::cerr << "--stereo sgbm needs plugins/omnistereo_points (not built)\n";
    return 2;
  }
#endif
  if (!std::filesystem::exists(rawlog)) {
    std::cerr << "no rawlog " << rawlog
              << " (run datasets/worlds/generate_rawlogs.sh BUILD_DIR OUT_DIR office_test)\n";
    return 2;
  }
  try {
    const auto t0 = Clock::now();
    auto scene = std::make_shared<const sw::Scene>(
        sw::loadWorld(std::string(BENCH_SOURCE_DIR) + "/datasets/worlds/office.world"));
    double modelSeconds = 0;
    if (modelDir.empty()) {
      ml::testing::TrueModelOptions mo;
      mo.textureRenderSize = textureRender;
      ml::Model model;
      model.segments = ml::testing::trueSegments(*scene, mo);
      model.candidates = ml::testing::routeCandidates(scene->world(), "acquisition");
      modelDir = out + "/model";
      std::filesystem::create_directories(modelDir);
      ml::writeModel(modelDir, model);
      modelSeconds = seconds(t0);
      std::printf("model: %zu true segments, %zu candidates -> %s (%.1f s)\n",
                  model.segments.size(), model.candidates.size(), modelDir.c_str(), modelSeconds);
    }
    params["model_dir"] = modelDir;
    if (stereo == "none") params["use_stereo"] = "false";
    strata::testing::Harness<ml::ModelLocalizer> h(params, nullptr, "localizer");

#if BENCH_HAVE_OMNISTEREO_POINTS
    namespace osp = strata::omnistereo_points;
    std::unique_ptr<osp::DisparityMatcher> matcher;
    if (stereo == "sgbm") matcher = std::make_unique<osp::DisparityMatcher>(osp::MatcherParams{});
#endif
    strata::rawlog_source::RawlogReader reader(rawlog);
    strata::Frame f;
    std::size_t n = 0;
    double stereoSeconds = 0;
    const auto tRun = Clock::now();
    const std::clock_t cpu0 = std::clock();
    while (true) {
      f = strata::Frame{};
      f.index = n;
      if (!reader.next(f)) break;
      const auto ts = Clock::now();
      auto pair = f.find<mrpt::obs::CObservationStereoImages>();
      if (pair && stereo != "none") {
        const auto rig = strata::decodeRig(*pair);
        if (!rig)
          throw strata::DataError(f.sourceRecord, n, "no omnistereo rig in the stereo pair");
        if (stereo == "truth") {
          if (!f.groundTruth) throw strata::DataError(f.sourceRecord, n, "no ground truth");
          f.observations.insert(
              ml::testing::truthStereoPoints(*scene, *f.groundTruth, *rig, 0.3, 100 + n, 2));
        }
#if BENCH_HAVE_OMNISTEREO_POINTS
        if (stereo == "sgbm") {
          const cv::Mat up = osp::toGray(pair->imageLeft), lo = osp::toGray(pair->imageRight);
          const cv::Mat disp = matcher->compute(up, lo);
          osp::TriangulationParams tp;
          tp.maxRange = 60.0;
          const osp::TriangulatedImage tri = osp::triangulate(*rig, disp, tp);
          osp::RangeScanOptions ro;
          ro.timestamp = pair->timestamp;
          ro.sensorPose = mrpt::poses::CPose3D(rig->upperCenter().x, rig->upperCenter().y,
                                               rig->upperCenter().z, 0, 0, 0);
          ro.camera = rig->camera;
          f.observations.insert(osp::toRangeScan(tri, ro));
        }
#endif
      }
      stereoSeconds += seconds(ts);
      h.plugin().process(f);
      ++n;
    }
    const double runSeconds = seconds(tRun);
    const double cpuSeconds = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    h.finish();
    const auto rows = h.plugin().table();
    std::printf("\n%zu test frames of %s; stereo points: %s; outputs in %s\n", n, rawlog.c_str(),
                stereo.c_str(), h.outputDir().c_str());
    std::printf(
        "time (wall): %.1f s localization (%.0f ms/frame), %.1f s stereo points, %.1f s "
        "model; CPU of the frame loop (stereo included) %.1f s\n",
        runSeconds - stereoSeconds,
        1e3 * (runSeconds - stereoSeconds) / std::max<std::size_t>(n, 1), stereoSeconds,
        modelSeconds, cpuSeconds);
    std::printf("\n%-10s | %-24s | %-24s | %-26s | %s\n", "row", "correct geometry",
                "correct texture", "success rate % (ratio)", "geometry-only %");
    std::printf("%-10s | %-24s | %-24s | %-26s | %s\n", "cand/kept", "paper  ours", "paper  ours",
                "paper  ours  ours/paper", "ours");
    for (const strata::TableRow& r : rows) {
      const PaperRow* p = nullptr;
      for (const PaperRow& q : kPaper)
        if (q.candidates == r.spec.candidates && q.kept == r.spec.kept) p = &q;
      char name[32];
      std::snprintf(name, sizeof name, "%zu/%zu", r.spec.candidates, r.spec.kept);
      if (!r.available) {
        std::printf("%-10s | not available (fewer candidates)\n", name);
        continue;
      }
      if (p)
        std::printf(
            "%-10s | %5zu  %5zu/%-10zu | %5zu  %5zu/%-10zu | %5.0f  %5.1f  %6.3f       | %5.1f\n",
            name, p->correctGeometry, r.correctGeometry, r.testData, p->correctTexture,
            r.correctTexture, r.testData, p->success, r.successRate, r.successRate / p->success,
            r.geometryOnlyRate);
      else
        std::printf("%-10s | %5s  %5zu/%-10zu | %5s  %5zu/%-10zu | %5s  %5.1f  %6s       | %5.1f\n",
                    name, "-", r.correctGeometry, r.testData, "-", r.correctTexture, r.testData,
                    "-", r.successRate, "-", r.geometryOnlyRate);
    }
    // The same scores judged more strictly than the paper (its 1.5 m admits candidates ~7
    // acquisition positions away): the chosen candidate within 0.5 m and 0.3 m.
    for (double strict : {0.5, 0.3}) {
      std::printf("\nstricter: correct within %.1f m (paper: 1.5 m)\n", strict);
      const std::size_t total = h.plugin().core().model().candidates.size();
      std::vector<strata::TableRowSpec> specs;
      for (const strata::TableRow& r : rows) specs.push_back(r.spec);
      for (const strata::TableRow& r :
           strata::computeTable1(h.plugin().scores(), total, specs, strict))
        if (r.available)
          std::printf(
              "%3zu/%-3zu  correct geometry %3zu, texture %3zu / %zu: success %.1f %%, "
              "geometry only %.1f %%\n",
              r.spec.candidates, r.spec.kept, r.correctGeometry, r.correctTexture, r.testData,
              r.successRate, r.geometryOnlyRate);
    }
    const auto rep = h.plugin().report();
    std::printf("\nlocalizer's own configuration: success %.1f %% of %g frames with truth\n",
                rep.numbers.at("success_rate_pct"), rep.numbers.at("frames_with_truth"));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_model_localizer: " << e.what() << "\n";
    return 1;
  }
}
