// The output observation's contract (README.md): the range image organised like the upper
// panorama, ranges in rangeUnits, 0 without a point, the sigma layers, the point list with its
// pixels, the camera encoded as a cylindrical range image, stdError the median range sigma.
#include "omnistereo_points/range_scan_output.h"
#include "omnistereo_points/triangulation.h"

#include <strata/camera_models.h>
#include <strata/mrpt_compat.h>

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace strata::omnistereo_points;

namespace {

TriangulatedImage sample(const strata::OmniStereoRig& rig) {
  cv::Mat disp(rig.camera.height, rig.camera.width, CV_32F,
               cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  for (int v = 30; v < rig.camera.height; ++v)
    for (int u = 0; u < rig.camera.width; u += 2) disp.at<float>(v, u) = 3.0f + (u % 50) * 0.5f;
  return triangulate(rig, disp, TriangulationParams{});
}

}  // namespace

TEST(OmniStereoRangeScan, FollowsTheDocumentedContract) {
  const strata::OmniStereoRig rig;
  const TriangulatedImage t = sample(rig);
  RangeScanOptions o;
  o.timestamp = mrpt::Clock::fromDouble(1.7e9 + 0.25);
  o.sensorPose = mrpt::poses::CPose3D(0, 0, rig.upperCenter().z, 0, 0, 0);
  o.camera = rig.camera;
  const auto obs = toRangeScan(t, o);
  EXPECT_EQ(obs->sensorLabel, "OMNI_POINTS");
  EXPECT_EQ(obs->timestamp, o.timestamp);
  EXPECT_NEAR(obs->sensorPose.z(), 1.30, 1e-12);
  EXPECT_FALSE(obs->range_is_depth);
  EXPECT_FLOAT_EQ(obs->rangeUnits, 0.001f);
  const auto cam = strata::decodePanorama(obs->cameraParams, strata::kCylindricalRangeImageName);
  ASSERT_TRUE(cam);
  EXPECT_EQ(cam->width, 720);
  EXPECT_EQ(cam->height, 100);
  EXPECT_NEAR(cam->vfovDeg, 60.0, 1e-9);
  ASSERT_TRUE(obs->hasRangeImage);
  ASSERT_EQ(obs->rangeImage.rows(), 100);
  ASSERT_EQ(obs->rangeImage.cols(), 720);
  ASSERT_EQ(obs->rangeImageOtherLayers.count(kSigmaRangeLayer), 1u);
  ASSERT_EQ(obs->rangeImageOtherLayers.count(kSigmaDirectionLayer), 1u);
  const auto& sr = obs->rangeImageOtherLayers.at(kSigmaRangeLayer);
  const auto& sd = obs->rangeImageOtherLayers.at(kSigmaDirectionLayer);
  ASSERT_EQ(sr.rows(), 100);
  ASSERT_EQ(sd.cols(), 720);
  std::size_t nonzero = 0;
  for (int v = 0; v < 100; ++v)
    for (int u = 0; u < 720; ++u) {
      const std::size_t i = t.index(u, v);
      const auto r = obs->rangeImage(v, u);
      if (t.range[i] > 0) {
        ++nonzero;
        EXPECT_NEAR(r, t.range[i] * 1000, 0.5 + 1e-3);
        EXPECT_NEAR(sr(v, u), t.sigmaRange[i] * 1000, 0.5 + 1e-3);
        EXPECT_NEAR(sd(v, u), t.sigmaDirection[i] * 1e6, 0.5 + 1e-3);
        EXPECT_GT(sr(v, u), 0);
      } else {
        EXPECT_EQ(r, 0);
        EXPECT_EQ(sr(v, u), 0);
        EXPECT_EQ(sd(v, u), 0);
      }
    }
  ASSERT_TRUE(obs->hasPoints3D);
  ASSERT_EQ(obs->points3D_x.size(), nonzero);
  ASSERT_EQ(obs->points3D_idxs_x.size(), nonzero);
  ASSERT_EQ(obs->points3D_idxs_y.size(), nonzero);
  EXPECT_EQ(nonzero, 70u * 360u);
  for (std::size_t j = 0; j < nonzero; ++j) {
    const int u = obs->points3D_idxs_x[j], v = obs->points3D_idxs_y[j];
    const double range = std::sqrt(obs->points3D_x[j] * obs->points3D_x[j] +
                                   obs->points3D_y[j] * obs->points3D_y[j] +
                                   obs->points3D_z[j] * obs->points3D_z[j]);
    EXPECT_NEAR(range, obs->rangeImage(v, u) * 0.001, 0.0006);
    const auto px =
        rig.camera.pointToPixel({obs->points3D_x[j], obs->points3D_y[j], obs->points3D_z[j]});
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->first, u, 1e-3);
    EXPECT_NEAR(px->second, v, 1e-3);
  }
  EXPECT_NEAR(obs->stdError, medianSigmaRange(t), 1e-7);
  EXPECT_GT(obs->stdError, 0.f);

  // It survives MRPT serialisation (the mapper may read it back from a rawlog).
  mrpt::io::CMemoryStream buf;
  auto ar = mrpt::serialization::archiveFrom(buf);
  ar << *obs;
  buf.Seek(0);
  mrpt::obs::CObservation3DRangeScan back;
  ar >> back;
  EXPECT_EQ(back.rangeImage(60, 100), obs->rangeImage(60, 100));
  ASSERT_EQ(back.rangeImageOtherLayers.count(kSigmaRangeLayer), 1u);
  // MRPT 2.5.8 reads the extra layers back transposed in shape; the SDK's repair undoes it.
  EXPECT_EQ(back.rangeImageOtherLayers.at(kSigmaRangeLayer).rows(), 720);
  EXPECT_EQ(strata::restoreRangeImageLayerShapes(back), 2u);
  EXPECT_EQ(strata::restoreRangeImageLayerShapes(back), 0u);
  for (const char* layer : {kSigmaRangeLayer, kSigmaDirectionLayer}) {
    const auto& a = back.rangeImageOtherLayers.at(layer);
    const auto& b = obs->rangeImageOtherLayers.at(layer);
    ASSERT_EQ(a.rows(), 100);
    ASSERT_EQ(a.cols(), 720);
    EXPECT_TRUE(a == b) << layer;
  }
  EXPECT_EQ(back.cameraParams.cameraName, strata::kCylindricalRangeImageName);
  EXPECT_EQ(back.points3D_idxs_y.size(), nonzero);
}

TEST(OmniStereoRangeScan, RejectsRangesTheImageCannotHold) {
  const strata::OmniStereoRig rig;
  TriangulatedImage t = sample(rig);
  t.range[t.index(0, 50)] = 70.0f;
  RangeScanOptions o;
  o.camera = rig.camera;
  EXPECT_THROW(toRangeScan(t, o), std::invalid_argument);
  o.camera.width = 360;
  EXPECT_THROW(toRangeScan(sample(rig), o), std::invalid_argument);
}
