// Sensors against analytic answers: the 2D LRF in a box room, the rotating laser's range image
// over a plane and a wall, the panoramic camera's projections (round trip within 0.5 px) and
// the rendered stereo pair's geometry, labels consistent with the geometry, determinism for a
// seed, the odometry error model, and the ray label side file.
#include "sim_world/lrf.h"
#include "sim_world/odometry.h"
#include "sim_world/omnistereo.h"
#include "sim_world/panoramic_camera.h"
#include "sim_world/pose_utils.h"
#include "sim_world/random.h"
#include "sim_world/ray_labels.h"
#include "sim_world/robot_simulator.h"
#include "sim_world/rotating_laser.h"
#include "sim_world/world_parser.h"

#include <strata/errors.h>
#include <strata/testing.h>

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationRobotPose.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace strata::sim_world;

namespace {

const auto kStamp = mrpt::Clock::fromDouble(1.7e9);

/// A 10 m x 8 m room (inner faces x = 0, 10; y = 0, 8), 3 m high, flat floor and ceiling.
World room() {
  return parseWorld(R"(world name=room version=1
robot height=1.4 radius=0.3
ground texture=tiles
box class=wall min=-0.2,-0.2,0 max=10.2,0,3
box class=wall min=-0.2,8,0 max=10.2,8.2,3
box class=wall min=-0.2,0,0 max=0,8,3
box class=wall min=10,0,0 max=10.2,8,3
box class=ceiling min=-0.2,-0.2,3 max=10.2,8.2,3.1
route name=acquisition count=3
waypoint x=2 y=2
waypoint x=8 y=2
)",
                    "room.world");
}

/// Distance from (x, y) along heading a to the room's walls.
double roomRange(double x, double y, double a) {
  const double c = std::cos(a), s = std::sin(a);
  double r = 1e9;
  if (c > 1e-12) r = std::min(r, (10 - x) / c);
  if (c < -1e-12) r = std::min(r, -x / c);
  if (s > 1e-12) r = std::min(r, (8 - y) / s);
  if (s < -1e-12) r = std::min(r, -y / s);
  return r;
}

std::string bytesOf(const mrpt::serialization::CSerializable& o) {
  mrpt::io::CMemoryStream buf;
  auto ar = mrpt::serialization::archiveFrom(buf);
  ar << o;
  return std::string(static_cast<const char*>(buf.getRawBufferData()), buf.getTotalBytesCount());
}

}  // namespace

TEST(Lrf, RangesInABoxRoomMatchAnalytic) {
  const Scene scene(room());
  LrfConfig cfg;
  cfg.rangeSigma = 0;
  cfg.sensorPose = mrpt::poses::CPose3D(0.2, 0, 0.35, 0, 0, 0);
  const mrpt::poses::CPose3D robot(3, 2.5, 0, deg2rad(20), 0, 0);
  const LrfScan s = simulateLrf(scene, robot, cfg, 1, kStamp);
  ASSERT_EQ(s.obs->getScanSize(), 361u);
  EXPECT_FLOAT_EQ(s.obs->aperture, static_cast<float>(M_PI));
  EXPECT_EQ(s.obs->sensorLabel, "LRF");
  const double sx = 3 + 0.2 * std::cos(deg2rad(20)), sy = 2.5 + 0.2 * std::sin(deg2rad(20));
  for (std::size_t i = 0; i < 361; ++i) {
    const double a = deg2rad(20) - M_PI / 2 + M_PI * static_cast<double>(i) / 360.0;
    const double expected = roomRange(sx, sy, a);
    ASSERT_TRUE(s.obs->getScanRangeValidity(i)) << i;
    EXPECT_NEAR(s.obs->getScanRange(i), expected, 1e-5) << i;  // float storage
    EXPECT_EQ(s.labels[i], kWall);
  }
  // Noise: the spread of (measured - true) matches sigma.
  cfg.rangeSigma = 0.02;
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const LrfScan noisy = simulateLrf(scene, robot, cfg, seed, kStamp);
    for (std::size_t i = 0; i < 361; ++i) {
      const double e = noisy.obs->getScanRange(i) - noisy.trueRanges[i];
      sum += e, sum2 += e * e, ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.001);
}

