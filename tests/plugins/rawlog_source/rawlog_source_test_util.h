/// @file rawlog_source_test_util.h
/// The fixture and helpers shared by the rawlog_source test programs.
#pragma once

#include "rawlog_fixtures.h"
#include "rawlog_source/rawlog_reader.h"

#include <strata/errors.h>
#include <strata/testing.h>

#include <gtest/gtest.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationComment.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CRawlog.h>

#include <cmath>
#include <filesystem>
#include <limits>

namespace fs = std::filesystem;
using namespace strata;
using namespace strata::rawlog_source;
using strata::test::at;
using strata::test::makeOdometry;
using strata::test::makeScan;
using strata::test::makeTruth;
using strata::test::writeRawlog;

namespace strata::test {

inline const std::string kSena =
    std::string(STRATA_MRPT_DATASETS) + "/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog";

class RawlogSourceTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = strata::testing::makeTempFolder("rawlog_source_test"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }

  /// What reading `bytes` with `value` written at `at` raises: the DataError's message and
  /// record (a failure when it raises none).
  std::pair<std::string, std::size_t> dataErrorOfPatched(std::string bytes, std::size_t at,
                                                         const std::string& value) {
    bytes.replace(at, value.size(), value);
    strata::test::writeBytes(file("patched.rawlog"), bytes);
    RawlogReader r(file("patched.rawlog"));
    Frame f;
    try {
      while (r.next(f)) {
      }
    } catch (const DataError& e) {
      return {e.what(), e.record()};
    }
    ADD_FAILURE() << "no DataError";
    return {std::string(), DataError::kNoRecord};
  }

  std::string dir_;
};

inline std::vector<Frame> readAll(RawlogReader& r) {
  std::vector<Frame> frames;
  Frame f;
  while (r.next(f)) frames.push_back(f);
  return frames;
}

/// What CRawlog::loadFromRawLogFile sees in an actions+SF rawlog: per sensory frame, its
/// observation count, first timestamp and the odometry mean of the preceding action (if any).
struct Expected {
  std::size_t observations = 0;
  mrpt::Clock::time_point time{};
  std::optional<mrpt::poses::CPose2D> increment;
};

inline std::vector<Expected> expectedFromCRawlog(const std::string& path) {
  mrpt::obs::CRawlog raw;
  EXPECT_TRUE(raw.loadFromRawLogFile(path));
  std::vector<Expected> out;
  std::optional<mrpt::poses::CPose2D> pending;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw.getType(i) == mrpt::obs::CRawlog::etActionCollection) {
      auto acts = raw.getAsAction(i);
      if (auto m = acts->getBestMovementEstimation()) pending = m->poseChange->getMeanVal();
    } else if (raw.getType(i) == mrpt::obs::CRawlog::etSensoryFrame) {
      auto sf = raw.getAsObservations(i);
      Expected e;
      e.observations = sf->size();
      if (sf->size()) e.time = sf->getObservationByIndex(0)->timestamp;
      e.increment = pending;
      pending.reset();
      out.push_back(e);
    }
  }
  return out;
}

}  // namespace strata::test

using strata::test::expectedFromCRawlog;
using strata::test::kSena;
using strata::test::RawlogSourceTest;
using strata::test::readAll;
