// rawlog_writer: round trips through rawlog_source, errors, and MRPT's rawlog-edit reading the
// result.
#include "carmen_source/carmen_frames.h"
#include "carmen_test_util.h"
#include "rawlog_fixtures.h"
#include "rawlog_source/rawlog_reader.h"
#include "rawlog_writer/rawlog_file_writer.h"
#include "rawlog_writer/rawlog_writer_plugin.h"

#include <strata/errors.h>
#include <strata/testing.h>

#include <gtest/gtest.h>
#include <mrpt/obs/CActionRobotMovement3D.h>
#include <mrpt/obs/CObservationImage.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CRawlog.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;
using namespace strata;
using strata::rawlog_source::RawlogReader;
using strata::rawlog_writer::RawlogFileWriter;
using strata::rawlog_writer::RawlogWriterOptions;

namespace {

using Values = std::map<std::string, std::string>;

const std::string kSena =
    std::string(STRATA_MRPT_DATASETS) + "/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog";

class RawlogWriterTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = strata::testing::makeTempFolder("rawlog_writer_test"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

std::vector<Frame> readAll(const std::string& path) {
  RawlogReader r(path);
  std::vector<Frame> out;
  Frame f;
  while (r.next(f)) out.push_back(f);
  return out;
}

void expectSameFrames(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(a[i].timestamp, b[i].timestamp);
    ASSERT_EQ(a[i].observations.size(), b[i].observations.size());
    for (std::size_t k = 0; k < a[i].observations.size(); ++k) {
      const auto& oa = a[i].observations.getObservationByIndex(k);
      const auto& ob = b[i].observations.getObservationByIndex(k);
      EXPECT_STREQ(oa->GetRuntimeClass()->className, ob->GetRuntimeClass()->className);
      EXPECT_EQ(oa->sensorLabel, ob->sensorLabel);
      EXPECT_EQ(oa->timestamp, ob->timestamp);
    }
    ASSERT_EQ(a[i].odometryIncrement.has_value(), b[i].odometryIncrement.has_value());
    if (a[i].odometryIncrement) {
      for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(a[i].odometryIncrement->mean[k], b[i].odometryIncrement->mean[k], 1e-12);
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c)
          EXPECT_NEAR(a[i].odometryIncrement->cov(r, c), b[i].odometryIncrement->cov(r, c), 1e-15);
    }
    EXPECT_EQ(a[i].odometryAbsolute.has_value(), b[i].odometryAbsolute.has_value());
    EXPECT_EQ(a[i].groundTruth.has_value(), b[i].groundTruth.has_value());
  }
}

/// Runs `rawlog-edit --info -i path`; returns its exit status and output.
std::pair<int, std::string> rawlogEditInfo(const std::string& path) {
  const std::string cmd = "rawlog-edit --info -i '" + path + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && fgets(buf, sizeof(buf), p)) out += buf;
  const int rc = p ? pclose(p) : -1;
  return {rc, out};
}

bool haveRawlogEdit() { return std::system("command -v rawlog-edit > /dev/null 2>&1") == 0; }

}  // namespace

TEST_F(RawlogWriterTest, RoundTripOfSenaPlainAndGzip) {
  const auto original = readAll(kSena);
  ASSERT_GT(original.size(), 200u);
  for (const bool gz : {false, true}) {
    SCOPED_TRACE(gz ? "gzip" : "plain");
    RawlogWriterOptions o;
    o.gzip = gz;
    const std::string out = file(gz ? "sena.rawlog.gz" : "sena.rawlog");
    {
      RawlogFileWriter w(out, o);
      for (const auto& f : original) w.write(f);
      w.commit();
      EXPECT_EQ(w.stats().frames, original.size());
      EXPECT_EQ(w.stats().actionsAsRead, original.size() - 1);
    }
    RawlogReader back(out);
    EXPECT_EQ(back.compression(), gz ? strata::Compression::Gzip : strata::Compression::None);
    std::vector<Frame> frames;
    Frame f;
    while (back.next(f)) frames.push_back(f);
    EXPECT_EQ(back.layout(), rawlog_source::Layout::SensoryFrames);
    expectSameFrames(original, frames);
    // The scans themselves survive bit for bit.
    auto a = original[57].find<mrpt::obs::CObservation2DRangeScan>();
    auto b = frames[57].find<mrpt::obs::CObservation2DRangeScan>();
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->getScanSize(), b->getScanSize());
    for (std::size_t i = 0; i < a->getScanSize(); ++i)
      EXPECT_EQ(a->getScanRange(i), b->getScanRange(i));
    // And MRPT's own loader agrees on the layout: one action + one sensory frame per frame.
    mrpt::obs::CRawlog raw;
    ASSERT_TRUE(raw.loadFromRawLogFile(out));
    EXPECT_EQ(raw.size(), 2 * original.size());
  }
}

