// The shipped worlds (office.world, campus.world) against what the issue asks of them, the
// source plugins through the test harness (frames, side files, errors, determinism), and
// identical rawlog bytes for a seed through the host and the rawlog_writer plugin.
#include "sim_world/occupancy.h"
#include "sim_world/plugin.h"
#include "sim_world/ray_labels.h"
#include "sim_world/rotating_laser.h"
#include "sim_world/route.h"
#include "sim_world/world_parser.h"

#include "strata_test_support.h"

#include <strata/errors.h>
#include <strata/testing.h>

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationRobotPose.h>
#include <mrpt/obs/CObservationStereoImages.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

using namespace strata::sim_world;
namespace fs = std::filesystem;

namespace {

const std::string kWorlds = STRATA_WORLDS_DIR;
const std::string kOffice = kWorlds + "/office.world";
const std::string kCampus = kWorlds + "/campus.world";

double clearance(const Scene& scene, double x, double y) {
  return robotClearance(scene, x, y, scene.world().robot);
}

std::string bytesOf(const mrpt::serialization::CSerializable& o) {
  mrpt::io::CMemoryStream buf;
  auto ar = mrpt::serialization::archiveFrom(buf);
  ar << o;
  return std::string(static_cast<const char*>(buf.getRawBufferData()), buf.getTotalBytesCount());
}

std::set<ClassId> classesOf(const World& w) {
  std::set<ClassId> s;
  for (const auto& p : w.primitives) s.insert(p.cls);
  return s;
}

}  // namespace

TEST(OfficeWorld, MatchesTheIndoorExperiment) {
  const Scene scene(loadWorld(kOffice));
  const World& w = scene.world();
  const Route* acq = w.route("acquisition");
  const Route* test = w.route("test");
  ASSERT_TRUE(acq && test);
  // Sec. III-C: 100 pairs of stereo and LRF data; Sec. VII: 140 test positions.
  EXPECT_EQ(samplePositions(*acq).size(), 100u);
  EXPECT_EQ(samplePositions(*test).size(), 140u);
  EXPECT_GT(routeLength(*acq), 18.0);
  EXPECT_LT(routeLength(*acq), 23.0);
  const auto cls = classesOf(w);
  for (ClassId c : {kWall, kDoor, kDesk, kChair, kPc, kMonitor, kShelf, kCeiling})
    EXPECT_TRUE(cls.count(c)) << className(c);
  // PCs and monitors stand on desks (their bottoms at the 0.72 m desk top), some PCs on the floor.
  int onDesk = 0;
  for (const auto& p : w.primitives)
    if ((p.cls == kPc || p.cls == kMonitor) && std::abs(bounds(p).min.z - 0.72) < 1e-6) ++onDesk;
  EXPECT_GE(onDesk, 10);
  // The robot's footprint is clear along both routes.
  for (const Route* r : {acq, test})
    for (const auto& s : samplePositions(*r))
      ASSERT_GT(clearance(scene, s.x, s.y), w.robot.radius)
          << r->name << " position at " << s.x << "," << s.y;
}

