// Unit tests of the model_localizer core (no host, no data files): Table I arithmetic, the model
// files and their errors, distance distributions, the local map, texture matching, and the
// plugin through the harness on a synthetic room.
#include <strata/place_recognition.h>
#include "model_localizer/geometry_matching.h"
#include "model_localizer/localizer_core.h"
#include "model_localizer/model_files.h"
#include "model_localizer/observations.h"
#include "model_localizer/plugin.h"
#include "model_localizer/texture_matching.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/testing.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

namespace ml = strata::model_localizer;
namespace fs = std::filesystem;

namespace {

std::string readText(const std::string& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

strata::CandidateScore score(std::size_t frame, std::size_t cand, double geo, double tex,
                             double d) {
  strata::CandidateScore s;
  s.frame = frame;
  s.candidate = cand;
  s.geometrySad = geo;
  s.textureSad = tex;
  s.distanceToTruth = d;
  return s;
}

/// 4 x 4 squares of random colours (seeded by the segment).
ml::RgbImage checker(int seed) {
  ml::RgbImage t;
  t.width = t.height = ml::kTextureSize;
  t.rgb.resize(3 * 256 * 256);
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_int_distribution<int> d(0, 255);
  std::uint8_t colours[16][3];
  for (auto& c : colours)
    for (auto& k : c) k = static_cast<std::uint8_t>(d(rng));
  for (int r = 0; r < 256; ++r)
    for (int c = 0; c < 256; ++c) std::copy_n(colours[(r / 64) * 4 + c / 64], 3, t.at(c, r));
  return t;
}

/// A 6 x 4 m room (walls in every layer, 0.5 m pieces) with a 1 x 1 m box in layer 1-3 only.
ml::Model room(bool textures) {
  ml::Model m;
  auto addLine = [&](double ax, double ay, double bx, double by, int layer, double z0, double z1) {
    const double len = std::hypot(bx - ax, by - ay);
    const int n = std::max(1, static_cast<int>(std::ceil(len / 0.5)));
    for (int k = 0; k < n; ++k) {
      ml::ModelSegment s;
      s.index = static_cast<int>(m.segments.size());
      s.layer = layer;
      s.ax = ax + (bx - ax) * k / n;
      s.ay = ay + (by - ay) * k / n;
      s.bx = ax + (bx - ax) * (k + 1) / n;
      s.by = ay + (by - ay) * (k + 1) / n;
      s.zMin = z0;
      s.zMax = z1;
      if (textures) s.texture = checker(s.index);
      m.segments.push_back(s);
    }
  };
  const double z[5] = {0.0, 0.60, 0.85, 1.20, 1.60};
  for (int l = 0; l < 4; ++l) {
    const double x[4] = {0, 6, 6, 0}, y[4] = {0, 0, 4, 4};
    for (int i = 0; i < 4; ++i)
      addLine(x[i], y[i], x[(i + 1) % 4], y[(i + 1) % 4], l, z[l], z[l + 1]);
    if (l >= 1) {
      const double bx[4] = {4, 5, 5, 4}, by[4] = {1, 1, 2, 2};
      for (int i = 0; i < 4; ++i)
        addLine(bx[i], by[i], bx[(i + 1) % 4], by[(i + 1) % 4], l, z[l], z[l + 1]);
    }
  }
  for (int i = 0; i < 10; ++i) m.candidates.push_back({double(i), 0.5 + 0.5 * i, 3.0 - 0.2 * i, 0});
  return m;
}

/// Ideal local points of the room seen from (x, y, yaw): per layer, per degree, the nearest
/// segment, in the robot frame (what a noise-free LRF / stereo would give).
std::vector<ml::LocalPoint> idealPoints(const ml::Model& m, double x, double y, double yaw) {
  ml::GeometryOptions o;
  o.bins = 720;
  o.maxDistance = 20;
  const ml::DistanceDistribution d = ml::modelDistribution(m.segments, x, y, o);
  std::vector<ml::LocalPoint> pts;
  for (int l = 0; l < ml::kLayers; ++l)
    for (int j = 0; j < o.bins; ++j) {
      const double r = d.at(l, j);
      if (r >= o.maxDistance) continue;
      const double a = (j + 0.5) * o.binWidth() - yaw;
      pts.push_back({static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                     static_cast<std::uint8_t>(l)});
    }
  return pts;
}

}  // namespace

TEST(Table1, SubsetIsEveryNth) {
  const auto s = strata::candidateSubset(100, 50);
  ASSERT_EQ(s.size(), 50u);
  EXPECT_EQ(s[0], 0u);
  EXPECT_EQ(s[1], 2u);
  EXPECT_EQ(s[49], 98u);
  EXPECT_EQ(strata::candidateSubset(10, 20).size(), 10u);
}

TEST(Table1, CountsCorrectGeometryTextureAndGeometryOnly) {
  // 4 candidates, 3 frames; rows 4/2 and 2/1 (subset {0, 2}).
  std::vector<strata::CandidateScore> s;
  // frame 0: geometry ranks 1, 0, 2, 3; candidate 0 is correct and best by texture.
  s.push_back(score(0, 0, 2.0, 1.0, 0.5));
  s.push_back(score(0, 1, 1.0, 5.0, 3.0));
  s.push_back(score(0, 2, 3.0, 0.5, 4.0));
  s.push_back(score(0, 3, 4.0, 9.0, 5.0));
  // frame 1: nothing correct.
  for (std::size_t c = 0; c < 4; ++c) s.push_back(score(1, c, double(c), double(c), 2.0));
  // frame 2: the correct one (3) is ranked last by geometry.
  s.push_back(score(2, 0, 1.0, 2.0, 3.0));
  s.push_back(score(2, 1, 2.0, 1.0, 3.0));
  s.push_back(score(2, 2, 3.0, 3.0, 3.0));
  s.push_back(score(2, 3, 4.0, 0.1, 1.0));
  const auto t = strata::computeTable1(s, 4, {{4, 2}, {2, 1}, {8, 2}}, 1.5);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].testData, 3u);
  EXPECT_EQ(t[0].correctGeometry, 1u);      // frame 0 (kept 1, 0)
  EXPECT_EQ(t[0].correctTexture, 1u);       // frame 0 picks 0 (texture 1.0 < 5.0)
  EXPECT_EQ(t[0].correctGeometryOnly, 0u);  // frame 0's best geometry is 1 (wrong)
  EXPECT_NEAR(t[0].successRate, 100.0 / 3, 1e-9);
  // 2/1: subset {0, 2}; frame 0 keeps 0 (geo 2 < 3): correct by geometry and texture.
  EXPECT_EQ(t[1].correctGeometry, 1u);
  EXPECT_EQ(t[1].correctTexture, 1u);
  EXPECT_EQ(t[1].correctGeometryOnly, 1u);
  EXPECT_FALSE(t[2].available);
  EXPECT_NE(strata::table1Markdown(t, 1.5).find("| 3 | 4 | 2 | 1 | 1 | 33.3 |"), std::string::npos);
}