TEST(Lrf, NoReturnBeyondMaxRange) {
  const Scene scene(room());
  LrfConfig cfg;
  cfg.rangeSigma = 0;
  cfg.maxRange = 3.0;
  const LrfScan s = simulateLrf(scene, mrpt::poses::CPose3D(5, 4, 0, 0, 0, 0), cfg, 1, kStamp);
  // Straight ahead the wall is 4.8 m away: invalid, range = maxRange, label none.
  EXPECT_FALSE(s.obs->getScanRangeValidity(180));
  EXPECT_FLOAT_EQ(s.obs->getScanRange(180), 3.0f);
  EXPECT_EQ(s.labels[180], kNone);
}

TEST(RotatingLaser, LayoutOfThePaper) {
  const RotatingLaserConfig cfg;  // 1.0 deg x 0.5 deg over 90 deg (urban paper, Sec. IV)
  const RangeImageLayout L = layoutOf(cfg);
  EXPECT_EQ(L.cols, 360u);
  EXPECT_EQ(L.rows, 181u);
  EXPECT_EQ(L.rows * L.cols, 65160u);  // "65000 range measurements"
  EXPECT_NEAR(L.elevation(0), deg2rad(-45), 1e-12);
  EXPECT_NEAR(L.elevation(180), deg2rad(45), 1e-12);
  EXPECT_NEAR(L.azimuth(180), 0.0, 1e-12);
}

TEST(RotatingLaser, RangesOverGroundAndWallMatchAnalytic) {
  const World w = parseWorld(R"(world name=w version=1
ground
box class=wall min=6,-1000,0 max=7,1000,200
)",
                             "w.world");
  const Scene scene(w);
  RotatingLaserConfig cfg;
  cfg.rangeSigma = 0;
  cfg.sensorPose = mrpt::poses::CPose3D(0, 0, 1.1, 0, 0, 0);
  const RotatingScan s = simulateRotatingScan(scene, mrpt::poses::CPose3D(), cfg, 1, kStamp);
  const auto& o = *s.obs;
  ASSERT_EQ(o.rangeImage.rows(), 181);
  ASSERT_EQ(o.rangeImage.cols(), 360);
  EXPECT_FALSE(o.range_is_depth);
  const auto layout = rangeImageLayout(o);
  ASSERT_TRUE(layout.has_value());
  EXPECT_EQ(layout->rows, 181u);
  EXPECT_NEAR(layout->elevation0, deg2rad(-45), 1e-12);
  EXPECT_NEAR(layout->azimuthStep, deg2rad(1), 1e-12);
  std::size_t points = 0;
  for (std::size_t j = 0; j < 181; ++j)
    for (std::size_t i = 0; i < 360; ++i) {
      const double el = s.layout.elevation(j), az = s.layout.azimuth(i);
      double expected = 1e9;
      ClassId cls = kNone;
      if (el < -1e-9) expected = 1.1 / std::sin(-el), cls = kGround;
      const double ca = std::cos(az) * std::cos(el);
      if (ca > 1e-9 && 6.0 / ca < expected) expected = 6.0 / ca, cls = kWall;
      const double units = o.rangeImage(static_cast<int>(j), static_cast<int>(i));
      if (expected >= cfg.maxRange) {
        EXPECT_EQ(units, 0) << j << "," << i;
        continue;
      }
      ++points;
      EXPECT_NEAR(units * o.rangeUnits, expected, 0.00051) << j << "," << i;  // 1 mm units
      EXPECT_EQ(s.labels[j * 360 + i], cls) << j << "," << i;
    }
  // points3D: one per valid pixel, in the sensor frame, consistent with the range image.
  ASSERT_TRUE(o.hasPoints3D);
  ASSERT_EQ(o.points3D_x.size(), points);
  for (std::size_t k = 0; k < o.points3D_x.size(); k += 97) {
    const auto i = o.points3D_idxs_x[k], j = o.points3D_idxs_y[k];
    const double r = o.rangeImage(j, i) * static_cast<double>(o.rangeUnits);
    const Vec3 d = s.layout.direction(j, i);
    EXPECT_NEAR(o.points3D_x[k], r * d.x, 1e-4);
    EXPECT_NEAR(o.points3D_y[k], r * d.y, 1e-4);
    EXPECT_NEAR(o.points3D_z[k], r * d.z, 1e-4);
  }
  // Row 0 is the lowest beam: it sees the ground nearest.
  EXPECT_LT(o.rangeImage(0, 180), o.rangeImage(60, 180));

  // Everything survives a rawlog round trip: image, points with their pixels, the layout.
  mrpt::io::CMemoryStream buf;
  auto ar = mrpt::serialization::archiveFrom(buf);
  ar << o;
  buf.Seek(0);
  mrpt::obs::CObservation3DRangeScan back;
  ar >> back;
  EXPECT_EQ(back.rangeImage, o.rangeImage);
  EXPECT_EQ(back.points3D_x, o.points3D_x);
  EXPECT_EQ(back.points3D_idxs_x, o.points3D_idxs_x);
  EXPECT_EQ(back.points3D_idxs_y, o.points3D_idxs_y);
  EXPECT_FLOAT_EQ(back.rangeUnits, o.rangeUnits);
  const auto backLayout = rangeImageLayout(back);
  ASSERT_TRUE(backLayout.has_value());
  EXPECT_NEAR(backLayout->elevationStep, deg2rad(0.5), 1e-12);
  EXPECT_NEAR(backLayout->azimuth0, -M_PI, 1e-12);
}

