// virtual_scans in real pipelines through the `strata` command: the simulated campus
// (sim_rotating_laser -> virtual_scans) and the real 3DTK uos scans (uos_source ->
// virtual_scans, from ../shared/datasets; skipped when absent). Checks the run succeeds, the
// per-frame figures in run.json, and the pictures written in save().
#include "strata_test_support.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using strata::test::readFile;
using strata::test::reportNumber;

struct RunResult {
  int exitCode = -1;
  std::string json;
  fs::path dir;
};

RunResult runConfig(const std::string& name, const std::string& ini) {
  const fs::path dir =
      fs::temp_directory_path() / ("strata-vs-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path config = dir / (name + ".ini");
  std::ofstream(config) << ini;
  const std::string cmd = std::string(STRATA_CLI) + " run " + config.string() + " -o " +
                          (dir / "run").string() + " > " + (dir / "log.txt").string() + " 2>&1";
  RunResult r;
  const int status = std::system(cmd.c_str());
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.json = readFile(dir / "run" / "run.json");
  r.dir = dir;
  return r;
}

TEST(VirtualScansPipeline, SimulatedCampus) {
  const RunResult r = runConfig("campus", std::string(R"([pipeline]
sources = sim
sensors = perception

[sim]
plugin = sim_rotating_laser
world = )") + STRATA_SOURCE_DIR + R"(/datasets/worlds/campus.world
first_position = 0
last_position = 3

[perception]
plugin = virtual_scans
debug_frames = 2
)");
  ASSERT_EQ(r.exitCode, 0) << readFile(r.dir / "log.txt");
  EXPECT_EQ(reportNumber(r.json, "perception", "frames"), 4.0);
  EXPECT_GT(reportNumber(r.json, "perception", "mean_landmark_points"), 200.0);
  EXPECT_GT(reportNumber(r.json, "perception", "mean_obstacle_points"), 250.0);
  EXPECT_GT(reportNumber(r.json, "perception", "mean_segments"), 10.0);
  EXPECT_LT(reportNumber(r.json, "perception", "max_azimuth_deviation_deg"), 1e-3);
  for (const char* fig : {"fig2_edges", "fig3_segments", "fig5_classes", "fig6_scans"})
    EXPECT_TRUE(
        fs::exists(r.dir / "run" / "perception" / (std::string("frame_000002_") + fig + ".png")))
        << fig;
  fs::remove_all(r.dir);
}

TEST(VirtualScansPipeline, RealUosScans) {
  const fs::path data = fs::path(STRATA_SHARED_DATASETS) / "3dtk_uos";
  if (!fs::exists(data / "scan000.3d"))
    GTEST_SKIP() << data << " is absent (../shared/datasets is not part of a fresh clone)";
  const RunResult r = runConfig("uos", R"([pipeline]
sources = scans
sensors = perception

[scans]
plugin = uos_source
folder = )" + data.string() + R"(

[perception]
plugin = virtual_scans
)");
  ASSERT_EQ(r.exitCode, 0) << readFile(r.dir / "log.txt");
  // Two scans of an indoor corridor (scan_import: 226 pitched raw scans x 360 beams over 180 deg,
  // columns left to right); measured: 125 landmark and 338 obstacle points per scan.
  EXPECT_EQ(reportNumber(r.json, "perception", "frames"), 2.0);
  EXPECT_GT(reportNumber(r.json, "perception", "mean_valid_points"), 75000.0);
  EXPECT_GT(reportNumber(r.json, "perception", "mean_landmark_points"), 80.0);
  EXPECT_GT(reportNumber(r.json, "perception", "mean_obstacle_points"), 250.0);
  fs::remove_all(r.dir);
}

}  // namespace