TEST(CampusWorld, MatchesTheUrbanExperiment) {
  const Scene scene(loadWorld(kCampus));
  const World& w = scene.world();
  const Aabb b = w.bounds();
  // About 60 m x 50 m (Fig. 8).
  EXPECT_NEAR(b.max.x - b.min.x, 64, 6);
  EXPECT_NEAR(b.max.y - b.min.y, 53, 6);
  ASSERT_TRUE(w.ground.has_value());
  EXPECT_GT(std::hypot(w.ground->slopeX, w.ground->slopeY), 0.005);  // slightly sloped
  EXPECT_LT(std::hypot(w.ground->slopeX, w.ground->slopeY), 0.05);
  const auto cls = classesOf(w);
  for (ClassId c : {kWall, kBike, kCar, kVegetation, kTrunk, kOverhang, kMonument, kRack})
    EXPECT_TRUE(cls.count(c)) << className(c);
  // Canopies hanging lower than 2 m but above the robot; the cross bar above the robot.
  std::map<std::uint32_t, double> canopyBottom;
  for (const auto& p : w.primitives)
    if (p.cls == kVegetation && w.objects[p.object - 1].kind == "tree") {
      const double z = bounds(p).min.z - w.groundHeight(p.center.x, p.center.y);
      auto it = canopyBottom.find(p.object);
      canopyBottom[p.object] = it == canopyBottom.end() ? z : std::min(it->second, z);
    }
  int low = 0;
  for (const auto& [obj, z] : canopyBottom) {
    EXPECT_GT(z, w.robot.height) << w.objects[obj - 1].name;
    low += z < 2.0;
  }
  EXPECT_GE(low, 3);
  bool crossbar = false;
  for (const auto& p : w.primitives)
    if (p.cls == kOverhang) {
      const double z = bounds(p).min.z - w.groundHeight(p.center.x, p.center.y);
      EXPECT_GT(z, w.robot.height);
      EXPECT_LT(z, 2.0);
      crossbar = true;
    }
  EXPECT_TRUE(crossbar);
  // The route goes around the bike rack with equidistant positions, under the cross bar.
  const Route* route = w.route("acquisition");
  ASSERT_TRUE(route);
  EXPECT_TRUE(route->closed);
  const auto pos = samplePositions(*route);
  ASSERT_GE(pos.size(), 40u);
  for (std::size_t i = 1; i < pos.size(); ++i)
    EXPECT_NEAR(pos[i].arcLength - pos[i - 1].arcLength, route->spacing, 1e-9);
  double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
  for (const auto& s : pos)
    minX = std::min(minX, s.x), maxX = std::max(maxX, s.x), minY = std::min(minY, s.y),
    maxY = std::max(maxY, s.y);
  int bikesInside = 0;
  for (const auto& o : w.objects)
    if (o.kind == "bike") {
      const Vec3 c = w.primitives[o.firstPrimitive].center;
      bikesInside += c.x > minX && c.x < maxX && c.y > minY && c.y < maxY;
    }
  EXPECT_GE(bikesInside, 10);
  for (const auto& s : pos)
    ASSERT_GT(clearance(scene, s.x, s.y), w.robot.radius) << "at " << s.x << "," << s.y;
  // The whole closed route, not only its positions, is drivable; a straight line through the
  // bike rack is not.
  std::vector<std::pair<double, double>> loop;
  for (const auto& v : route->waypoints) loop.emplace_back(v.x, v.y);
  loop.push_back(loop.front());
  EXPECT_FALSE(pathCollides(scene, loop, w.robot));
  std::pair<double, double> hit;
  EXPECT_TRUE(pathCollides(scene, {{30, 21}, {30, 29}}, w.robot, 0.05, &hit));
  EXPECT_NEAR(hit.first, 30, 1e-9);
  EXPECT_GT(hit.second, 21);
  EXPECT_LT(hit.second, 25);
}

