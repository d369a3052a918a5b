// Tests on the SENA rawlog of Debian's mrpt-common (always installed by the project setup).
#include "rawlog_source/rawlog_source_plugin.h"
#include "rawlog_source_test_util.h"

#include <strata/registry.h>

TEST_F(RawlogSourceTest, SenaMatchesCRawlogFrameByFrame) {
  const auto expected = expectedFromCRawlog(kSena);
  ASSERT_GT(expected.size(), 200u);
  RawlogReader reader(kSena);
  const auto frames = readAll(reader);
  EXPECT_EQ(reader.layout(), Layout::SensoryFrames);
  EXPECT_EQ(reader.compression(), Compression::Gzip);
  ASSERT_EQ(frames.size(), expected.size());
  std::size_t withOdometry = 0, expectedWithOdometry = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(f.observations.size(), expected[i].observations);
    EXPECT_EQ(f.timestamp, expected[i].time);
    ASSERT_EQ(f.odometryIncrement.has_value(), expected[i].increment.has_value());
    if (expected[i].increment) {
      ++expectedWithOdometry;
      ++withOdometry;
      EXPECT_NEAR(f.odometryIncrement->mean.x(), expected[i].increment->x(), 1e-9);
      EXPECT_NEAR(f.odometryIncrement->mean.y(), expected[i].increment->y(), 1e-9);
      EXPECT_NEAR(f.odometryIncrement->mean.yaw(), expected[i].increment->phi(), 1e-9);
      ASSERT_TRUE(f.actions);
      EXPECT_GT(f.odometryIncrement->cov(0, 0), 0.0);  // the action's uncertainty is kept
    }
    EXPECT_EQ(f.sourceRecord.rfind(kSena + "#", 0), 0u);
    ASSERT_TRUE(f.find<mrpt::obs::CObservation2DRangeScan>());
  }
  EXPECT_EQ(withOdometry, expectedWithOdometry);
  EXPECT_GE(withOdometry, expected.size() - 1);
  EXPECT_EQ(reader.stats().framesWithIncrement, withOdometry);
  EXPECT_DOUBLE_EQ(reader.progress(), 1.0);
}

TEST_F(RawlogSourceTest, TruncatedPlainFileGivesRecordAndKeepsEarlierFrames) {
  const auto expected = expectedFromCRawlog(kSena);
  const std::string bytes = strata::test::readUncompressed(kSena);
  strata::test::writeBytes(file("full.rawlog"), bytes);
  strata::test::writeBytes(file("cut.rawlog"), bytes.substr(0, bytes.size() * 6 / 10));

  RawlogReader full(file("full.rawlog"));
  const auto all = readAll(full);
  ASSERT_EQ(all.size(), expected.size());

  RawlogReader cut(file("cut.rawlog"));
  std::vector<Frame> got;
  Frame f;
  try {
    while (cut.next(f)) got.push_back(f);
    FAIL() << "a truncated rawlog must raise a DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.source(), file("cut.rawlog"));
    EXPECT_NE(e.record(), DataError::kNoRecord);
    EXPECT_EQ(e.record(), cut.stats().records);  // the record that could not be read
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("record " + std::to_string(e.record())),
              std::string::npos);
  }
  // Every record before the cut became a frame, identical to the full file's.
  ASSERT_GT(got.size(), all.size() / 2);
  ASSERT_LT(got.size(), all.size());
  EXPECT_GE(got.size() * 2 + 2, cut.stats().records);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].timestamp, all[i].timestamp);
    EXPECT_EQ(got[i].observations.size(), all[i].observations.size());
    EXPECT_EQ(got[i].sourceRecord.substr(got[i].sourceRecord.find('#')),
              all[i].sourceRecord.substr(all[i].sourceRecord.find('#')));
  }
  EXPECT_FALSE(cut.next(f));  // the error is raised once; then the source is at its end
}

