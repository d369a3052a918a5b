// textured_model on the simulated office (datasets/worlds/office.world): plane segments on the
// true corridor walls, panoramas the simulator renders along the acquisition route. The
// extracted textures are compared with the world's own surface colours (the simulator's
// texture functions at the texel's true surface point), and the model's render with the
// simulator's view from the same pose (Figs. 9-10).
#include "office_fixture.h"
#include "textured_model/render.h"

#include "sim_world/render.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

namespace txm = strata::textured_model;
namespace tt = strata::textured_model::testing;
using mrpt::poses::CPose3D;

namespace {

struct Office {
  std::shared_ptr<const tt::sim::Scene> scene = tt::officeScene();
  std::vector<txm::Segment> segments;
  std::vector<txm::View> views;
  txm::ExtractionResult result;

  Office() {
    segments = txm::segmentsFromPolygons(tt::wallQuads(tt::officeCorridorWalls()),
                                         txm::LayerBands{}, "office walls");
    // Every second position of the corridor leg of the acquisition route (x 0.8 -> 5.6).
    const auto poses = tt::routePoses(*scene, 0, 22);
    for (std::size_t k = 0; k < poses.size(); k += 2)
      views.push_back(tt::viewOf(*tt::stereoAt(*scene, poses[k], k), poses[k], k));
    result = txm::extractTextures(segments, views, txm::ExtractionOptions{});
  }
};

const Office& office() {
  static const Office o;
  return o;
}

}  // namespace

TEST(TexturedModelOffice, TexturesAgreeWithTheWorldsSurfaceColours) {
  const Office& o = office();
  ASSERT_EQ(o.views.size(), 12u);
  ASSERT_EQ(o.segments.size(), 24u);
  double sum = 0, control = 0;
  long long n = 0, textured = 0;
  double worst = 0;
  for (std::size_t s = 0; s < o.segments.size(); ++s) {
    const auto& t = o.result.segments[s];
    if (t.view < 0) continue;
    ++textured;
    const txm::View& v = o.views[static_cast<std::size_t>(t.view)];
    const mrpt::math::TPoint3D c(v.cameraPose.x(), v.cameraPose.y(), v.cameraPose.z());
    double segSum = 0;
    long long segN = 0;
    for (int row = 0; row < 256; row += 3)
      for (int col = 0; col < 256; col += 3) {
        double u, vv;
        const auto p = txm::texelPoint(o.segments[s], col, row, 256);
        if (!txm::texelVisible(v, o.segments, static_cast<int>(s), p, u, vv)) continue;
        cv::Vec3b truth, mirrored;
        if (!tt::trueColour(*o.scene, c, p, v.camera, truth)) continue;
        const auto pm = txm::texelPoint(o.segments[s], 255 - col, 255 - row, 256);
        if (!tt::trueColour(*o.scene, c, pm, v.camera, mirrored)) continue;
        const cv::Vec3b got = t.texture.at<cv::Vec3b>(row, col);
        double e = 0, em = 0;
        for (int k = 0; k < 3; ++k) {
          e += std::abs(got[k] - truth[k]) / 3.0;
          em += std::abs(got[k] - mirrored[k]) / 3.0;
        }
        sum += e, control += em, segSum += e;
        ++n, ++segN;
      }
    if (segN > 100) worst = std::max(worst, segSum / segN);
  }
  ASSERT_GT(n, 20000);
  const double mean = sum / n, meanControl = control / n;
  std::printf(
      "textured %lld of %zu segments; %lld texels: mean |texture - world| = %.2f grey "
      "levels (worst segment %.2f), against the mirrored surface %.2f\n",
      textured, o.segments.size(), n, mean, worst, meanControl);
  EXPECT_GE(textured, 20);
  EXPECT_LT(mean, 6.0);
  EXPECT_LT(worst, 12.0);
  EXPECT_GT(meanControl, 2.0 * mean);
}