TEST(Table1, KeptSeparationPassesOverNeighboursOfKeptCandidates) {
  // Candidates 0.2 m apart on a line; geometry ranks 0, 1, 2, 3, 4.
  std::vector<strata::CandidateScore> s;
  for (std::size_t c = 0; c < 5; ++c) {
    s.push_back(score(0, c, double(c), 1.0, 0.0));
    s.back().candidateX = 0.2 * static_cast<double>(c);
  }
  const auto all = strata::candidateSubset(5, 5);
  EXPECT_EQ(strata::keptAfterGeometry(s, all, 3), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(strata::keptAfterGeometry(s, all, 3, 0.3), (std::vector<std::size_t>{0, 2, 4}));
  EXPECT_EQ(strata::keptAfterGeometry(s, all, 3, 0.5), (std::vector<std::size_t>{0, 3}));
}

TEST(Table1, RowsParseAndScoresRoundTrip) {
  const auto rows = strata::parseTableRows("50/5, 50/10,100/10 100/20");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[3].candidates, 100u);
  EXPECT_EQ(rows[3].kept, 20u);
  EXPECT_THROW(strata::parseTableRows("50-5"), std::invalid_argument);
  EXPECT_THROW(strata::parseTableRows("5/10"), std::invalid_argument);
  std::vector<strata::CandidateScore> s = {score(3, 1, 2.5, 7.25, 0.75), score(3, 2, 1.0, NAN, 2.0),
                                           score(3, 0, 1.5, HUGE_VAL, 1.0)};
  s[0].orientation = 0.5;
  const std::string dir = strata::testing::makeTempFolder("ml-scores");
  strata::writeTextFile(dir + "/s.csv", strata::scoresCsv(s));
  const auto back = strata::readScoresCsv(dir + "/s.csv");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_NEAR(back[0].orientation, 0.5, 1e-6);
  EXPECT_DOUBLE_EQ(back[0].textureSad, 7.25);
  EXPECT_TRUE(std::isnan(back[1].textureSad));
  EXPECT_TRUE(std::isinf(back[2].textureSad));
  strata::writeTextFile(dir + "/bad.csv", strata::scoresCsv(s) + "3,1,2,x,1,1,1,1,1,1,1,1\n");
  try {
    strata::readScoresCsv(dir + "/bad.csv");
    FAIL();
  } catch (const strata::DataError& e) {
    EXPECT_EQ(e.record(), 5u);
  }
  fs::remove_all(dir);
}

