// The CARMEN reader on the real ACES log (Radish), checked against aces.relations.
#include "carmen_source/carmen_frames.h"

#include <strata/errors.h>

#include <gtest/gtest.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/slam/CICP.h>

#include <unistd.h>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace strata;
using namespace strata::carmen_source;

namespace {

const std::string kDir = std::string(STRATA_SHARED_DATASETS) + "/radish";
const std::string kLog = kDir + "/aces.clf.bz2";
const std::string kRelations = kDir + "/aces.relations";

bool haveAces() { return access(kLog.c_str(), R_OK) == 0 && access(kRelations.c_str(), R_OK) == 0; }

struct Relation {
  double t1, t2, x, y, yaw;
};

std::vector<Relation> readRelations(std::size_t max) {
  std::ifstream in(kRelations);
  std::vector<Relation> out;
  std::string line;
  while (out.size() < max && std::getline(in, line)) {
    std::istringstream s(line);
    Relation r{};
    double z, roll, pitch;
    if (s >> r.t1 >> r.t2 >> r.x >> r.y >> z >> roll >> pitch >> r.yaw) out.push_back(r);
  }
  return out;
}

struct Scan {
  double t;
  mrpt::obs::CObservation2DRangeScan::Ptr scan;
  mrpt::poses::CPose2D odometry;
};

/// Every scan of ACES (ACES writes no-returns as 50.00 m), read once per FOV.
const std::vector<Scan>& readScans(double fovDeg) {
  static std::map<double, std::vector<Scan>> cache;
  if (auto it = cache.find(fovDeg); it != cache.end()) return it->second;
  CarmenFrameOptions o;
  o.scan.fov = mrpt::DEG2RAD(fovDeg);
  o.scan.maxRange = 49.99;
  CarmenFrameReader reader(kLog, o);
  std::vector<Scan>& out = cache[fovDeg];
  Frame f;
  while (reader.next(f)) {
    out.push_back({reader.lastRecord().timestamp, f.find<mrpt::obs::CObservation2DRangeScan>(),
                   mrpt::poses::CPose2D(*f.odometryAbsolute)});
  }
  return out;
}

mrpt::maps::CSimplePointsMap pointsOf(const mrpt::obs::CObservation2DRangeScan& s) {
  mrpt::maps::CSimplePointsMap m;
  m.insertObservation(s);
  return m;
}

/// ICP of scan b against scan a from `guess`: the pose of b in a's frame and the goodness.
std::pair<mrpt::poses::CPose2D, double> icp(const Scan& a, const Scan& b,
                                            const mrpt::poses::CPose2D& guess) {
  const auto ma = pointsOf(*a.scan), mb = pointsOf(*b.scan);
  mrpt::slam::CICP matcher;
  matcher.options.maxIterations = 200;
  matcher.options.thresholdDist = 0.3;
  matcher.options.thresholdAng = mrpt::DEG2RAD(0.5);
  matcher.options.smallestThresholdDist = 0.05;
  mrpt::slam::CICP::TReturnInfo info;
  const auto pdf = matcher.Align(&ma, &mb, guess, info);
  return {pdf->getMeanVal(), info.goodness};
}

}  // namespace

TEST(CarmenAces, BeamsFovAndTimestamps) {
  if (!haveAces()) GTEST_SKIP() << "no " << kLog << " (../shared/datasets is not here)";
  const auto& scans = readScans(180.0);
  ASSERT_EQ(scans.size(), 7374u);
  double previous = -1;
  for (const auto& s : scans) {
    ASSERT_EQ(s.scan->getScanSize(), 180u);
    ASSERT_GT(s.t, previous) << "timestamps must increase strictly";
    previous = s.t;
  }
  // 180 beams 1 deg apart from -90 deg to +89 deg (CARMEN dropped the 181st reading).
  const auto& s = *scans.front().scan;
  EXPECT_NEAR(mrpt::RAD2DEG(s.aperture), 179.0, 1e-4);
  EXPECT_NEAR(mrpt::RAD2DEG(s.sensorPose.yaw() + s.getScanAngle(0)), -90.0, 1e-4);
  EXPECT_NEAR(mrpt::RAD2DEG(s.sensorPose.yaw() + s.getScanAngle(179)), 89.0, 1e-4);
  EXPECT_DOUBLE_EQ(scans.front().t, 70.2899);  // the IPC timestamp of the first FLASER line
}

TEST(CarmenAces, NoReturnValueIsFlagged) {
  if (!haveAces()) GTEST_SKIP() << "no " << kLog << " (../shared/datasets is not here)";
  CarmenFrameOptions o;  // max_range 80 m: ACES's 50.00 m no-returns stay valid
  CarmenFrameReader reader(kLog, o);
  Frame f;
  while (reader.next(f)) {
  }
  EXPECT_FLOAT_EQ(reader.stats().largestRange, 50.0f);
  EXPECT_EQ(reader.stats().largestRangeRays, 11139u);
  const std::string hint = noReturnHint(reader.stats(), 80.0);
  EXPECT_NE(hint.find("50.00 m"), std::string::npos) << hint;
  CarmenFrameOptions strict;
  strict.scan.maxRange = 50.0;
  CarmenFrameReader fixed(kLog, strict);
  while (fixed.next(f)) {
  }
  EXPECT_EQ(fixed.stats().invalidRanges, 11139u);
  EXPECT_TRUE(noReturnHint(fixed.stats(), 50.0).empty());
}

