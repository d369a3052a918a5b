// Frame conversion from 3DTK's left-handed y-up frame to MRPT's, on analytic cases and against an
// independent transcription of 3DTK's EulerToMatrix4 / transform3 (column-major 4x4).
#include "scan_import/frame_conversion.h"

#include <gtest/gtest.h>

#include <mrpt/poses/CPoint3D.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>

using namespace strata::scan_import;

namespace {

constexpr double kDeg = M_PI / 180.0;

// 3DTK: alignxf as EulerToMatrix4 fills it (column-major), then transform3 of a point.
std::array<double, 16> tdtkMatrix(const double pos[3], const double rad[3]) {
  const double sx = std::sin(rad[0]), cx = std::cos(rad[0]);
  const double sy = std::sin(rad[1]), cy = std::cos(rad[1]);
  const double sz = std::sin(rad[2]), cz = std::cos(rad[2]);
  return {cy * cz,
          sx * sy * cz + cx * sz,
          -cx * sy * cz + sx * sz,
          0.0,
          -cy * sz,
          -sx * sy * sz + cx * cz,
          cx * sy * sz + sx * cz,
          0.0,
          sy,
          -sx * cy,
          cx * cy,
          0.0,
          pos[0],
          pos[1],
          pos[2],
          1.0};
}

std::array<double, 3> tdtkTransform(const std::array<double, 16>& m,
                                    const std::array<double, 3>& p) {
  return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
          m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}

mrpt::math::TPoint3D apply(const mrpt::poses::CPose3D& pose, const mrpt::math::TPoint3D& p) {
  mrpt::math::TPoint3D g;
  pose.composePoint(p, g);
  return g;
}

}  // namespace

TEST(TdtkFrameConversion, KnownPointCentimetres) {
  // 3DTK: 100 cm to the right, 50 cm up, 200 cm forward -> MRPT: 2 m forward, 1 m to the right
  // (y = -1), 0.5 m up.
  const auto p = toMrpt(Axes::Tdtk, 100, 50, 200, 0.01);
  EXPECT_DOUBLE_EQ(p.x, 2.0);
  EXPECT_DOUBLE_EQ(p.y, -1.0);
  EXPECT_DOUBLE_EQ(p.z, 0.5);
  // The change of axes is a reflection: det C = -1.
  const auto c = tdtkToMrptAxes();
  EXPECT_DOUBLE_EQ(c.asEigen().determinant(), -1.0);
}

TEST(TdtkFrameConversion, OpticalAxes) {
  // Optical: x right, y down, z forward. A point 3 m ahead, 1 m right, 0.5 m below.
  const auto p = toMrpt(Axes::Optical, 1.0, 0.5, 3.0, 1.0);
  EXPECT_DOUBLE_EQ(p.x, 3.0);
  EXPECT_DOUBLE_EQ(p.y, -1.0);
  EXPECT_DOUBLE_EQ(p.z, -0.5);
}

TEST(TdtkFrameConversion, KnownPoseTurnRight) {
  // 3DTK pose: 100 cm forward, ry = +90 deg (about the up axis: forward turns to the right).
  const auto pose = poseFromTdtk({0, 0, 100}, {0, 90, 0}, 0.01);
  EXPECT_NEAR(pose.x(), 1.0, 1e-12);
  EXPECT_NEAR(pose.y(), 0.0, 1e-12);
  EXPECT_NEAR(pose.z(), 0.0, 1e-12);
  EXPECT_NEAR(pose.yaw(), -M_PI / 2, 1e-12);  // turning right = negative MRPT yaw
  EXPECT_NEAR(pose.pitch(), 0.0, 1e-12);
  EXPECT_NEAR(pose.roll(), 0.0, 1e-12);
  // A point 1 m ahead of the scan: world (3DTK) = Ry(90) (0,0,100) + (0,0,100) = (100, 0, 100)
  // cm = 1 m forward and 1 m right of the world origin.
  const auto w = apply(pose, toMrpt(Axes::Tdtk, 0, 0, 100, 0.01));
  EXPECT_NEAR(w.x, 1.0, 1e-12);
  EXPECT_NEAR(w.y, -1.0, 1e-12);
  EXPECT_NEAR(w.z, 0.0, 1e-12);
}