TEST(RotatingLaser, LabelsAreConsistentWithTheGeometry) {
  // Every valid return lies on the surface of a primitive of the class it is labelled with.
  const World w = parseWorld(R"(world name=w version=1
ground slope_x=0.02
box class=wall center=8,0,2 size=0.3,10,4 yaw=10
cylinder class=trunk at=3,2 height=3 radius=0.25
canopy center=3,2,3.5 radii=1.5,1.5,1 count=400 seed=2
bike at=4,-2 yaw=30
bar class=overhang from=2,-4,1.8 to=2,4,1.8 width=0.1
)",
                             "w.world");
  const Scene scene(w);
  RotatingLaserConfig cfg;
  cfg.rangeSigma = 0;
  const auto pose = robotPoseOnGround(w, 0, 0, 0.3);
  const RotatingScan s = simulateRotatingScan(scene, pose, cfg, 1, kStamp);
  const auto& o = *s.obs;
  const Transform sensor = toTransform(pose + o.sensorPose);
  std::map<ClassId, int> seen;
  for (std::size_t k = 0; k < o.points3D_x.size(); ++k) {
    const auto i = o.points3D_idxs_x[k], j = o.points3D_idxs_y[k];
    const ClassId cls = s.labels[static_cast<std::size_t>(j) * s.layout.cols + i];
    const Vec3 p = sensor.apply({o.points3D_x[k], o.points3D_y[k], o.points3D_z[k]});
    double best = 1e9;
    if (cls == kGround) best = std::abs(w.ground->heightAbove(p));
    for (const auto& prim : w.primitives)
      if (prim.cls == cls) best = std::min(best, std::abs(signedDistance(prim, p)));
    // Float points and 1 mm range units: within 2 mm of the surface.
    ASSERT_LT(best, 0.002) << className(cls) << " at " << p.x << "," << p.y << "," << p.z;
    ++seen[cls];
  }
  for (ClassId c : {kGround, kWall, kTrunk, kVegetation, kBike, kOverhang})
    EXPECT_GT(seen[c], 0) << className(c);
}

TEST(PanoramicCamera, RoundTripWithinHalfAPixel) {
  CylindricalCamera cam;  // 720 x 100, the indoor paper's panorama
  Rng rng(5);
  double worst = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u)
      for (int k = 0; k < 2; ++k) {
        const double pu = u + (k ? rng.uniform(-0.5, 0.5) : 0.0);
        const double pv = v + (k ? rng.uniform(-0.5, 0.5) : 0.0);
        const Vec3 ray = cam.pixelToRay(pu, pv);
        EXPECT_NEAR(norm(ray), 1.0, 1e-12);
        const Vec3 point = ray * rng.uniform(0.3, 30.0);
        const auto px = cam.pointToPixel(point.toPoint());
        ASSERT_TRUE(px.has_value());
        double du = std::abs(px->first - pu);
        du = std::min(du, cam.width - du);  // the seam
        worst = std::max({worst, du, std::abs(px->second - pv)});
      }
  EXPECT_LE(worst, 0.5);
  EXPECT_LT(worst, 1e-6);  // in fact exact up to rounding
  // Conventions: column W/2 looks forward, column 0 backward, azimuth decreases to the right.
  EXPECT_NEAR(cam.pointToPixel({5, 0, 0})->first, 360.0, 1e-9);
  EXPECT_NEAR(std::abs(cam.pointToPixel({-5, 1e-9, 0})->first), 0.0, 1e-6);
  EXPECT_NEAR(cam.pointToPixel({0, -5, 0})->first, 540.0, 1e-9);  // right side
  EXPECT_NEAR(cam.pointToPixel({5, 0, 0})->second, cam.cy(), 1e-9);
  EXPECT_LT(cam.pointToPixel({5, 0, 1})->second, cam.cy());  // above: upper rows
  // Vertical field of view: the top and bottom pixel edges are at +-vfov/2.
  const Vec3 top = cam.pixelToRay(0, -0.5);
  EXPECT_NEAR(std::atan2(top.z, std::hypot(top.x, top.y)), deg2rad(cam.vfovDeg / 2), 1e-12);
}