TEST(ModelFiles, RoundTripAndErrorsNameFileAndLine) {
  const std::string dir = strata::testing::makeTempFolder("ml-model");
  ml::Model m = room(true);
  ml::writeModel(dir, m);
  const ml::Model back = ml::loadModel(dir);
  ASSERT_EQ(back.segments.size(), m.segments.size());
  ASSERT_EQ(back.candidates.size(), 10u);
  EXPECT_NEAR(back.candidates[3].x, 2.0, 1e-9);
  EXPECT_EQ(back.segments[5].texturePath, "textures/seg_5.png");
  EXPECT_EQ(back.segments[5].texture.rgb, m.segments[5].texture.rgb);
  EXPECT_NEAR(back.segments[7].bx, m.segments[7].bx, 1e-9);

  const std::string csv = readText(dir + "/segments.csv");
  auto expectError = [&](const std::string& text, std::size_t record, const std::string& what) {
    strata::writeTextFile(dir + "/segments.csv", text);
    try {
      ml::readSegments(dir + "/segments.csv");
      ADD_FAILURE() << "no error for " << what;
    } catch (const strata::DataError& e) {
      EXPECT_EQ(e.record(), record) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("segments.csv"), std::string::npos) << e.what();
    }
  };
  const std::string header = std::string(ml::kSegmentsHeader) + "\n";
  expectError("index,layer\n", 1, "header");
  expectError(header + "0,0,0,0,1,0,0,0.6,,-1,0\n0,1,0,0,1\n", 3, "11 comma-separated");
  expectError(header + "0,0,0,0,1,0,0,0.6,,-1,0\n1,7,0,0,1,0,0,0.6,,-1,0\n", 3, "layer");
  expectError(header + "0,0,0,abc,1,0,0,0.6,,-1,0\n", 2, "'ay'");
  expectError(header + "0,0,0,0,1,0,0.6,0.6,,-1,0\n", 2, "z_max");
  expectError(header + "0,0,0,0,1,0,0,0.6,,-1,0\n0,0,0,0,1,0,0,0.6,,-1,0\n", 3, "duplicate");
  expectError(header + "0,0,0,0,1,0,0,0.6,textures/none.png,-1,0\n", 2, "does not exist");
  // A texture of the wrong size names the PNG.
  ml::RgbImage small;
  small.width = small.height = 8;
  small.rgb.assign(3 * 64, 7);
  ml::writePng(dir + "/textures/small.png", small);
  strata::writeTextFile(dir + "/segments.csv",
                        header + "0,0,0,0,1,0,0,0.6,textures/small.png,3,10\n");
  try {
    ml::readSegments(dir + "/segments.csv");
    ADD_FAILURE();
  } catch (const strata::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("256 x 256"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("small.png"), std::string::npos) << e.what();
  }
  strata::writeTextFile(dir + "/segments.csv", csv);
  strata::writeTextFile(dir + "/candidates.tum", "0 1 2 0 0 0 0 1\nbad line\n");
  EXPECT_THROW(ml::loadModel(dir), strata::DataError);
  fs::remove_all(dir);
}