TEST_F(RawlogSourceTest, TruncatedGzipFileIsADataError) {
  const std::string bytes = strata::test::readBytes(kSena);
  strata::test::writeBytes(file("cut.rawlog.gz"), bytes.substr(0, bytes.size() / 2));
  RawlogReader cut(file("cut.rawlog.gz"));
  std::size_t frames = 0;
  Frame f;
  try {
    while (cut.next(f)) ++frames;
    FAIL() << "a truncated gzip rawlog must raise a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(e.record(), DataError::kNoRecord);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_GT(frames, 50u);
}

TEST_F(RawlogSourceTest, FrameRange) {
  RawlogReaderOptions o;
  o.frames.first = 10;
  o.frames.last = 19;
  RawlogReader r(kSena, o);
  const auto frames = readAll(r);
  ASSERT_EQ(frames.size(), 10u);
  RawlogReader all(kSena);
  const auto every = readAll(all);
  EXPECT_EQ(frames.front().timestamp, every[10].timestamp);
  EXPECT_EQ(frames.back().timestamp, every[19].timestamp);
  EXPECT_EQ(r.stats().framesSkipped, 10u);
  EXPECT_LT(r.stats().records, 2 * 20u + 4);  // it stopped reading after frame 19

  RawlogReaderOptions m;
  m.frames.max = 7;
  RawlogReader limited(kSena, m);
  EXPECT_EQ(readAll(limited).size(), 7u);
  ASSERT_TRUE(limited.expectedFrames());
  EXPECT_EQ(*limited.expectedFrames(), 7u);
}

TEST_F(RawlogSourceTest, PluginThroughHarness) {
  strata::testing::Harness<RawlogSourcePlugin> h({{"file", kSena}, {"max_frames", "20"}});
  auto& p = h.plugin();
  Frame f;
  std::size_t n = 0;
  while (p.next(f)) ++n;
  EXPECT_EQ(n, 20u);
  ASSERT_TRUE(p.progress());
  EXPECT_GT(*p.progress(), 0.0);
  ASSERT_TRUE(p.sizeHint());
  EXPECT_EQ(*p.sizeHint(), 20u);
  const Report rep = p.report();
  EXPECT_EQ(rep.numbers.at("frames"), 20.0);
  EXPECT_EQ(rep.texts.at("layout"), "actions+sensory frames");

  EXPECT_THROW(strata::testing::Harness<RawlogSourcePlugin>({{"file", file("missing.rawlog")}}),
               ConfigError);
  EXPECT_THROW(strata::testing::Harness<RawlogSourcePlugin>(
                   {{"file", kSena}, {"first_frame", "5"}, {"last_frame", "2"}}),
               ConfigError);
  EXPECT_THROW(strata::testing::Harness<RawlogSourcePlugin>({{"file", kSena}, {"grouping", "x"}}),
               ConfigError);
}
TEST_F(RawlogSourceTest, PluginLibraryLoadsAndRuns) {
  strata::Registry registry;
  registry.loadLibrary(RAWLOG_SOURCE_PLUGIN);
  const auto& d = registry.find("rawlog_source");
  EXPECT_EQ(d.kind, PluginKind::Sensor);
  ASSERT_TRUE(d.schema.find("file"));
  EXPECT_TRUE(d.schema.find("file")->required);
  for (const auto& spec : d.schema.specs()) EXPECT_FALSE(spec.description.empty()) << spec.name;

  auto plugin = registry.create("rawlog_source");
  auto* source = dynamic_cast<Source*>(plugin.get());
  ASSERT_TRUE(source);
  Products products;
  Context ctx;
  ctx.instance = "log";
  ctx.outputDir = dir_;
  ctx.products = &products;
  source->attach(ctx);
  source->configure(resolveParams(d.schema, {{"file", kSena}}, "log", "<test>", ""));
  Frame f;
  std::size_t n = 0;
  while (source->next(f)) ++n;
  EXPECT_EQ(n, expectedFromCRawlog(kSena).size());
  EXPECT_EQ(source->report().numbers.at("frames"), static_cast<double>(n));
}