TEST(OmniStereo, RigRoundTripsThroughTheObservation) {
  OmniStereoRig rig;
  rig.camera.width = 640;
  rig.camera.height = 120;
  rig.camera.vfovDeg = 70;
  rig.baseline = 0.25;
  rig.height = 0.9;
  mrpt::obs::CObservationStereoImages obs;
  encodeRig(rig, obs);
  // Survives serialisation.
  mrpt::io::CMemoryStream buf;
  auto ar = mrpt::serialization::archiveFrom(buf);
  ar << obs;
  buf.Seek(0);
  mrpt::obs::CObservationStereoImages back;
  ar >> back;
  const auto r = decodeRig(back);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->camera.width, 640);
  EXPECT_EQ(r->camera.height, 120);
  EXPECT_NEAR(r->camera.vfovDeg, 70, 1e-9);
  EXPECT_NEAR(r->baseline, 0.25, 1e-9);
  EXPECT_NEAR(r->height, 0.9, 1e-9);
  mrpt::obs::CObservationStereoImages plain;
  EXPECT_FALSE(decodeRig(plain).has_value());
  EXPECT_NE(rigJson(rig, "OMNI").find("\"baseline_m\": 0.25"), std::string::npos);
}

TEST(OmniStereo, RenderedPairIsGeometricallyConsistent) {
  // For pixels of the upper image, the true 3D point projects into the lower image in the same
  // column with disparity f B / rho, and the lower camera sees the same surface there.
  const Scene scene(room());
  OmniStereoConfig cfg;
  cfg.pixelNoiseSigma = 0;
  const auto pose = robotPoseOnGround(scene.world(), 3, 2.5, 0.4);
  const StereoPair pair = simulateOmniStereo(scene, pose, cfg, 1, kStamp);
  const auto& rig = cfg.rig;
  ASSERT_EQ(pair.obs->imageLeft.getWidth(), 720u);
  ASSERT_EQ(pair.obs->imageLeft.getHeight(), 100u);
  ASSERT_TRUE(pair.obs->hasImageRight);
  ASSERT_TRUE(decodeRig(*pair.obs).has_value());
  const Transform robot = toTransform(pose);
  int checked = 0;
  for (int v = 0; v < 100; v += 3)
    for (int u = 0; u < 720; u += 7) {
      const float r = pair.upper.range[static_cast<std::size_t>(v) * 720 + u];
      ASSERT_GT(r, 0);
      const Vec3 local = rig.upperCenter() + rig.camera.pixelToRay(u, v) * r;  // robot frame
      const auto pl = rig.camera.pointToPixel((local - rig.lowerCenter()).toPoint());
      ASSERT_TRUE(pl.has_value());
      EXPECT_NEAR(pl->first, u, 1e-6);
      const double rho = std::hypot(local.x, local.y);
      // The upper camera sees a point lower in its image: v_upper - v_lower = f B / rho.
      EXPECT_NEAR(v - pl->second, rig.disparity(rho), 1e-6);
      const Vec3 t = rig.triangulate(u, v, rig.disparity(rho));
      EXPECT_NEAR(norm(t - local), 0.0, 1e-6);
      if (pl->second < 0 || pl->second > 99) continue;
      // The lower camera's ray through that point hits it (same surface, unoccluded here).
      const Vec3 dir = normalized(robot.rotate(local - rig.lowerCenter()));
      Hit h;
      ASSERT_TRUE(scene.cast({robot.apply(rig.lowerCenter()), dir}, 50, h));
      EXPECT_NEAR(norm(h.point - robot.apply(local)), 0.0, 1e-6);
      ++checked;
    }
  EXPECT_GT(checked, 500);
  // Rendering in place (no truth) gives the same images.
  const StereoPair fast = simulateOmniStereo(scene, pose, cfg, 1, kStamp, false);
  EXPECT_TRUE(fast.upper.rgb.empty());
  EXPECT_EQ(bytesOf(fast.obs->imageLeft), bytesOf(pair.obs->imageLeft));
  EXPECT_EQ(bytesOf(fast.obs->imageRight), bytesOf(pair.obs->imageRight));
  // Stereo needs texture: neighbouring pixels differ on the walls.
  int differing = 0;
  for (int u = 0; u + 1 < 720; ++u)
    differing += pair.upper.rgb[3 * (50 * 720 + u)] != pair.upper.rgb[3 * (50 * 720 + u + 1)];
  EXPECT_GT(differing, 360);
}