TEST(CampusWorld, ScanLabelsAreConsistentWithTheGeometry) {
  const Scene scene(loadWorld(kCampus));
  const World& w = scene.world();
  const auto pos = samplePositions(*w.route("acquisition"));
  RotatingLaserConfig cfg;
  cfg.rangeSigma = 0;
  std::map<ClassId, std::size_t> counts;
  std::size_t aboveRobot = 0;
  for (std::size_t k : {std::size_t(0), pos.size() / 3, 2 * pos.size() / 3}) {
    const auto pose = robotPoseOnGround(w, pos[k].x, pos[k].y, pos[k].yaw);
    const RotatingScan s =
        simulateRotatingScan(scene, pose, cfg, 1, mrpt::Clock::fromDouble(1.7e9));
    const auto& o = *s.obs;
    ASSERT_EQ(o.rangeImage.rows() * o.rangeImage.cols(), 65160);
    const auto sensor = pose + o.sensorPose;
    for (std::size_t n = 0; n < o.points3D_x.size(); ++n) {
      const ClassId c = s.labels[o.points3D_idxs_y[n] * s.layout.cols + o.points3D_idxs_x[n]];
      mrpt::math::TPoint3D g;
      sensor.composePoint(o.points3D_x[n], o.points3D_y[n], o.points3D_z[n], g.x, g.y, g.z);
      const Vec3 p{g.x, g.y, g.z};
      double best = c == kGround ? std::abs(w.ground->heightAbove(p)) : 1e9;
      Aabb q;
      q.min = p - Vec3{0.01, 0.01, 0.01};
      q.max = p + Vec3{0.01, 0.01, 0.01};
      scene.bvh().query(q, [&](std::uint32_t first, std::uint32_t count) {
        for (std::uint32_t i = first; i < first + count; ++i)
          if (scene.primitives()[i].cls == c)
            best = std::min(best, std::abs(signedDistance(scene.primitives()[i], p)));
      });
      ASSERT_LT(best, 0.003) << className(c);
      ++counts[c];
      const double h = w.ground->heightAbove(p);
      if ((c == kVegetation || c == kOverhang) && h > w.robot.height && h < 2.0) ++aboveRobot;
    }
  }
  for (ClassId c : {kGround, kWall, kVegetation, kTrunk, kBike, kCar, kMonument})
    EXPECT_GT(counts[c], 0u) << className(c);
  EXPECT_GT(aboveRobot, 50u);  // the low canopies and the cross bar are seen above the robot
}

TEST(SimPlugins, SimRobotProducesFramesAndSideFiles) {
  strata::testing::Harness<SimRobotSource> h({{"world", kOffice},
                                              {"sensors", "lrf, rotating_laser, omnistereo"},
                                              {"rot_azimuth_step", "2"},
                                              {"first_position", "10"},
                                              {"last_position", "14"},
                                              {"pictures", "true"}});
  ASSERT_EQ(h.plugin().sizeHint(), std::optional<std::size_t>(5));
  EXPECT_TRUE(h.products().find<World>("under_test.world"));
  std::size_t frames = 0;
  strata::Frame f;
  double lastT = 0;
  while (h.plugin().next(f)) {
    ++frames;
    ASSERT_TRUE(f.find<mrpt::obs::CObservation2DRangeScan>("LRF"));
    ASSERT_TRUE(f.find<mrpt::obs::CObservation3DRangeScan>("ROTATING_LASER"));
    auto st = f.find<mrpt::obs::CObservationStereoImages>("OMNISTEREO");
    ASSERT_TRUE(st);
    EXPECT_EQ(st->imageLeft.getWidth(), 720u);
    ASSERT_TRUE(f.find<mrpt::obs::CObservationRobotPose>("GROUND_TRUTH"));
    ASSERT_TRUE(f.groundTruth && f.odometryIncrement && f.odometryAbsolute && f.actions);
    EXPECT_NE(f.sourceRecord.find("office.world#"), std::string::npos);
    const double t = mrpt::Clock::toDouble(f.timestamp);
    EXPECT_GT(t, lastT);
    lastT = t;
    f = strata::Frame();
  }
  EXPECT_EQ(frames, 5u);
  h.finish();
  const auto labels = readRayLabels(h.outputDir() + "/ray_labels.bin");
  ASSERT_EQ(labels.size(), 10u);  // LRF + rotating laser per frame
  EXPECT_EQ(labels[1].sensorLabel, "ROTATING_LASER");
  EXPECT_EQ(labels[1].rows, 181u);
  EXPECT_EQ(labels[1].cols, 180u);
  EXPECT_EQ(labels[9].frame, 4u);
  std::ifstream tum(h.outputDir() + "/ground_truth.tum");
  std::string line;
  int lines = 0;
  while (std::getline(tum, line)) lines += !line.empty() && line[0] != '#';
  EXPECT_EQ(lines, 5);
  EXPECT_TRUE(fs::exists(h.outputDir() + "/OMNISTEREO_camera.json"));
  for (const char* png :
       {"world_top.png", "LRF_frame0.png", "ROTATING_LASER_frame0.png", "OMNISTEREO_frame0.png"})
    EXPECT_TRUE(fs::exists(h.outputDir() + "/" + png)) << png;
  const auto report = h.plugin().report();
  EXPECT_EQ(report.numbers.at("frames"), 5);
  fs::remove_all(h.outputDir());
}