TEST_F(RawlogWriterTest, IncrementsGroundTruthAndLabelFilter) {
  std::vector<Frame> frames(4);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    Frame& f = frames[k];
    f.index = k;
    f.timestamp = test::at(50.0 + k);
    f.observations.insert(test::makeScan("LASER", 50.0 + k));
    f.observations.insert(test::makeScan("VIRTUAL", 50.0 + k, 20));  // a derived observation
    auto odo = test::makeOdometry("ODOMETRY", 50.0 + k, 0.3 * k, 0, 0);
    f.observations.insert(odo);
    f.odometryAbsolute = mrpt::poses::CPose3D(odo->odometry);
    if (k > 0) {
      mrpt::poses::CPose3DPDFGaussian inc(mrpt::poses::CPose3D(0.3, 0.01, 0, 0.02, 0, 0));
      inc.cov.setIdentity();
      inc.cov *= 1e-4;
      inc.cov(0, 3) = inc.cov(3, 0) = 2e-5;
      f.odometryIncrement = inc;
    }
    f.groundTruth = mrpt::poses::CPose3D(1.0 * k, 2.0, 0, 0.1, 0, 0);
  }
  // An increment with MRPT's default motion-model covariance is written as an odometry action.
  {
    mrpt::obs::CActionRobotMovement2D m;
    m.computeFromOdometry(mrpt::poses::CPose2D(0.3, 0.01, 0.02),
                          mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());
    frames[2].odometryIncrement->copyFrom(*m.poseChange);
  }
  // A non-planar increment goes through a CActionRobotMovement3D.
  frames[3].odometryIncrement->mean = mrpt::poses::CPose3D(0.3, 0.0, 0.05, 0.02, 0.01, 0);

  RawlogWriterOptions o;
  o.labels = {"LASER", "ODOMETRY"};
  {
    RawlogFileWriter w(file("synth.rawlog"), o);
    for (const auto& f : frames) w.write(f);
    w.commit();
    EXPECT_EQ(w.stats().actionsFromIncrement, 3u);
    EXPECT_EQ(w.stats().customCovariance, 1u);  // frame 1
    EXPECT_EQ(w.stats().filtered, 4u);
    EXPECT_EQ(w.stats().groundTruthAdded, 4u);
  }
  const auto back = readAll(file("synth.rawlog"));
  ASSERT_EQ(back.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(back[k].timestamp, frames[k].timestamp);
    EXPECT_EQ(back[k].observations.size(), 3u);  // LASER, ODOMETRY, GROUND_TRUTH
    EXPECT_FALSE(back[k].find<mrpt::obs::CObservation2DRangeScan>("VIRTUAL"));
    ASSERT_TRUE(back[k].groundTruth);
    EXPECT_NEAR(back[k].groundTruth->x(), frames[k].groundTruth->x(), 1e-12);
    EXPECT_NEAR(back[k].groundTruth->yaw(), 0.1, 1e-12);
    ASSERT_TRUE(back[k].odometryAbsolute);
    ASSERT_EQ(back[k].odometryIncrement.has_value(), k > 0);
    if (k == 0) continue;
    const auto& a = *frames[k].odometryIncrement;
    const auto& b = *back[k].odometryIncrement;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.mean[i], b.mean[i], 1e-12) << i;
    // 2D actions carry x, y, yaw only; the default model is rebuilt from float parameters.
    const double tol = k == 2 ? 1e-6 * a.cov.norm() : 1e-15;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c)
        if (k == 3 || (r != 2 && r < 4 && c != 2 && c < 4)) {
          EXPECT_NEAR(a.cov(r, c), b.cov(r, c), tol) << r << "," << c;
        }
  }
  ASSERT_TRUE(back[3].actions);
  EXPECT_TRUE(back[3].actions->getActionByClass<mrpt::obs::CActionRobotMovement3D>());
  using Move2D = mrpt::obs::CActionRobotMovement2D;
  ASSERT_TRUE(back[1].actions && back[2].actions);
  ASSERT_TRUE(back[1].actions->getActionByClass<Move2D>());
  EXPECT_EQ(back[1].actions->getActionByClass<Move2D>()->estimationMethod,
            Move2D::emScan2DMatching);
  ASSERT_TRUE(back[2].actions->getActionByClass<Move2D>());
  EXPECT_EQ(back[2].actions->getActionByClass<Move2D>()->estimationMethod, Move2D::emOdometry);
}

TEST_F(RawlogWriterTest, CommitAfterAnUpstreamErrorGivesTheFramesSoFar) {
  // Source reading a truncated rawlog into the writer, the way the host runs it: on the data
  // error, the writer is still saved.
  const std::string bytes = test::readUncompressed(kSena);
  test::writeBytes(file("cut.rawlog"), bytes.substr(0, bytes.size() / 3));
  RawlogReader source(file("cut.rawlog"));
  RawlogWriterOptions o;
  o.gzip = true;
  RawlogFileWriter w(file("partial.rawlog.gz"), o);
  std::size_t n = 0;
  Frame f;
  EXPECT_THROW(
      {
        while (source.next(f)) {
          w.write(f);
          ++n;
        }
      },
      DataError);
  w.commit();
  ASSERT_GT(n, 20u);
  const auto back = readAll(file("partial.rawlog.gz"));
  EXPECT_EQ(back.size(), n);
  // Nothing is left under the temporary name.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().rfind(".partial-", 0), std::string::npos);
}

