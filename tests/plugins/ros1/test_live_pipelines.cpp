// ros_topic_source and ros_publisher across processes, on loopback: a master of the test's own
// on a free port of 127.0.0.1, the project's bag played by `rosbag play --clock` in one process,
// `strata run` of a configs/ros/ config in another, and live_checker (a plain roscpp node) in a
// third, receiving /map, the trajectory and, for the urban run, the plan of a goal it sends.
// The live trajectory must be the batch trajectory of the same bag (rosbag_source): the same
// frames reach the same pipeline, so to the last digit of trajectory.tum (positions; orientations
// within 1e-8), and what the checker received must be that trajectory and the final grid.
#include "loopback_ros.h"
#include "recording_round_trip.h"

#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using namespace strata::test;

namespace {

/// live_checker's output: the first word of each line -> the rest; the path's poses apart.
struct CheckerOutput {
  std::map<std::string, std::string> lines;
  std::vector<std::vector<double>> poses;  // stamp x y z qx qy qz qw
  std::vector<double> numbers(const std::string& key) const {
    std::vector<double> out;
    const auto it = lines.find(key);
    if (it == lines.end()) return out;
    std::istringstream in(it->second);
    double v;
    while (in >> v) out.push_back(v);
    return out;
  }
};

CheckerOutput readChecker(const std::string& path) {
  CheckerOutput c;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    const std::string key = line.substr(0, space);
    const std::string rest = space == std::string::npos ? "" : line.substr(space + 1);
    if (key == "pose") {
      std::istringstream s(rest);
      std::vector<double> p(8);
      for (double& v : p) s >> v;
      c.poses.push_back(p);
    } else {
      c.lines[key] = rest;
    }
  }
  return c;
}

struct LiveRun {
  std::string runDir;
  CheckerOutput checker;
  std::string json;
};

class LivePipelines : public RecordingPipelineTest {
 protected:
  void SetUp() override {
    if (!LoopbackRos::available())
      GTEST_SKIP() << "the ROS 1 tools (rosmaster, rosbag, rosparam: ros-core, rosbag) are absent";
    require({"office_acquisition.bag", "campus_acquisition.bag"});
  }

  /// `strata run CONFIG -o RUN_DIR` with `--set` for each of `sets`, talking to `ros`'s master.
  std::shared_ptr<ChildProcess> startStrata(LoopbackRos& ros, const std::string& config,
                                            const std::string& runDir,
                                            const std::vector<std::string>& sets) {
    std::vector<std::string> args = {STRATA_CLI, "run",         config,   "-o",
                                     runDir,     "--overwrite", "--quiet"};
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    return ros.start(args, "strata");
  }
  std::string lrfLive() const {
    return std::string(STRATA_SOURCE_DIR) + "/configs/ros/lrf_live.ini";
  }

  /// Plays `bag` at `rate` to `strata run CONFIG` (extra --set arguments in `sets`) with the
  /// checker listening (and sending `goal`, "x y yaw", when given); Strata ends 2 s after the
  /// last message (idle_timeout). Every process is bounded in time.
  LiveRun runLive(const std::string& config, const std::string& bag, double rate,
                  const std::vector<std::string>& sets, const std::string& goal = {}) {
    LiveRun out;
    LoopbackRos ros(dir_);
    EXPECT_TRUE(ros.ok()) << "the test's master did not answer on 127.0.0.1:" << ros.port();
    if (!ros.ok()) return out;
    EXPECT_TRUE(ros.useSimTime());
    out.runDir = dir_ + "/live";
    const std::string checkerFile = dir_ + "/checker.txt";
    std::vector<std::string> checkerArgs = {STRATA_LIVE_CHECKER, checkerFile, "90"};
    if (!goal.empty()) {
      std::istringstream g(goal);
      std::string v;
      while (g >> v) checkerArgs.push_back(v);
    }
    auto checker = ros.start(checkerArgs, "checker");
    std::vector<std::string> withIdleEnd = sets;
    withIdleEnd.push_back("ros.idle_timeout=2");
    auto strata = startStrata(ros, config, out.runDir, withIdleEnd);
    // --wait-for-subscribers: playing starts once Strata has subscribed to every topic.
    const int played = ros.run({"rosbag", "play", "--quiet", "--clock", "--rate",
                                std::to_string(rate), "--wait-for-subscribers", bag},
                               "play", 60);
    EXPECT_EQ(played, 0) << readFile(dir_ + "/play.log") << readFile(dir_ + "/strata.log");
    // idle_timeout ends the run once every message is processed (SIGINT would stop the frames
    // at the next frame boundary, with messages still queued).
    const int code = strata->wait(60);
    EXPECT_EQ(code, 0) << readFile(dir_ + "/strata.log");
    checker->signal(SIGINT);
    EXPECT_EQ(checker->wait(10), 0) << readFile(dir_ + "/checker.log");
    out.checker = readChecker(checkerFile);
    out.json = readFile(out.runDir + "/run.json");
    return out;
  }