TEST(Determinism, SameSeedSameBytesOtherSeedOtherBytes) {
  auto scene = std::make_shared<const Scene>(room());
  SensorSuite suite;
  suite.lrf = LrfConfig{};
  RotatingLaserConfig rot;
  rot.azimuthStepDeg = 4;  // small, fast
  rot.elevationStepDeg = 2;
  suite.rotatingLaser = rot;
  OmniStereoConfig st;
  st.rig.camera.width = 180;
  st.rig.camera.height = 30;
  suite.omniStereo = st;
  suite.odometryErrors.sigmaTranslation = 0.01;
  SimulationOptions opts;
  auto run = [&](std::uint64_t seed) {
    opts.seed = seed;
    RobotSimulator sim(scene, suite, opts);
    std::string bytes;
    SimFrame f;
    while (sim.next(f)) {
      bytes += bytesOf(f.observations);
      bytes += bytesOf(*f.actions);
    }
    return bytes;
  };
  const std::string a = run(7), b = run(7), c = run(8);
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // A sensor's data does not depend on which other sensors are on.
  opts.seed = 7;
  RobotSimulator full(scene, suite, opts);
  SensorSuite lrfOnly;
  lrfOnly.lrf = LrfConfig{};
  lrfOnly.odometryErrors = suite.odometryErrors;
  RobotSimulator alone(scene, lrfOnly, opts);
  SimFrame f1, f2;
  ASSERT_TRUE(full.next(f1));
  ASSERT_TRUE(alone.next(f2));
  auto s1 =
      f1.observations.getObservationBySensorLabelAs<mrpt::obs::CObservation2DRangeScan::Ptr>("LRF");
  auto s2 =
      f2.observations.getObservationBySensorLabelAs<mrpt::obs::CObservation2DRangeScan::Ptr>("LRF");
  ASSERT_TRUE(s1 && s2);
  EXPECT_EQ(bytesOf(*s1), bytesOf(*s2));
}

TEST(Odometry, SystematicErrorsAreExact) {
  OdometryErrorModel m;
  m.scaleError = 0.05;
  m.turnScaleError = -0.1;
  m.headingBiasDegPerM = 1.0;
  OdometrySimulator sim(m, 1);
  sim.reset(mrpt::poses::CPose2D(0, 0, 0));
  const auto r = sim.step(mrpt::poses::CPose2D(2.0, 0, deg2rad(10)));
  EXPECT_NEAR(r.increment.x(), 2.1, 1e-12);
  EXPECT_NEAR(r.increment.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.increment.phi(), deg2rad(10 * 0.9 + 2.0), 1e-12);
  EXPECT_NEAR(r.absolute.x(), 2.1, 1e-12);
}

TEST(Odometry, RandomErrorsGrowWithTheSquareRootOfDistance) {
  OdometryErrorModel m;
  m.sigmaTranslation = 0.02;
  m.sigmaHeadingDegPerSqrtM = 0.5;
  OdometrySimulator sim(m, 9);
  double sx = 0, sxx = 0, sh = 0, shh = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto r = sim.step(mrpt::poses::CPose2D(4.0, 0, 0));  // sqrt(4) = 2
    const double ex = r.increment.x() - 4.0, eh = r.increment.phi();
    sx += ex, sxx += ex * ex, sh += eh, shh += eh * eh;
  }
  EXPECT_NEAR(sx / n, 0, 0.002);
  EXPECT_NEAR(std::sqrt(sxx / n), 0.04, 0.002);
  EXPECT_NEAR(std::sqrt(shh / n), deg2rad(1.0), deg2rad(0.05));
}

