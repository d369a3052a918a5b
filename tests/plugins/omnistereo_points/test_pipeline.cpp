// omnistereo_points through the `strata` command: sim_omnistereo on the office ->
// omnistereo_points (the plugin library loaded by the host), figures in run.json, the disparity
// pictures written in save(); a bad parameter is a config error (exit 2) naming the key.
#include "omnistereo_points/range_scan_output.h"

#include <strata/camera_models.h>
#include <strata/mrpt_compat.h>

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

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

struct RunOutcome {
  int exitCode = -1;
  std::string json, log;
  fs::path dir;
};

RunOutcome runPipeline(const std::string& name, const std::string& extra,
                       const std::string& mappers = "") {
  const fs::path dir =
      fs::temp_directory_path() / ("strata-omni-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path config = dir / "omni.ini";
  std::ofstream(config) << "[pipeline]\nsources = sim\nsensors = stereo\n"
                        << mappers << "\n"
                        << "[sim]\nplugin = sim_omnistereo\nworld = " << STRATA_WORLDS_DIR
                        << "/office.world\nfirst_position = 20\nlast_position = 22\n\n"
                        << "[stereo]\nplugin = omnistereo_points\ninput_label = OMNISTEREO\n"
                        << extra;
  const std::string cmd = std::string(STRATA_CLI) + " run " + config.string() + " -o " +
                          (dir / "run").string() + " > " + (dir / "log.txt").string() + " 2>&1";
  RunOutcome r;
  const int status = std::system(cmd.c_str());
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.json = readFile(dir / "run" / "run.json");
  r.log = readFile(dir / "log.txt");
  r.dir = dir;
  return r;
}

}  // namespace

TEST(OmniStereoPipeline, SimulatedOfficeThroughTheHost) {
  const RunOutcome r = runPipeline("office", "debug_frames = 1\n");
  ASSERT_EQ(r.exitCode, 0) << r.log;
  EXPECT_EQ(reportNumber(r.json, "stereo", "frames"), 3);
  EXPECT_GT(reportNumber(r.json, "stereo", "mean_matched_fraction"), 0.7) << r.json;
  EXPECT_GT(reportNumber(r.json, "stereo", "mean_points"), 50000);
  const double sigma = reportNumber(r.json, "stereo", "mean_median_sigma_range_m");
  EXPECT_GT(sigma, 0.01);
  EXPECT_LT(sigma, 0.2);
  EXPECT_TRUE(fs::exists(r.dir / "run" / "stereo" / "frame_000001_disparity.png"));
  EXPECT_FALSE(fs::exists(r.dir / "run" / "stereo" / "frame_000000_disparity.png"));
  fs::remove_all(r.dir);
}

// The output written to a rawlog by rawlog_writer and read back as the voxel mapper would.
TEST(OmniStereoPipeline, RangeScanSurvivesARawlog) {
  const RunOutcome r = runPipeline(
      "rawlog", "", "mappers = log\n\n[log]\nplugin = rawlog_writer\nlabels = OMNI_POINTS\n");
  ASSERT_EQ(r.exitCode, 0) << r.log;
  mrpt::io::CFileGZInputStream in((r.dir / "run" / "log" / "frames.rawlog").string());
  auto ar = mrpt::serialization::archiveFrom(in);
  std::size_t scans = 0;
  mrpt::obs::CActionCollection::Ptr acts;
  mrpt::obs::CSensoryFrame::Ptr sf;
  mrpt::obs::CObservation::Ptr obs;
  std::size_t entry = 0;
  while (mrpt::obs::CRawlog::getActionObservationPairOrObservation(ar, acts, sf, obs, entry)) {
    std::vector<mrpt::obs::CObservation::Ptr> all;
    if (sf)
      for (const auto& o : *sf) all.push_back(o);
    if (obs) all.push_back(obs);
    for (const auto& o : all) {
      auto scan = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(o);
      if (!scan) continue;
      ++scans;
      EXPECT_EQ(scan->sensorLabel, "OMNI_POINTS");
      const auto cam =
          strata::decodePanorama(scan->cameraParams, strata::kCylindricalRangeImageName);
      ASSERT_TRUE(cam);
      ASSERT_EQ(scan->rangeImage.rows(), cam->height);
      EXPECT_EQ(strata::restoreRangeImageLayerShapes(*scan), 2u);  // read with MRPT directly
      const auto& sr = scan->rangeImageOtherLayers.at("sigma_range");
      ASSERT_EQ(sr.rows(), cam->height);
      std::size_t points = 0;
      for (int v = 0; v < cam->height; ++v)
        for (int u = 0; u < cam->width; ++u) {
          ASSERT_EQ(scan->rangeImage(v, u) == 0, sr(v, u) == 0) << u << " " << v;
          points += scan->rangeImage(v, u) != 0;
        }
      EXPECT_EQ(scan->points3D_x.size(), points);
      EXPECT_EQ(scan->points3D_idxs_y.size(), points);
    }
  }
  EXPECT_EQ(scans, 3u);
  fs::remove_all(r.dir);
}

// A user's second pipeline maps the recorded points: rawlog_source repairs MRPT 2.5.8's layer
// shapes on reading (strata/mrpt_compat.h), so voxel_map reads every sigma layer.
TEST(OmniStereoPipeline, RecordedPointsMapFromTheRawlog) {
  const RunOutcome r = runPipeline(
      "remap", "", "mappers = log\n\n[log]\nplugin = rawlog_writer\nlabels = OMNI_POINTS\n");
  ASSERT_EQ(r.exitCode, 0) << r.log;
  const fs::path config = r.dir / "remap.ini";
  std::ofstream(config) << "[pipeline]\nsources = log\nmappers = voxels\n"
                        << "[log]\nplugin = rawlog_source\nfile = "
                        << (r.dir / "run" / "log" / "frames.rawlog").string() << "\n"
                        << "[voxels]\nplugin = voxel_map\nwrite_ot = false\n";
  const fs::path out = r.dir / "remap";
  const std::string cmd = std::string(STRATA_CLI) + " run " + config.string() + " -o " +
                          out.string() + " > " + (r.dir / "remap.txt").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << readFile(r.dir / "remap.txt");
  const std::string json = readFile(out / "run.json");
  EXPECT_EQ(reportNumber(json, "voxels", "frames"), 3) << json;
  EXPECT_GT(reportNumber(json, "voxels", "obstacle_voxels"), 1000) << json;
  fs::remove_all(r.dir);
}

TEST(OmniStereoPipeline, BadParameterIsAConfigErrorNamingTheKey) {
  const RunOutcome r = runPipeline("bad", "num_disparities = 70\n");
  EXPECT_EQ(r.exitCode, 2) << r.log;
  EXPECT_NE(r.log.find("num_disparities"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("multiple of 16"), std::string::npos) << r.log;
  fs::remove_all(r.dir);
}