TEST(Geometry, ModelDistributionIsTheRayDistance) {
  const ml::Model m = room(false);
  ml::GeometryOptions o;  // 360 bins, 3 m
  const auto d = ml::modelDistribution(m.segments, 1.0, 2.0, o);
  // Bin 180 looks west (x = 0): 1 m; bin 90 looks north (y = 4): 2 m; bin 0 east: beyond 3 m.
  EXPECT_NEAR(d.at(0, 180), 1.0 / std::cos(0.5 * M_PI / 180), 1e-3);
  EXPECT_NEAR(d.at(2, 90), 2.0 / std::cos(0.5 * M_PI / 180), 1e-3);
  EXPECT_FLOAT_EQ(d.at(1, 0), 3.0f);
  // The box (layers 1-3 only) at x = 4 seen from (3, 1.5): 1 m east in layer 2, wall in layer 0.
  const auto e = ml::modelDistribution(m.segments, 3.0, 1.5, o);
  EXPECT_NEAR(e.at(2, 0), 1.0, 1e-3);
  EXPECT_FLOAT_EQ(e.at(0, 0), 3.0f);
}

TEST(Geometry, SadIsMinimalAtTheTruePoseAndOrientation) {
  const ml::Model m = room(false);
  ml::GeometryOptions o;
  const double x = 2.2, y = 1.4, yaw = 37.0 * M_PI / 180;
  const auto local = ml::localDistribution(idealPoints(m, x, y, yaw), o);
  const auto atTruth = ml::matchDistributions(ml::modelDistribution(m.segments, x, y, o), local);
  EXPECT_NEAR(atTruth.yaw * 180 / M_PI, 37.0, 1.01);
  EXPECT_LT(atTruth.sad, 0.02 * atTruth.comparedBins);  // quantisation only: < 2 cm per bin
  for (double dx : {-1.0, -0.5, 0.5, 1.0})
    for (double dy : {-0.5, 0.0, 0.5}) {
      const auto other =
          ml::matchDistributions(ml::modelDistribution(m.segments, x + dx, y + dy, o), local);
      EXPECT_GT(other.sad, atTruth.sad + 5.0) << dx << " " << dy;
    }
  // Unobserved bins are left out: dropping half the points does not change the best shift.
  auto pts = idealPoints(m, x, y, yaw);
  std::vector<ml::LocalPoint> half;
  for (const auto& p : pts)
    if (p.y > 0) half.push_back(p);
  const auto h = ml::matchDistributions(ml::modelDistribution(m.segments, x, y, o),
                                        ml::localDistribution(half, o));
  EXPECT_NEAR(h.yaw * 180 / M_PI, 37.0, 1.01);
  EXPECT_LT(h.comparedBins, atTruth.comparedBins);
}

// bin_difference_cap: an object the model lacks (a chair 0.5 m in front of the robot over 40
// bins) adds at most the cap per bin, so the true orientation still wins; without the cap it
// costs its full 2+ m per bin. sadAtShift() and matchDistributions() agree on the capped sum.
TEST(Geometry, DifferenceCapBoundsUnmodelledObjects) {
  const ml::Model m = room(false);
  ml::GeometryOptions o;
  const double x = 2.2, y = 1.4, yaw = 37.0 * M_PI / 180;
  auto pts = idealPoints(m, x, y, yaw);
  for (int k = 0; k < 400; ++k) {  // the chair: layers 0-3, azimuths 0..40 deg, 0.5 m
    const double a = (k % 100) * 0.4 * M_PI / 180;
    pts.push_back({static_cast<float>(0.5 * std::cos(a)), static_cast<float>(0.5 * std::sin(a)),
                   static_cast<std::uint8_t>(k / 100)});
  }
  const auto model = ml::modelDistribution(m.segments, x, y, o);
  const auto local = ml::localDistribution(pts, o);
  const auto plain = ml::matchDistributions(model, local);
  const auto capped = ml::matchDistributions(model, local, 1, 1, 0.3);
  EXPECT_NEAR(capped.yaw * 180 / M_PI, 37.0, 1.01);
  EXPECT_LT(capped.sad, plain.sad - 50.0);
  EXPECT_NEAR(ml::sadAtShift(model, local, capped.shift, 0.3), capped.sad, 1e-3 * capped.sad);
  EXPECT_NEAR(ml::sadAtShift(model, local, plain.shift), plain.sad, 1e-3 * plain.sad);
  // Every bin adds at most the cap.
  EXPECT_LE(capped.sad, 0.3 * capped.comparedBins + 1e-6);
}