TEST(TexturedModelOffice, EachSegmentTakesItsLargestMappedArea) {
  const Office& o = office();
  for (std::size_t s = 0; s < o.segments.size(); ++s) {
    const auto& t = o.result.segments[s];
    long long best = 0;
    for (const auto& a : o.result.areas) best = std::max(best, a[s]);
    if (best < txm::ExtractionOptions{}.minMappedArea) {
      EXPECT_EQ(t.view, -1);
      continue;
    }
    EXPECT_EQ(t.mappedArea, best) << "segment " << s;
    // The area is what the segment really occupies in that panorama: its pixels whose true
    // first hit (simulator) is on the wall within the segment's band (a few edge pixels and
    // the door frame aside).
    const txm::View& v = o.views[static_cast<std::size_t>(t.view)];
    const auto ids = txm::segmentIdBuffer(v, o.segments);
    long long onWall = 0, ofSegment = 0;
    for (int row = 0; row < v.camera.height; ++row)
      for (int col = 0; col < v.camera.width; ++col) {
        if (ids[static_cast<std::size_t>(row) * v.camera.width + col] != static_cast<int>(s))
          continue;
        ++ofSegment;
        const auto r = v.camera.pixelToRay(col, row);
        mrpt::math::TPoint3D d;
        v.cameraPose.composePoint(r, d);
        tt::sim::Hit hit;
        const tt::sim::Ray ray{
            {v.cameraPose.x(), v.cameraPose.y(), v.cameraPose.z()},
            {d.x - v.cameraPose.x(), d.y - v.cameraPose.y(), d.z - v.cameraPose.z()}};
        if (o.scene->cast(ray, 50, hit) && hit.cls == tt::sim::kWall &&
            hit.point.z >= o.segments[s].zMin - 0.03 && hit.point.z <= o.segments[s].zMax + 0.03)
          ++onWall;
      }
    EXPECT_EQ(ofSegment, t.mappedArea);
    // Layer 0 is partly hidden by furniture the model does not have (the corridor cabinet
    // and bin stand in front of two stretches: measured 76 % and 89 % wall pixels).
    const double need = o.segments[s].layer == 0 ? 0.7 : 0.97;
    std::printf("segment %zu (layer %d): %lld px, %.1f %% on the true wall\n", s,
                o.segments[s].layer, ofSegment, 100.0 * onWall / ofSegment);
    EXPECT_GT(onWall, need * ofSegment) << "segment " << s;
  }
}

TEST(TexturedModelOffice, RenderedModelLooksLikeTheSimulatorsView) {
  const Office& o = office();
  txm::Model m;
  for (std::size_t s = 0; s < o.segments.size(); ++s) {
    txm::SegmentRecord r;
    r.index = static_cast<int>(s);
    r.segment = o.segments[s];
    m.segments.push_back(r);
    m.textures.push_back(o.result.segments[s].texture);
  }
  const cv::Mat grey(4, 4, CV_8UC3, cv::Scalar(128, 128, 128));
  txm::RenderCamera cam;
  cam.width = 160, cam.height = 120, cam.hfovDeg = 90;
  // Looking down the corridor and at the south wall, from the camera height of the route.
  for (const auto& pose :
       {CPose3D(1.0, 1.4, 1.1, 0, 0, 0), CPose3D(5.5, 1.2, 1.1, -M_PI / 2, 0, 0)}) {
    cam.pose = pose;
    const auto ours = txm::renderQuads(txm::modelQuads(m, grey), cam);
    const cv::Mat truth = tt::sim::renderPinhole(*o.scene, pose, cam.width, cam.height, 90, 100)
                              .asCvMat<cv::Mat>(mrpt::img::DEEP_COPY);
    // Only pixels where the model's segment is the true first surface (the model has no
    // furniture, doors or floor here).
    cv::Mat mask = ours.covered.clone();
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        if (!mask.at<unsigned char>(y, x)) continue;
        const mrpt::math::TPoint3D l(0.5 * cam.width / std::tan(M_PI / 4),
                                     0.5 * (cam.width - 1) - x, 0.5 * (cam.height - 1) - y);
        mrpt::math::TPoint3D w;
        pose.composePoint(l, w);
        tt::sim::Vec3 d{w.x - pose.x(), w.y - pose.y(), w.z - pose.z()};
        tt::sim::Hit hit;
        if (!o.scene->cast({{pose.x(), pose.y(), pose.z()}, tt::sim::normalized(d)}, 100, hit) ||
            hit.cls != tt::sim::kWall || hit.point.z > 1.6)
          mask.at<unsigned char>(y, x) = 0;
      }
    const double mad = txm::meanAbsDifference(ours.image, truth, mask);
    // Against the simulator's view shifted by 8 columns: what a misplaced texture would give.
    cv::Mat shifted = cv::Mat::zeros(truth.size(), truth.type());
    truth(cv::Rect(8, 0, cam.width - 8, cam.height))
        .copyTo(shifted(cv::Rect(0, 0, cam.width - 8, cam.height)));
    cv::Mat m2 = mask.clone();
    m2(cv::Rect(cam.width - 8, 0, 8, cam.height)).setTo(0);
    const double madShifted = txm::meanAbsDifference(ours.image, shifted, m2);
    std::printf("view %s: %d wall pixels, mean |model - simulator| = %.2f (shifted 8 px: %.2f)\n",
                pose.asString().c_str(), cv::countNonZero(mask), mad, madShifted);
    EXPECT_GT(cv::countNonZero(mask), cam.width * cam.height / 10);
    EXPECT_LT(mad, 10.0);
    EXPECT_LT(mad, madShifted);
  }
}