TEST(TdtkFrameConversion, KnownPosePitchAndRoll) {
  // rx = +30 deg tips the forward axis down (3DTK Rx), which is a positive MRPT pitch.
  const auto pitch = poseFromTdtk({0, 0, 0}, {30, 0, 0}, 0.01);
  EXPECT_NEAR(pitch.pitch(), 30 * kDeg, 1e-12);
  EXPECT_NEAR(pitch.yaw(), 0, 1e-12);
  EXPECT_NEAR(pitch.roll(), 0, 1e-12);
  // rz = +20 deg about the forward axis of a left-handed frame is a negative MRPT roll.
  const auto roll = poseFromTdtk({0, 0, 0}, {0, 0, 20}, 0.01);
  EXPECT_NEAR(roll.roll(), -20 * kDeg, 1e-12);
  EXPECT_NEAR(roll.yaw(), 0, 1e-12);
  EXPECT_NEAR(roll.pitch(), 0, 1e-12);
}

TEST(TdtkFrameConversion, MatchesTdtkTransformOnRandomPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-180, 180), coord(-500, 500);
  for (int trial = 0; trial < 200; ++trial) {
    const double pos[3] = {coord(rng), coord(rng), coord(rng)};
    const double deg[3] = {angle(rng), angle(rng) / 2, angle(rng)};
    const double rad[3] = {deg[0] * kDeg, deg[1] * kDeg, deg[2] * kDeg};
    const auto m = tdtkMatrix(pos, rad);
    const auto pose = poseFromTdtk({pos[0], pos[1], pos[2]}, {deg[0], deg[1], deg[2]}, 0.01);
    const auto fromMatrix = poseFromTdtkMatrix(m, 0.01);
    ASSERT_TRUE(fromMatrix.has_value());
    for (int k = 0; k < 5; ++k) {
      const std::array<double, 3> p3{coord(rng), coord(rng), coord(rng)};
      const auto w3 = tdtkTransform(m, p3);  // 3DTK's own world point, cm, 3DTK axes
      const auto expected = toMrpt(Axes::Tdtk, w3[0], w3[1], w3[2], 0.01);
      const auto local = toMrpt(Axes::Tdtk, p3[0], p3[1], p3[2], 0.01);
      const auto got = apply(pose, local);
      EXPECT_NEAR(got.x, expected.x, 1e-9);
      EXPECT_NEAR(got.y, expected.y, 1e-9);
      EXPECT_NEAR(got.z, expected.z, 1e-9);
      const auto got2 = apply(*fromMatrix, local);
      EXPECT_NEAR(got2.x, expected.x, 1e-9);
      EXPECT_NEAR(got2.y, expected.y, 1e-9);
      EXPECT_NEAR(got2.z, expected.z, 1e-9);
    }
  }
}

TEST(TdtkFrameConversion, SmallAnglesMapToYawPitchRoll) {
  // Documented mapping for small angles: yaw = -ry, pitch = rx, roll = -rz.
  const auto pose = poseFromTdtk({0, 0, 0}, {1.0, -2.0, 0.5}, 0.01);
  EXPECT_NEAR(pose.yaw() / kDeg, 2.0, 0.02);
  EXPECT_NEAR(pose.pitch() / kDeg, 1.0, 0.02);
  EXPECT_NEAR(pose.roll() / kDeg, -0.5, 0.05);  // second-order coupling: ~ yaw x pitch
}

TEST(TdtkFrameConversion, FramesMatrixMustBeARotation) {
  std::array<double, 16> m{2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // scaled x axis
  EXPECT_FALSE(poseFromTdtkMatrix(m, 0.01).has_value());
  std::array<double, 16> mirror{-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // det -1
  EXPECT_FALSE(poseFromTdtkMatrix(mirror, 0.01).has_value());
}

TEST(TdtkFrameConversion, UnitsAndNames) {
  EXPECT_DOUBLE_EQ(metresPer(LengthUnit::Centimetre), 0.01);
  EXPECT_DOUBLE_EQ(metresPer(LengthUnit::Millimetre), 0.001);
  EXPECT_STREQ(unitName(LengthUnit::Centimetre), "cm");
  EXPECT_STREQ(axesName(Axes::Tdtk), "3dtk");
}
