// model_localizer on the simulated office (datasets/worlds/office.world), with a model built
// from the world's true walls and furniture (office_model.h) and test frames simulated in
// process along the world's `test` route: the distance-distribution SAD at the true pose, and
// the Table I protocol on a window of test positions.
#include "model_localizer/geometry_matching.h"
#include "model_localizer/localizer_core.h"
#include "model_localizer/observations.h"
#include "model_localizer/plugin.h"
#include "office_model.h"

#include "sim_world/robot_simulator.h"
#include "sim_world/world_parser.h"

#include <strata/testing.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

namespace ml = strata::model_localizer;
namespace sw = strata::sim_world;
namespace fs = std::filesystem;

namespace {

std::shared_ptr<const sw::Scene> officeScene() {
  static std::shared_ptr<const sw::Scene> scene = std::make_shared<const sw::Scene>(
      sw::loadWorld(std::string(STRATA_SOURCE_DIR) + "/datasets/worlds/office.world"));
  return scene;
}

sw::SensorSuite suite(bool stereo) {
  sw::SensorSuite s;
  s.lrf = sw::LrfConfig{};
  if (stereo) s.omniStereo = sw::OmniStereoConfig{};
  return s;
}

/// Simulated test-route frames first..last as the host would hand them to the localizer, with
/// omnistereo points from the true ranges (office_model.h).
std::vector<strata::Frame> testFrames(std::size_t first, std::size_t last, bool images) {
  sw::SimulationOptions so;
  so.route = "test";
  so.first = first;
  so.last = last;
  so.seed = 7;
  sw::RobotSimulator sim(officeScene(), suite(images), so);
  const strata::OmniStereoRig rig;
  std::vector<strata::Frame> out;
  sw::SimFrame sf;
  while (sim.next(sf)) {
    strata::Frame f;
    f.index = sf.position;
    f.timestamp = sf.timestamp;
    f.observations = sf.observations;
    f.odometryIncrement = sf.odometryIncrement;
    f.groundTruth = sf.truePose;
    f.observations.insert(
        ml::testing::truthStereoPoints(*officeScene(), sf.truePose, rig, 0.3, 11 + sf.position, 2));
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

TEST(OfficeGeometry, SadIsMinimalAtTheTruePoseForACandidateAtTheTestPosition) {
  ml::testing::TrueModelOptions mo;
  mo.textures = false;
  const auto segments = ml::testing::trueSegments(*officeScene(), mo);
  ASSERT_GT(segments.size(), 300u);
  ml::GeometryOptions g;
  for (std::size_t k : {15u, 60u, 100u, 135u}) {
    const auto frames = testFrames(k - 9, k, false);
    ASSERT_EQ(frames.size(), 10u);
    ml::LocalMapBuilder map(10);
    for (const strata::Frame& f : frames) {
      auto pts = ml::lrfPoints(*f.find<mrpt::obs::CObservation2DRangeScan>());
      const auto st =
          ml::stereoPoints(*f.find<mrpt::obs::CObservation3DRangeScan>("OMNI_POINTS"), g);
      pts.insert(pts.end(), st.begin(), st.end());
      const auto& m = f.odometryIncrement->mean;
      map.push(std::move(pts), {m.x(), m.y(), m.yaw()});
    }
    const auto local = ml::localDistribution(map.points(), g);
    const auto& truth = *frames.back().groundTruth;
    const auto atTruth =
        ml::matchDistributions(ml::modelDistribution(segments, truth.x(), truth.y(), g), local);
    double dyaw = std::remainder(atTruth.yaw - truth.yaw(), 2 * M_PI) * 180 / M_PI;
    EXPECT_LE(std::abs(dyaw), 2.0) << "position " << k;
    // Every position 1 m and 1.5 m away scores worse.
    for (double r : {1.0, 1.5})
      for (int a = 0; a < 8; ++a) {
        const double x = truth.x() + r * std::cos(a * M_PI / 4),
                     y = truth.y() + r * std::sin(a * M_PI / 4);
        const auto other = ml::matchDistributions(ml::modelDistribution(segments, x, y, g), local);
        EXPECT_GT(other.sad, atTruth.sad) << "position " << k << " offset " << r << " dir " << a;
      }
    // The SAD at the true position is minimal over the orientation as well: shifted by 10 deg
    // it is worse.
    const auto md = ml::modelDistribution(segments, truth.x(), truth.y(), g);
    EXPECT_GT(ml::sadAtShift(md, local, (atTruth.shift + 10) % g.bins), atTruth.sad);
    EXPECT_GT(ml::sadAtShift(md, local, (atTruth.shift + g.bins - 10) % g.bins), atTruth.sad);
  }
}

TEST(OfficeTable1, ProtocolOnAWindowOfTestPositions) {
  ml::testing::TrueModelOptions mo;
  mo.textureRenderSize = 32;
  const auto scene = officeScene();
  ml::Model model;
  model.segments = ml::testing::trueSegments(*scene, mo);
  model.candidates = ml::testing::routeCandidates(scene->world(), "acquisition");
  ASSERT_EQ(model.candidates.size(), 100u);
  const std::string dir = strata::testing::makeTempFolder("ml-office-model");
  ml::writeModel(dir, model);
  strata::testing::Harness<ml::ModelLocalizer> h({{"model_dir", dir}});
  // 24 consecutive test positions through the lab door and into the room.
  auto frames = testFrames(40, 63, true);
  for (strata::Frame& f : frames) h.plugin().process(f);
  h.finish();
  const auto rows = h.plugin().table();
  ASSERT_EQ(rows.size(), 4u);
  for (const strata::TableRow& r : rows) {
    EXPECT_EQ(r.testData, 24u);
    EXPECT_GE(r.correctGeometry, r.correctTexture);
    RecordProperty(
        "success_" + std::to_string(r.spec.candidates) + "_" + std::to_string(r.spec.kept),
        std::to_string(r.successRate));
  }
  // Table I's best row (100 candidates, 20 kept): paper 87 %.
  EXPECT_GE(rows[3].successRate, 90.0);
  EXPECT_GE(rows[3].correctGeometry, 23u);
  EXPECT_TRUE(fs::exists(h.outputDir() + "/table1.csv"));
  fs::remove_all(dir);
  fs::remove_all(h.outputDir());
}
