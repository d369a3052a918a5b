// rosbag_source and rosbag_writer end to end, through the `strata` command: a rawlog converted
// to a bag and back keeps every observation the bag can carry; a pipeline gives the same
// trajectory from the rawlog and from its bag; broken bags stop with exit 3 after the frames
// before the damage, which stay in the outputs; the real two-laser bag reads as it should.
#include "recording_round_trip.h"
#include "ros1/rosbag_source.h"

#include <filesystem>

namespace fs = std::filesystem;
using strata::Frame;
using namespace strata::test;

class RosbagPipelines : public RecordingPipelineTest {
 protected:
  void SetUp() override {
    require({"office_acquisition.rawlog.gz", "campus_acquisition.rawlog.gz",
             "office_acquisition.bag", "campus_acquisition.bag"});
  }
};

TEST_F(RosbagPipelines, OfficeRoundTripKeepsEveryLaserScanOdometryAndGroundTruth) {
  const std::string back = dir_ + "/back.rawlog";
  const auto r = strata("convert " + generated("office_acquisition.bag") + " -o " + back);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectSameLaserFrames(readRawlog(generated("office_acquisition.rawlog.gz")), readRawlog(back));
}

TEST_F(RosbagPipelines, CampusRoundTripKeepsEveryRangeOfTheRotatingLaser) {
  const std::string back = dir_ + "/back.rawlog";
  // The simulator's range unit is MRPT's float rangeUnits (0.001f).
  const auto r = strata("convert " + generated("campus_acquisition.bag") + " -o " + back +
                        " --set source.range_resolution=0.0010000000474974513");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectSameRangeImages(readRawlog(generated("campus_acquisition.rawlog.gz")), readRawlog(back));
}

TEST_F(RosbagPipelines, CampusAsReturnsOnlyCloudsKeepsEveryRangeToo) {
  // The layout of Velodyne's driver: each cloud one row of its returns, organised again by
  // rosbag_source from the points' azimuths.
  const std::string bag = dir_ + "/returns.bag", back = dir_ + "/back.rawlog";
  auto r = strata("convert " + generated("campus_acquisition.rawlog.gz") + " -o " + bag +
                  " --set writer.sweep_duration=4.8 --set writer.organised_clouds=false");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // Returns only: a ring that sees nothing in a scan leaves no point to count it by.
  r = strata("convert " + bag + " -o " + back +
             " --set source.range_resolution=0.0010000000474974513 --set source.ring_count=181");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectSameRangeImages(readRawlog(generated("campus_acquisition.rawlog.gz")), readRawlog(back));
}

TEST_F(RosbagPipelines, SameTrajectoryFromTheRawlogAndFromTheBag) {
  const std::string configs = std::string(STRATA_SOURCE_DIR) + "/configs/";
  const std::vector<std::pair<std::string, std::string>> runs = {
      {lrfRawlogConfig(dir_), configs + "bag_lrf_mapping.ini"},
      {configs + "urban_3dlaser.ini", configs + "urban_3dlaser_bag.ini"}};
  for (const auto& [fromRawlog, fromBag] : runs) {
    const bool rangeImages = fromRawlog.find("urban_3dlaser") != std::string::npos;
    const auto tolerance = rangeImages ? kSameRangeImages : kSameLaserScans;
    const auto a = strata("run " + fromRawlog + " -o " + dir_ + "/a --overwrite");
    const auto b = strata("run " + fromBag + " -o " + dir_ + "/b --overwrite");
    ASSERT_EQ(a.exitCode, 0) << a.err;
    ASSERT_EQ(b.exitCode, 0) << b.err;
    expectSameTrajectory(dir_ + "/a/trajectory.tum", dir_ + "/b/trajectory.tum", tolerance);
  }
}