TEST(SimPlugins, SingleSensorSourcesAndDeterminism) {
  auto framesOf = [](const std::map<std::string, std::string>& params) {
    strata::testing::Harness<SimLrfSource> h(params);
    std::string bytes;
    strata::Frame f;
    while (h.plugin().next(f)) {
      EXPECT_FALSE(f.find<mrpt::obs::CObservationStereoImages>());
      bytes += bytesOf(f.observations) + bytesOf(*f.actions);
      f = strata::Frame();
    }
    fs::remove_all(h.outputDir());
    return bytes;
  };
  const std::map<std::string, std::string> p{{"world", kOffice}, {"last_position", "9"}};
  auto p2 = p;
  p2["seed"] = "3";
  const std::string a = framesOf(p), b = framesOf(p), c = framesOf(p2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);

  strata::testing::Harness<SimRotatingLaserSource> rot({{"world", kCampus},
                                                        {"last_position", "0"},
                                                        {"odometry", "false"},
                                                        {"ground_truth", "false"}});
  strata::Frame f;
  ASSERT_TRUE(rot.plugin().next(f));
  EXPECT_TRUE(f.find<mrpt::obs::CObservation3DRangeScan>("ROTATING_LASER"));
  EXPECT_FALSE(f.odometryIncrement.has_value());
  EXPECT_FALSE(f.groundTruth.has_value());
  EXPECT_FALSE(f.find<mrpt::obs::CObservationRobotPose>());
  EXPECT_FALSE(rot.plugin().next(f));
  fs::remove_all(rot.outputDir());

  strata::testing::Harness<SimOmniStereoSource> st(
      {{"world", kOffice}, {"route", "test"}, {"last_position", "0"}, {"stereo_width", "360"}});
  strata::Frame g;
  ASSERT_TRUE(st.plugin().next(g));
  auto pair = g.find<mrpt::obs::CObservationStereoImages>("OMNISTEREO");
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->imageRight.getWidth(), 360u);
  fs::remove_all(st.outputDir());
}