TEST(CarmenAces, RelationTimestampsAreLaserTimestamps) {
  if (!haveAces()) GTEST_SKIP() << "no " << kLog << " (../shared/datasets is not here)";
  CarmenReader reader(kLog);
  std::set<double> laserTimes;
  CarmenRecord r;
  while (reader.next(r))
    if (r.type == RecordType::FrontLaser) laserTimes.insert(r.timestamp);
  const auto relations = readRelations(100000);
  ASSERT_EQ(relations.size(), 1279u);
  std::size_t matched = 0;
  for (const auto& rel : relations)  // exact double equality with the relation file's text
    matched += (laserTimes.count(rel.t1) ? 1 : 0) + (laserTimes.count(rel.t2) ? 1 : 0);
  EXPECT_EQ(matched, 2 * relations.size());
}

TEST(CarmenAces, ConsecutiveScansAlignWithIcp) {
  if (!haveAces()) GTEST_SKIP() << "no " << kLog << " (../shared/datasets is not here)";
  const auto& scans = readScans(180.0);
  double residual = 0, correction = 0;
  std::size_t n = 0, converged = 0;
  for (std::size_t k = 100; k + 1 < scans.size(); k += 73) {
    const auto& a = scans[k];
    const auto& b = scans[k + 1];
    const auto guess = b.odometry - a.odometry;
    const auto [pose, goodness] = icp(a, b, guess);
    if (goodness > 0.8) ++converged;
    correction += std::hypot(pose.x() - guess.x(), pose.y() - guess.y());
    // Mean distance from each point of b, moved by the ICP pose, to the nearest point of a.
    const auto ma = pointsOf(*a.scan);
    auto mb = pointsOf(*b.scan);
    mb.changeCoordinatesReference(mrpt::poses::CPose3D(pose));
    double d = 0;
    for (std::size_t i = 0; i < mb.size(); ++i) {
      float x, y, z;
      mb.getPoint(i, x, y, z);
      d += std::sqrt(ma.kdTreeClosestPoint2DsqrError(x, y));
    }
    residual += d / static_cast<double>(mb.size());
    ++n;
  }
  residual /= static_cast<double>(n);
  correction /= static_cast<double>(n);
  std::cout << n << " consecutive pairs: " << converged << " with ICP goodness > 0.8, mean point "
            << "residual " << residual << " m, mean ICP correction of odometry " << correction
            << " m\n";
  EXPECT_GE(converged * 100, 90 * n);
  EXPECT_LT(residual, 0.1);
  EXPECT_LT(correction, 0.05);
}

TEST(CarmenAces, IcpOnRelationPairsBeatsOdometryIn180NotIn90) {
  if (!haveAces()) GTEST_SKIP() << "no " << kLog << " (../shared/datasets is not here)";
  // Scan matching between the scans of each relation, compared with the relation. With the
  // right aperture ICP halves the rotation error of odometry; with the 90 deg aperture of MRPT's
  // carmen2rawlog every angle in the scan is halved and the rotation estimate is far worse.
  const auto relations = readRelations(300);
  struct Errors {
    double icpT = 0, icpR = 0, odoT = 0, odoR = 0;
  };
  auto errors = [&](double fov) {
    const auto& scans = readScans(fov);
    std::map<double, std::size_t> byTime;
    for (std::size_t i = 0; i < scans.size(); ++i) byTime[scans[i].t] = i;
    Errors e;
    for (const auto& rel : relations) {
      const Scan& a = scans[byTime.at(rel.t1)];
      const Scan& b = scans[byTime.at(rel.t2)];
      const auto odo = b.odometry - a.odometry;
      const auto pose = icp(a, b, odo).first;
      e.icpT += std::hypot(pose.x() - rel.x, pose.y() - rel.y);
      e.icpR += std::abs(mrpt::math::wrapToPi(pose.phi() - rel.yaw));
      e.odoT += std::hypot(odo.x() - rel.x, odo.y() - rel.y);
      e.odoR += std::abs(mrpt::math::wrapToPi(odo.phi() - rel.yaw));
    }
    const double n = static_cast<double>(relations.size());
    e.icpT /= n, e.icpR = mrpt::RAD2DEG(e.icpR / n), e.odoT /= n,
                 e.odoR = mrpt::RAD2DEG(e.odoR / n);
    return e;
  };
  const Errors e180 = errors(180.0), e90 = errors(90.0);
  std::cout << "first " << relations.size() << " relations of aces.relations, mean error: ICP "
            << "(180 deg) " << e180.icpT << " m " << e180.icpR << " deg; ICP (90 deg) " << e90.icpT
            << " m " << e90.icpR << " deg; odometry " << e180.odoT << " m " << e180.odoR
            << " deg\n";
  EXPECT_LT(e180.icpR, 0.5);
  EXPECT_LT(e180.icpR, 0.7 * e180.odoR);
  EXPECT_LT(e180.icpT, 0.06);
  EXPECT_GT(e90.icpR, 3 * e180.icpR);
}