  /// What the checker received is the run's final trajectory and a grid of the final size.
  void expectCheckerSawTheRun(const LiveRun& live, const std::string& gridInstance) {
    const auto tum = readTum(live.runDir + "/trajectory.tum");
    ASSERT_EQ(live.checker.poses.size(), tum.size());
    for (std::size_t i = 0; i < tum.size(); ++i)
      for (std::size_t k = 0; k < 8; ++k)
        EXPECT_NEAR(live.checker.poses[i][k], tum[i][k], 1e-6) << i << " " << k;
    const auto map = live.checker.numbers("map");
    ASSERT_GE(map.size(), 6u) << "no /map received";
    EXPECT_EQ(map[0], reportNumber(live.json, gridInstance, "cells_x"));
    EXPECT_EQ(map[1], reportNumber(live.json, gridInstance, "cells_y"));
    EXPECT_GT(map[5], 1000);  // known cells
    EXPECT_GE(live.checker.numbers("maps")[0], 2) << "the grid was published during the run";
  }
};

}  // namespace

TEST_F(LivePipelines, LrfPipelineLiveGivesTheBatchTrajectory) {
  const std::string configs = std::string(STRATA_SOURCE_DIR) + "/configs/";
  const auto batch = strata("run " + configs + "bag_lrf_mapping.ini -o " + dir_ + "/batch");
  ASSERT_EQ(batch.exitCode, 0) << batch.err;
  // 70 s of recording in 7 s.
  const LiveRun live = runLive(configs + "ros/lrf_live.ini", generated("office_acquisition.bag"),
                               10, {"publish.linger=1.5"});
  if (HasFailure()) return;
  expectSameTrajectory(dir_ + "/batch/trajectory.tum", live.runDir + "/trajectory.tum",
                       kSameLaserScans);
  expectCheckerSawTheRun(live, "grid");
  EXPECT_EQ(reportNumber(live.json, "ros", "messages_dropped"), 0);
  EXPECT_EQ(reportNumber(live.json, "ros", "frames"), 100);
  // Latency in /clock's time, which rosbag play publishes at 100 Hz of wall time (100 ms of the
  // recording's at rate 10): within that of 0 the clock reached the stamps.
  EXPECT_NE(live.json.find("\"clock\": \"/clock (use_sim_time)\""), std::string::npos);
  EXPECT_LT(std::abs(reportNumber(live.json, "publish", "latency_s.median")), 1.0);
}

TEST_F(LivePipelines, UrbanPipelineLiveGivesTheBatchTrajectoryAndPlansAGoal) {
  const std::string configs = std::string(STRATA_SOURCE_DIR) + "/configs/";
  const auto batch = strata("run " + configs + "urban_3dlaser_bag.ini -o " + dir_ + "/batch");
  ASSERT_EQ(batch.exitCode, 0) << batch.err;
  // 349 s of recording in 8.7 s; the goal is astar_monument's.
  const LiveRun live = runLive(configs + "ros/urban_live.ini", generated("campus_acquisition.bag"),
                               40, {"publish.linger=1.5"}, "40 31 0");
  if (HasFailure()) return;
  expectSameTrajectory(dir_ + "/batch/trajectory.tum", live.runDir + "/trajectory.tum",
                       kSameLaserScans);
  expectCheckerSawTheRun(live, "colored");
  EXPECT_EQ(reportNumber(live.json, "ros", "messages_dropped"), 0);
  EXPECT_GE(live.checker.numbers("goals_sent")[0], 1);
  const std::string status = live.checker.lines.at("plan_status");
  EXPECT_EQ(status.rfind("found: ", 0), 0u) << status;
  EXPECT_GE(reportNumber(live.json, "publish", "plans_requested"), 1);
  // The plan starts at the robot's pose of the frame that served the goal and ends at the goal.
  const auto plan = live.checker.numbers("plan");
  ASSERT_EQ(plan.size(), 5u) << live.checker.lines.at("plan");
  EXPECT_GE(plan[0], 2);
  EXPECT_NEAR(plan[3], 40, 0.2);
  EXPECT_NEAR(plan[4], 31, 0.2);
}

