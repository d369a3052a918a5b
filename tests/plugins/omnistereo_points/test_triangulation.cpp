// Triangulation with the cylindrical camera model and the first-order uncertainty (U1-U3 of
// triangulation.h) against numerical derivatives of the rig's geometry.
#include "omnistereo_points/triangulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace strata::omnistereo_points;

namespace {

strata::OmniStereoRig defaultRig() { return strata::OmniStereoRig{}; }

/// Range from the upper centre of upper pixel row v at disparity d, by the rig alone.
double rangeOf(const strata::OmniStereoRig& rig, double u, double v, double d) {
  const auto p = rig.triangulate(u, v, d);
  const auto c = rig.upperCenter();
  return std::sqrt((p.x - c.x) * (p.x - c.x) + (p.y - c.y) * (p.y - c.y) +
                   (p.z - c.z) * (p.z - c.z));
}

double angle(const mrpt::math::TPoint3D& a, const mrpt::math::TPoint3D& b) {
  const double c = (a.x * b.x + a.y * b.y + a.z * b.z) / (a.norm() * b.norm());
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

TEST(OmniStereoTriangulation, RangeSigmaIsTheDerivativeOfTheRangeTimesSigmaD) {
  const auto rig = defaultRig();
  const double fb = rig.camera.focal() * rig.baseline;
  for (double v : {0.0, 20.0, 49.5, 77.0, 99.0})
    for (double d : {1.5, 5.0, 12.0, 40.0, 79.0}) {
      const double r = rangeOf(rig, 100, v, d), h = 1e-4;
      const double deriv =
          std::abs(rangeOf(rig, 100, v, d + h) - rangeOf(rig, 100, v, d - h)) / (2 * h);
      EXPECT_NEAR(sigmaRange(r, d, 0.5), deriv * 0.5, 1e-6 * r) << "v " << v << " d " << d;
      // (U1): sigma_rho = rho^2 / (f b) sigma_d
      const double rho = fb / d;
      EXPECT_NEAR(sigmaRho(rig, d, 0.5), rho * rho / fb * 0.5, 1e-12);
      EXPECT_NEAR(sigmaRho(rig, d, 0.5), (fb / (d - h) - fb / (d + h)) / (2 * h) * 0.5, 1e-6 * rho);
    }
}

TEST(OmniStereoTriangulation, DirectionSigmaIsTheLargerAngularStepOfThePixelRay) {
  const auto rig = defaultRig();
  const auto& cam = rig.camera;
  for (double v : {0.0, 25.0, 49.5, 80.0, 99.0}) {
    const double s = 0.5, h = 1e-4;
    const auto ray = cam.pixelToRay(200, v);
    const double dAz = angle(cam.pixelToRay(200 + h, v), ray) / h * s;
    const double dEl = angle(cam.pixelToRay(200, v + h), ray) / h * s;
    EXPECT_NEAR(sigmaDirection(cam, v, s), std::max(dAz, dEl), 1e-6) << "v " << v;
  }
  // At the horizon of the 720 x 100 panorama the rows are coarser than the columns.
  EXPECT_NEAR(sigmaDirection(cam, cam.cy(), 1.0), 1.0 / cam.focal(), 1e-12);
}

TEST(OmniStereoTriangulation, PointsLieOnThePixelRayAtTheDisparityDistance) {
  const auto rig = defaultRig();
  const int W = rig.camera.width, H = rig.camera.height;
  cv::Mat disp(H, W, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  std::size_t expected = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      if ((u + 3 * v) % 7 != 0) {  // leave some pixels without a match
        disp.at<float>(v, u) = 2.0f + static_cast<float>((u * 13 + v * 7) % 700) / 10.0f;
        ++expected;
      }
  const TriangulationParams tp;
  const TriangulatedImage t = triangulate(rig, disp, tp);
  ASSERT_EQ(t.points(), expected);
  ASSERT_EQ(t.range.size(), static_cast<std::size_t>(W * H));
  for (std::size_t j = 0; j < t.points(); ++j) {
    const int u = t.u[j], v = t.v[j];
    const std::size_t i = t.index(u, v);
    const double d = disp.at<float>(v, u);
    const mrpt::math::TPoint3D p(t.x[j], t.y[j], t.z[j]);
    EXPECT_NEAR(p.norm(), t.range[i], 1e-4 * t.range[i]);
    EXPECT_NEAR(std::hypot(p.x, p.y), rig.rhoFromDisparity(d), 1e-4 * t.range[i]);
    const auto px = rig.camera.pointToPixel(p);
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->first, u, 1e-3);
    EXPECT_NEAR(px->second, v, 1e-3);
    EXPECT_NEAR(t.sigmaRange[i], t.range[i] / d * tp.sigmaDisparity, 1e-5 * t.range[i]);
    EXPECT_GT(t.sigmaDirection[i], 0.f);
  }
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      if ((u + 3 * v) % 7 == 0) {
        EXPECT_EQ(t.range[t.index(u, v)], 0.f);
        EXPECT_EQ(t.sigmaRange[t.index(u, v)], 0.f);
      }
}

TEST(OmniStereoTriangulation, RangeLimitsDropPoints) {
  const auto rig = defaultRig();
  cv::Mat disp(rig.camera.height, rig.camera.width, CV_32F, cv::Scalar(2.0f));  // rho ~ 13 m
  disp(cv::Rect(0, 0, 360, rig.camera.height)).setTo(40.0);                     // rho ~ 0.65 m
  TriangulationParams tp;
  tp.minRange = 0.5;
  tp.maxRange = 5.0;
  const TriangulatedImage t = triangulate(rig, disp, tp);
  EXPECT_EQ(t.points(), static_cast<std::size_t>(360 * rig.camera.height));
  EXPECT_EQ(t.droppedByRange, static_cast<std::size_t>(360 * rig.camera.height));
  for (float r : t.range) EXPECT_TRUE(r == 0.f || (r >= 0.5f && r <= 5.0f));
}

TEST(OmniStereoTriangulation, SizeMismatchIsRejected) {
  const auto rig = defaultRig();
  EXPECT_THROW(triangulate(rig, cv::Mat(50, 720, CV_32F, cv::Scalar(5.0f)), {}),
               std::invalid_argument);
  EXPECT_THROW(triangulate(rig, cv::Mat(100, 720, CV_16S, cv::Scalar(5)), {}),
               std::invalid_argument);
}