TEST(LocalMap, ChainsFramesByOdometryIntoTheCurrentFrame) {
  // A world point (3, 1) seen from poses p0 = (0, 0, 0) and p1 = p0 + (1, 0.5, 30 deg).
  const ml::Pose2 p0{0, 0, 0}, inc{1, 0.5, M_PI / 6};
  const ml::Pose2 p1 = ml::compose(p0, inc);
  auto local = [](const ml::Pose2& p, double wx, double wy) {
    const ml::Pose2 inv = ml::inverse(p);
    const double c = std::cos(inv.yaw), s = std::sin(inv.yaw);
    return ml::LocalPoint{static_cast<float>(inv.x + c * wx - s * wy),
                          static_cast<float>(inv.y + s * wx + c * wy), 1};
  };
  ml::LocalMapBuilder b(2);
  b.push({local(p0, 3, 1)}, {});
  b.push({local(p1, 3, 1)}, inc);
  const auto pts = b.points();
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_NEAR(pts[0].x, pts[1].x, 1e-5);
  EXPECT_NEAR(pts[0].y, pts[1].y, 1e-5);
  b.push({}, inc);
  b.push({}, inc);
  EXPECT_EQ(b.size(), 2u);
  EXPECT_TRUE(b.points().empty());
}

TEST(Observations, LrfPointsInTheRobotFrame) {
  mrpt::obs::CObservation2DRangeScan scan;
  scan.aperture = static_cast<float>(M_PI);
  scan.rightToLeft = true;
  scan.resizeScan(3);
  for (int i = 0; i < 3; ++i) {
    scan.setScanRange(i, 2.0f);
    scan.setScanRangeValidity(i, i != 2);
  }
  scan.sensorPose = mrpt::poses::CPose3D(0.2, 0, 0.35, 0, 0, 0);
  const auto p = ml::lrfPoints(scan);
  ASSERT_EQ(p.size(), 2u);  // the invalid beam is dropped
  EXPECT_NEAR(p[0].x, 0.2, 1e-5);
  EXPECT_NEAR(p[0].y, -2.0, 1e-5);
  EXPECT_NEAR(p[1].x, 2.2, 1e-5);
  EXPECT_EQ(p[1].layer, 0);
}

TEST(Texture, SadIsZeroAtTheRenderingPoseAndGrowsAway) {
  const ml::Model m = room(true);
  strata::CylindricalPanorama cam;  // 720 x 100, 60 deg
  const double h = 1.3;
  ml::RgbImage mask;
  const ml::RgbImage view = ml::renderModelView(m.segments, cam, h, 2.0, 2.5, 0.3, 10.0, &mask);
  std::size_t mapped = 0;
  for (std::size_t i = 0; i < mask.rgb.size(); i += 3) mapped += mask.rgb[i] ? 1 : 0;
  EXPECT_GT(mapped, 0.5 * cam.width * cam.height);
  ml::TextureOptions o;
  const auto at = ml::matchTexture(m.segments, view, cam, h, 2.0, 2.5, 0.3, o);
  EXPECT_EQ(at.mapped, mapped);
  EXPECT_NEAR(at.sad, 0.0, 1e-9);
  const auto rotated = ml::matchTexture(m.segments, view, cam, h, 2.0, 2.5, 0.3 + 0.2, o);
  const auto moved = ml::matchTexture(m.segments, view, cam, h, 2.6, 2.5, 0.3, o);
  EXPECT_GT(rotated.sad, 20.0);
  EXPECT_GT(moved.sad, 20.0);
  // A wrong image size gives no score.
  ml::RgbImage wrong = view;
  wrong.width = 360;
  EXPECT_TRUE(std::isinf(ml::matchTexture(m.segments, wrong, cam, h, 2, 2.5, 0.3, o).sad));
}