TEST(SimPlugins, ConfigurationErrorsNameTheKey) {
  auto keyOf = [](const std::map<std::string, std::string>& params) -> std::string {
    try {
      strata::testing::Harness<SimRobotSource> h(params);
      fs::remove_all(h.outputDir());
    } catch (const strata::ConfigError& e) {
      return e.key();
    }
    return "";
  };
  EXPECT_EQ(keyOf({{"world", kOffice}, {"route", "nope"}}), "route");
  EXPECT_EQ(keyOf({{"world", kOffice}, {"sensors", "lrf, sonar"}}), "sensors");
  EXPECT_EQ(keyOf({{"world", kOffice}, {"lrf_label", "GROUND_TRUTH"}}), "ground_truth_label");
  EXPECT_EQ(keyOf({{"world", kOffice}, {"lrf_label", "my lrf"}}), "lrf_label");
  EXPECT_EQ(keyOf({{"world", kOffice}, {"first_position", "5"}, {"last_position", "2"}}),
            "last_position");
  EXPECT_EQ(keyOf({{"world", kOffice}, {"first_position", "500"}}), "first_position");
  EXPECT_EQ(keyOf({{"world", kOffice}, {"sensors", "rotating_laser"}, {"rot_azimuth_step", "7"}}),
            "rot_azimuth_step");
  EXPECT_EQ(keyOf({{"world", kOffice}, {"sensors", "rotating_laser"}, {"rot_max_range", "100"}}),
            "rot_max_range");
  EXPECT_EQ(keyOf({{"world", kWorlds + "/missing.world"}}), "world");
  // A broken world file is a data error naming the file and the line.
  const std::string dir = strata::testing::makeTempFolder("sim-bad-world");
  std::ofstream(dir + "/bad.world") << "world name=b version=1\nbox class=wall min=0,0,0 max=1,1\n";
  try {
    strata::testing::Harness<SimRobotSource> h({{"world", dir + "/bad.world"}});
    FAIL() << "no error";
  } catch (const strata::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.world: line 2: 'box' field 'max'"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(SimPlugins, IdenticalRawlogBytesThroughTheHost) {
  const std::string pluginDir = std::string(STRATA_BINARY_DIR) + "/lib/strata/plugins";
  if (!fs::exists(pluginDir + "/libstrata_rawlog_writer.so") ||
      !fs::exists(pluginDir + "/libstrata_sim_world.so"))
    GTEST_SKIP() << "the rawlog_writer or sim_world plugin is not built in " << pluginDir;
  const std::string dir = strata::testing::makeTempFolder("sim-rawlog");
  const std::string ini =
      "[pipeline]\nsources = sim\nmappers = log\noutput = run\nseed = 5\n\n"
      "[sim]\nplugin = sim_robot\nworld = " +
      kOffice +
      "\nsensors = lrf, omnistereo\nstereo_width = 360\nstereo_height = 50\n"
      "last_position = 5\n\n[log]\nplugin = rawlog_writer\nfile = sim.rawlog\n";
  strata::test::writeFile(dir + "/sim.ini", ini);
  std::string bytes[3];
  for (int run = 0; run < 3; ++run) {
    const std::string out = dir + "/run" + std::to_string(run);
    const std::string seed = run == 2 ? " --set pipeline.seed=6" : "";
    const auto r = strata::test::runStrata("run sim.ini -o " + out + seed, "", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    bytes[run] = strata::test::readFile(out + "/log/sim.rawlog");
    ASSERT_TRUE(fs::exists(out + "/sim/ray_labels.bin"));
  }
  EXPECT_GT(bytes[0].size(), 100000u);
  EXPECT_EQ(bytes[0], bytes[1]) << "same seed, different rawlog bytes";
  EXPECT_NE(bytes[0], bytes[2]) << "another seed, same rawlog bytes";
  fs::remove_all(dir);
}

TEST(SimPlugins, ShippedSimulationConfigsRun) {
  const std::string pluginDir = std::string(STRATA_BINARY_DIR) + "/lib/strata/plugins";
  if (!fs::exists(pluginDir + "/libstrata_rawlog_writer.so") ||
      !fs::exists(pluginDir + "/libstrata_sim_world.so"))
    GTEST_SKIP() << "the rawlog_writer or sim_world plugin is not built in " << pluginDir;
  const std::string dir = strata::testing::makeTempFolder("sim-configs");
  for (const char* name : {"office_simulate.ini", "campus_simulate.ini"}) {
    SCOPED_TRACE(name);
    const std::string ini = kWorlds + "/" + name;
    const auto check = strata::test::runStrata("check " + ini);
    ASSERT_EQ(check.exitCode, 0) << check.err;
    const std::string out = dir + "/" + name;
    const auto r = strata::test::runStrata(
        "run " + ini + " -o " + out + " --set pipeline.max_frames=2 --set sim.last_position=1");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    bool rawlog = false;
    for (const auto& e : fs::directory_iterator(out + "/log"))
      rawlog |= e.path().string().find(".rawlog.gz") != std::string::npos;
    EXPECT_TRUE(rawlog);
    EXPECT_EQ(readRayLabels(out + "/sim/ray_labels.bin").size(), 2u);
  }
  fs::remove_all(dir);
}