TEST(RobotSimulator, FramesCarryOdometryGroundTruthAndLabels) {
  auto scene = std::make_shared<const Scene>(room());
  SensorSuite suite;
  suite.lrf = LrfConfig{};
  SimulationOptions opts;
  opts.speed = 0.5;
  RobotSimulator sim(scene, suite, opts);
  ASSERT_EQ(sim.size(), 3u);
  SimFrame f0, f1;
  ASSERT_TRUE(sim.next(f0));
  ASSERT_TRUE(sim.next(f1));
  // Positions 3 m apart at 0.5 m/s: 6 s.
  EXPECT_NEAR(secondsOf(f1.timestamp) - secondsOf(f0.timestamp), 6.0, 1e-6);
  EXPECT_NEAR(f1.truePose.x(), 5.0, 1e-12);
  ASSERT_TRUE(f1.odometryIncrement.has_value());
  EXPECT_NEAR(f1.odometryIncrement->mean.x(), 3.0, 1e-9);  // perfect odometry by default
  ASSERT_TRUE(f1.actions);
  auto move = f1.actions->getBestMovementEstimation();
  ASSERT_TRUE(move);
  EXPECT_NEAR(move->poseChange->getMeanVal().x(), 3.0, 1e-9);
  auto gt = f1.observations.getObservationBySensorLabelAs<mrpt::obs::CObservationRobotPose::Ptr>(
      "GROUND_TRUTH");
  ASSERT_TRUE(gt);
  EXPECT_NEAR(gt->pose.mean.x(), 5.0, 1e-12);
  ASSERT_EQ(f1.labels.size(), 1u);
  EXPECT_EQ(f1.labels[0].cols, 361u);
  EXPECT_EQ(f1.labels[0].sensorLabel, "LRF");
  SimFrame f2, f3;
  ASSERT_TRUE(sim.next(f2));
  EXPECT_FALSE(sim.next(f3));
  // A missing route is a clear error.
  opts.route = "nope";
  EXPECT_THROW(RobotSimulator(scene, suite, opts), std::invalid_argument);
}

TEST(RayLabels, RoundTripAndCorruptFiles) {
  namespace fs = std::filesystem;
  const std::string dir = strata::testing::makeTempFolder("sim-labels");
  const std::string path = dir + "/ray_labels.bin";
  std::vector<LabelImage> recs(2);
  recs[0].frame = 0;
  recs[0].timestamp = 1700000000.25;
  recs[0].sensorLabel = "LRF";
  recs[0].rows = 1;
  recs[0].cols = 5;
  recs[0].classes = {kWall, kNone, kGround, kDesk, kWall};
  recs[1].frame = 3;
  recs[1].timestamp = 1700000003.5;
  recs[1].sensorLabel = "ROTATING_LASER";
  recs[1].rows = 2;
  recs[1].cols = 3;
  recs[1].classes = {kGround, kGround, kBike, kVegetation, kNone, static_cast<ClassId>('\n')};
  writeRayLabels(path, recs);
  const auto back = readRayLabels(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].frame, 3u);
  EXPECT_NEAR(back[1].timestamp, 1700000003.5, 1e-6);
  EXPECT_EQ(back[1].sensorLabel, "ROTATING_LASER");
  EXPECT_EQ(back[1].classes, recs[1].classes);
  EXPECT_EQ(back[0].at(0, 3), kDesk);
  const auto idx = indexRayLabels(back);
  ASSERT_EQ(idx.count({3, "ROTATING_LASER"}), 1u);

  // Truncated: names the file and the record.
  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 4);
  try {
    readRayLabels(path);
    FAIL() << "no error";
  } catch (const strata::DataError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.record(), 1u);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "not a label file\n";
  EXPECT_THROW(readRayLabels(path), strata::DataError);
  EXPECT_THROW(readRayLabels(dir + "/missing.bin"), strata::DataError);
  recs[0].sensorLabel = "has space";
  EXPECT_THROW(writeRayLabels(path, recs), strata::OutputError);
  fs::remove_all(dir);
}