TEST_F(LivePipelines, NoMasterIsAConfigErrorNamingIt) {
  // A port nothing listens on (no master is started).
  const auto r = runStrata("check " + std::string(STRATA_SOURCE_DIR) +
                               "/configs/ros/lrf_live.ini --set ros.master_uri=http://127.0.0.1:9 "
                               "--set ros.master_timeout=0.5",
                           "ROS_HOME=" + dir_);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("master_uri"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no ROS master answers at http://127.0.0.1:9"), std::string::npos) << r.err;
}

TEST_F(LivePipelines, LostMasterEndsTheRunWithADataErrorAfterTheFramesBefore) {
  LoopbackRos ros(dir_);
  ASSERT_TRUE(ros.ok());
  const std::string run = dir_ + "/live";
  auto strata = startStrata(ros, lrfLive(), run, {});
  // The first 10 s of the recording (about 14 scans), then the master goes.
  ASSERT_EQ(ros.run({"rosbag", "play", "--quiet", "--rate", "5", "--duration", "10",
                     "--wait-for-subscribers", generated("office_acquisition.bag")},
                    "play", 30),
            0)
      << readFile(dir_ + "/play.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ros.killMaster();
  const auto started = std::chrono::steady_clock::now();
  EXPECT_EQ(strata->wait(30), 3) << readFile(dir_ + "/strata.log");
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(10));
  const std::string log = readFile(dir_ + "/strata.log");
  EXPECT_NE(log.find("the ROS master went away"), std::string::npos) << log;
  const std::string json = readFile(run + "/run.json");
  EXPECT_GE(reportNumber(json, "ros", "frames"), 10) << json;
  EXPECT_GE(readTum(run + "/trajectory.tum").size(), 10u);
}

TEST_F(LivePipelines, TopicOfTheWrongTypeIsADataError) {
  LoopbackRos ros(dir_);
  ASSERT_TRUE(ros.ok());
  const std::string run = dir_ + "/live";
  auto strata = startStrata(ros, lrfLive(), run, {"ros.topics=LRF"});
  auto talker = ros.start(
      {"rostopic", "pub", "-r", "5", "/LRF", "std_msgs/String", "data: not a scan"}, "talker");
  EXPECT_EQ(strata->wait(30), 3) << readFile(dir_ + "/strata.log");
  const std::string log = readFile(dir_ + "/strata.log");
  EXPECT_NE(log.find("/LRF"), std::string::npos) << log;
  EXPECT_NE(log.find("std_msgs/String"), std::string::npos) << log;
  EXPECT_TRUE(std::filesystem::exists(run + "/run.json"));
}

TEST_F(LivePipelines, LaunchFileStartsStrataThePlayerAndRviz) {
  if (!onPath("roslaunch")) GTEST_SKIP() << "roslaunch (python3-roslaunch) is absent";
  // roslaunch resolves the nodes without a master: configs/ros is the package strata_live.
  const std::string pkg = std::string(STRATA_SOURCE_DIR) + "/configs/ros";
  const std::string env = "ROS_PACKAGE_PATH=" + pkg + " ROS_HOME=" + dir_ + " ";
  auto args = [&](const std::string& node, const std::string& extra) {
    return runCommand(env + "timeout 30 roslaunch --args " + node +
                      " strata_live strata_live.launch " + extra);
  };
  const auto strata = args("/strata", "bag:=/tmp/x.bag output:=/tmp/out");
  ASSERT_EQ(strata.exitCode, 0) << strata.err;
  EXPECT_NE(strata.out.find(pkg + "/strata_run " + pkg + "/urban_live.ini -o /tmp/out"),
            std::string::npos)
      << strata.out;
  const auto play = args("/play", "bag:=/tmp/x.bag rate:=2");
  ASSERT_EQ(play.exitCode, 0) << play.err;
  EXPECT_NE(play.out.find("--clock --quiet --rate 2 --wait-for-subscribers /tmp/x.bag"),
            std::string::npos)
      << play.out;
  const auto rviz = args("/rviz", "");
  ASSERT_EQ(rviz.exitCode, 0) << rviz.err;
  EXPECT_NE(rviz.out.find("-d " + pkg + "/strata.rviz"), std::string::npos) << rviz.out;
  const auto nodes = runCommand(env +
                                "timeout 30 roslaunch --nodes strata_live "
                                "strata_live.launch rviz:=false");
  EXPECT_EQ(nodes.out, "/strata\n") << nodes.err;  // no bag, no RViz: Strata alone
}

TEST_F(LivePipelines, SigintDuringAStreamEndsTheRunWithinSeconds) {
  LoopbackRos ros(dir_);
  ASSERT_TRUE(ros.ok());
  const std::string run = dir_ + "/live";
  auto strata = startStrata(ros, lrfLive(), run, {"publish.linger=0"});
  // The office bag looped at 20x: scans keep coming while Strata stops.
  auto play = ros.start({"rosbag", "play", "--quiet", "--loop", "--rate", "20",
                         "--wait-for-subscribers", generated("office_acquisition.bag")},
                        "play");
  // Strata writes run.json once its run has started (a loaded machine or a sanitizer build takes
  // seconds to load the plugins and subscribe); then 4 s of scans.
  const auto started = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(run + "/run.json") &&
         std::chrono::steady_clock::now() - started < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(std::filesystem::exists(run + "/run.json")) << readFile(dir_ + "/strata.log");
  std::this_thread::sleep_for(std::chrono::seconds(4));
  ASSERT_TRUE(play->running()) << readFile(dir_ + "/play.log");
  strata->signal(SIGINT);
  const auto signalled = std::chrono::steady_clock::now();
  // The host stops at the next frame boundary: exit 130, run.json "interrupted".
  EXPECT_EQ(strata->wait(30), 130) << readFile(dir_ + "/strata.log");
  EXPECT_LT(std::chrono::steady_clock::now() - signalled, std::chrono::seconds(10));
  const std::string json = readFile(run + "/run.json");
  EXPECT_NE(json.find("\"status\": \"interrupted\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"end\": \"SIGINT\""), std::string::npos) << json;
  const double frames = reportNumber(json, "ros", "frames");
  ASSERT_GE(frames, 10) << json;
  EXPECT_EQ(readTum(run + "/trajectory.tum").size(), static_cast<std::size_t>(frames));
}