TEST_F(RawlogWriterTest, WithoutCommitNothingIsLeft) {
  {
    RawlogFileWriter w(file("never.rawlog"), RawlogWriterOptions{});
    Frame f;
    f.observations.insert(test::makeScan("LASER", 1.0));
    w.write(f);
  }
  EXPECT_FALSE(fs::exists(file("never.rawlog")));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(RawlogWriterTest, ConvertsACarmenLogKeepingOdometry) {
  test::writeText(file("small.clf"), test::smallLog());
  const carmen_source::CarmenFrameOptions options;
  carmen_source::CarmenFrameReader carmen(file("small.clf"), options);
  std::vector<Frame> frames;
  {
    RawlogFileWriter w(file("small.rawlog"), RawlogWriterOptions{});
    Frame f;
    while (carmen.next(f)) {
      w.write(f);
      frames.push_back(f);
    }
    w.commit();
  }
  const auto back = readAll(file("small.rawlog"));
  ASSERT_EQ(back.size(), 3u);
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(back[k].timestamp, frames[k].timestamp);
    auto a = frames[k].find<mrpt::obs::CObservation2DRangeScan>();
    auto b = back[k].find<mrpt::obs::CObservation2DRangeScan>();
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->sensorLabel, b->sensorLabel);
    EXPECT_FLOAT_EQ(a->aperture, b->aperture);
    EXPECT_NEAR(a->sensorPose.yaw(), b->sensorPose.yaw(), 1e-9);
    EXPECT_EQ(back[k].odometryIncrement.has_value(), frames[k].odometryIncrement.has_value());
  }
  EXPECT_NEAR(back[1].odometryIncrement->mean.x(), 0.1, 1e-9);
  EXPECT_TRUE(back[2].groundTruth);  // from the TRUEPOS line
}

TEST_F(RawlogWriterTest, RawlogEditReadsTheOutput) {
  if (!haveRawlogEdit())
    GTEST_SKIP() << "rawlog-edit not found (Debian package mrpt-apps): cannot check the output "
                    "with MRPT's own tool";
  const auto original = readAll(kSena);
  for (const char* name : {"check.rawlog", "check.rawlog.gz"}) {
    SCOPED_TRACE(name);
    RawlogWriterOptions o;
    o.gzip = std::string(name).size() > 3 &&
             std::string(name).substr(std::string(name).size() - 3) == ".gz";
    {
      RawlogFileWriter w(file(name), o);
      for (const auto& f : original) w.write(f);
      w.commit();
    }
    const auto [rc, out] = rawlogEditInfo(file(name));
    EXPECT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("Actions/SensoryFrame format       : Yes"), std::string::npos) << out;
    EXPECT_NE(
        out.find("Overall number of objects         : " + std::to_string(2 * original.size())),
        std::string::npos)
        << out;
  }
}

TEST_F(RawlogWriterTest, PluginWritesIntoItsOutputFolder) {
  const auto original = readAll(kSena);
  strata::testing::Harness<rawlog_writer::RawlogWriterPlugin> h(
      {{"file", "out/frames.rawlog.gz"}, {"labels", ""}});
  Trajectory trajectory;
  for (std::size_t k = 0; k < 10; ++k) h.plugin().process(original[k], trajectory);
  h.finish();
  const std::string path = h.outputDir() + "/out/frames.rawlog.gz";
  EXPECT_EQ(h.plugin().outputPath(), path);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(readAll(path).size(), 10u);
  const Report rep = h.plugin().report();
  EXPECT_EQ(rep.numbers.at("frames"), 10.0);
  EXPECT_EQ(rep.texts.at("compression"), "gzip");
  fs::remove_all(h.outputDir());

  // A run with no frame at all still leaves a (valid, empty) rawlog.
  strata::testing::Harness<rawlog_writer::RawlogWriterPlugin> empty(Values{{"compress", "none"}});
  empty.finish();
  EXPECT_TRUE(fs::exists(empty.outputDir() + "/frames.rawlog"));
  EXPECT_TRUE(readAll(empty.outputDir() + "/frames.rawlog").empty());
  fs::remove_all(empty.outputDir());

  EXPECT_THROW(strata::testing::Harness<rawlog_writer::RawlogWriterPlugin>(
                   Values{{"file", "/tmp/x.rawlog"}}),
               ConfigError);
  EXPECT_THROW(
      strata::testing::Harness<rawlog_writer::RawlogWriterPlugin>(Values{{"file", "../x.rawlog"}}),
      ConfigError);
}