TEST(Plugin, LocalizesInTheSyntheticRoomAndWritesTable1) {
  const std::string dir = strata::testing::makeTempFolder("ml-room");
  ml::Model m = room(true);
  ml::writeModel(dir, m);
  strata::testing::Harness<ml::ModelLocalizer> h(
      {{"model_dir", dir}, {"kept", "3"}, {"table_rows", "10/3, 5/2"}});
  strata::CylindricalPanorama cam;
  strata::OmniStereoRig rig;
  rig.camera = cam;
  // Test frames at the candidates 2 and 5, moved by 0.1 m, heading 20 deg; the odometry is exact.
  std::size_t idx = 0;
  for (std::size_t c : {2u, 5u}) {
    const double x = m.candidates[c].x + 0.1, y = m.candidates[c].y, yaw = 20 * M_PI / 180;
    strata::Frame f;
    f.index = idx++;
    f.groundTruth = mrpt::poses::CPose3D(x, y, 0, yaw, 0, 0);
    auto cloud = mrpt::obs::CObservation3DRangeScan::Create();
    cloud->sensorLabel = "OMNI_POINTS";
    cloud->hasPoints3D = true;
    cloud->sensorPose = mrpt::poses::CPose3D(0, 0, 1.3, 0, 0, 0);
    for (const auto& p : idealPoints(m, x, y, yaw)) {
      if (p.layer == 0) continue;
      const double z[4] = {0, 0.7, 1.0, 1.4};
      cloud->points3D_x.push_back(p.x);
      cloud->points3D_y.push_back(p.y);
      cloud->points3D_z.push_back(static_cast<float>(z[p.layer] - 1.3));
    }
    f.observations.insert(cloud);
    auto stereo = mrpt::obs::CObservationStereoImages::Create();
    strata::encodeRig(rig, *stereo);
    const ml::RgbImage view =
        ml::renderModelView(m.segments, cam, rig.upperCenter().z, x, y, yaw, 10);
    stereo->imageLeft.resize(cam.width, cam.height, mrpt::img::CH_RGB);
    const bool bgr = stereo->imageLeft.getChannelsOrder() == "BGR";
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        auto* px = stereo->imageLeft.ptr<std::uint8_t>(u, v);
        const auto* s = view.at(u, v);
        px[0] = bgr ? s[2] : s[0];
        px[1] = s[1];
        px[2] = bgr ? s[0] : s[2];
      }
    f.observations.insert(stereo);
    // The localizer starts a new local map per frame only through the odometry: give the
    // second frame the true increment.
    if (f.index == 1) {
      const mrpt::poses::CPose3D prev(m.candidates[2].x + 0.1, m.candidates[2].y, 0, yaw, 0, 0);
      mrpt::poses::CPose3DPDFGaussian inc;
      inc.mean = *f.groundTruth - prev;
      f.odometryIncrement = inc;
    }
    h.plugin().process(f);
    ASSERT_TRUE(f.pose);
    // The chosen candidate stands 0.1 m from the test position: its best orientation (geometry
    // in 1 deg bins, refined by texture) is within 2 deg of the true heading.
    EXPECT_NEAR(f.pose->yaw() * 180 / M_PI, 20.0, 2.0);
    EXPECT_LT(std::hypot(f.pose->x() - x, f.pose->y() - y), 0.15);
  }
  h.finish();
  const auto t = h.plugin().table();
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].testData, 2u);
  EXPECT_EQ(t[0].correctTexture, 2u);
  EXPECT_TRUE(fs::exists(h.outputDir() + "/table1.md"));
  EXPECT_TRUE(fs::exists(h.outputDir() + "/trajectory.tum"));
  const auto scores = strata::readScoresCsv(h.outputDir() + "/localization_scores.csv");
  EXPECT_EQ(scores.size(), 20u);
  fs::remove_all(dir);
  fs::remove_all(h.outputDir());
}

TEST(Plugin, BadConfigurationsAreConfigErrors) {
  const std::string dir = strata::testing::makeTempFolder("ml-cfg");
  ml::writeModel(dir, room(false));
  using H = strata::testing::Harness<ml::ModelLocalizer>;
  EXPECT_THROW(H({{"model_dir", dir}, {"candidates", "11"}}), strata::ConfigError);
  EXPECT_THROW(H({{"model_dir", dir}, {"candidates", "many"}}), strata::ConfigError);
  EXPECT_THROW(H({{"model_dir", dir}, {"table_rows", "10-3"}}), strata::ConfigError);
  EXPECT_THROW(H({{"model_dir", dir}, {"layer2_min", "0.5"}}), strata::ConfigError);
  EXPECT_THROW(H({{"model_dir", dir + "/missing"}}), strata::DataError);
  H ok({{"model_dir", dir}, {"candidates", "5"}});
  fs::remove_all(dir);
}