TEST_F(RosbagPipelines, BrokenBagsStopAfterTheFramesBeforeTheDamage) {
  // A bag of many small uncompressed chunks, cut in the middle.
  const std::string bag = dir_ + "/office.bag";
  auto r = strata("convert " + generated("office_acquisition.rawlog.gz") + " -o " + bag +
                  " --set writer.chunk_size=8");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string bytes = strata::test::readFile(bag);
  const std::string cut = dir_ + "/cut.bag";
  strata::test::writeFile(cut, bytes.substr(0, bytes.size() / 2));
  const std::string out = dir_ + "/cut.rawlog";
  r = strata("convert " + cut + " -o " + out);
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("cut.bag, record "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the file ends at byte"), std::string::npos) << r.err;
  const auto kept = readRawlog(out);  // what came before is saved, as a valid rawlog
  EXPECT_GT(kept.size(), 30u);
  EXPECT_LT(kept.size(), 70u);

  // A topic of the wrong type for its role, named in the config.
  r = strata("convert " + bag + " -o " + dir_ +
             "/wrong.rawlog --set source.ground_truth_topic=LRF");
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("topic /LRF (message 0 of the topic) is a sensor_msgs/LaserScan topic"),
            std::string::npos)
      << r.err;

  // An unknown message definition: the LaserScan connection's MD5 sum altered.
  std::string altered = bytes;
  const std::string md5 = strata::ros1::ros1Type(strata::rosmsg::MessageType::LaserScan).md5sum;
  for (auto at = altered.find(md5); at != std::string::npos; at = altered.find(md5, at + 1))
    altered[at] = altered[at] == 'f' ? 'e' : 'f';
  const std::string foreign = dir_ + "/foreign.bag";
  strata::test::writeFile(foreign, altered);
  r = strata("convert " + foreign + " -o " + dir_ + "/foreign.rawlog");
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("topic /LRF (message 0 of the topic) has a message definition Strata does "
                       "not decode"),
            std::string::npos)
      << r.err;
}

TEST(RosbagReal, ObstacleDetectorTwoLaserBag) {
  const std::string path =
      std::string(STRATA_SHARED_DATASETS) + "/rosbag/obstacle_detector_scans_demo.bag";
  if (!fs::exists(path)) GTEST_SKIP() << "no shared data set at " << path;
  strata::testing::Harness<strata::ros1::RosbagSource> h({{"file", path}});
  std::vector<Frame> frames;
  Frame f;
  while (h.plugin().next(f)) frames.push_back(f), f = Frame();
  // One frame per scan of the first scan connection (/rear_scan, 330), the other laser joined.
  ASSERT_EQ(frames.size(), 330u);
  EXPECT_EQ(h.plugin().reader().stats().frameTopic, "/rear_scan");
  std::size_t front = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto rear = frames[i].find<mrpt::obs::CObservation2DRangeScan>("rear_scan");
    ASSERT_TRUE(rear);
    EXPECT_EQ(rear->getScanSize(), 726u);
    // -2.356 .. +2.092 rad: a symmetric MRPT scan of 4.448 rad yawed by the centre, -0.132.
    EXPECT_NEAR(rear->aperture, 4.448, 2e-3);
    EXPECT_NEAR(rear->sensorPose.yaw(), -0.132, 2e-3);
    EXPECT_EQ(rear->maxRange, 5.6f);
    if (i > 0) {
      EXPECT_GT(frames[i].timestamp, frames[i - 1].timestamp);
    }
    for (const auto& o : frames[i].observations) front += o->sensorLabel == "front_scan";
  }
  EXPECT_EQ(front, 331u);  // every front scan joined a frame
  h.plugin().finalize();
  EXPECT_TRUE(h.logged(strata::LogLevel::Warn, "front_scanner for"));
  std::size_t counted = 0;
  for (const auto& [key, value] : h.plugin().report().numbers)
    if (key.rfind("observations_without_transform.", 0) == 0 &&
        key.find("front_scanner") != std::string::npos)
      counted += static_cast<std::size_t>(value);
  EXPECT_GT(counted, 0u);
}
