// model_localizer on frames of the generated office test rawlog
// (datasets/worlds/generate_rawlogs.sh -> datasets/worlds/generated/office_test.rawlog.gz; the
// ctest fixture `generated_rawlogs` writes it), read as the host reads it, against the office
// model from the world's true quads: LRF + texture (no stereo matching here, to stay fast).
#include "model_localizer/plugin.h"
#include "office_model.h"

#include "rawlog_source/rawlog_reader.h"
#include "sim_world/world_parser.h"

#include <strata/testing.h>

#include <gtest/gtest.h>

#include <filesystem>

namespace ml = strata::model_localizer;
namespace sw = strata::sim_world;
namespace fs = std::filesystem;

TEST(OfficeRawlog, Table1ProtocolOnGeneratedTestFrames) {
  const std::string rawlog =
      std::string(STRATA_SOURCE_DIR) + "/datasets/worlds/generated/office_test.rawlog.gz";
  if (!fs::exists(rawlog))
    GTEST_SKIP() << rawlog << " is missing (datasets/worlds/generate_rawlogs.sh writes it)";
  const sw::Scene scene(
      sw::loadWorld(std::string(STRATA_SOURCE_DIR) + "/datasets/worlds/office.world"));
  ml::testing::TrueModelOptions mo;
  mo.textureRenderSize = 32;
  ml::Model model;
  model.segments = ml::testing::trueSegments(scene, mo);
  model.candidates = ml::testing::routeCandidates(scene.world(), "acquisition");
  const std::string dir = strata::testing::makeTempFolder("ml-rawlog-model");
  ml::writeModel(dir, model);
  strata::testing::Harness<ml::ModelLocalizer> h({{"model_dir", dir}, {"use_stereo", "false"}});
  strata::rawlog_source::RawlogReaderOptions ro;
  ro.frames.first = 100;
  ro.frames.last = 119;  // the lab's east side and the turn north
  strata::rawlog_source::RawlogReader reader(rawlog, ro);
  strata::Frame f;
  std::size_t n = 0;
  while (reader.next(f)) {
    f.index = n++;
    ASSERT_TRUE(f.groundTruth) << f.sourceRecord;
    h.plugin().process(f);
    ASSERT_TRUE(f.pose);
    f = strata::Frame{};
  }
  ASSERT_EQ(n, 20u);
  h.finish();
  const auto rows = h.plugin().table();
  ASSERT_EQ(rows.size(), 4u);
  for (const strata::TableRow& r : rows) {
    EXPECT_EQ(r.testData, 20u);
    EXPECT_GE(r.correctGeometry, r.correctTexture);
  }
  // 100 candidates, 20 kept (paper: 87 %), LRF geometry + texture only.
  EXPECT_GE(rows[3].successRate, 90.0);
  fs::remove_all(dir);
  fs::remove_all(h.outputDir());
}
