/// @file extraction.h
/// Texture extraction and mapping (indoor omnistereo paper, Sec. V, Fig. 8): for every plane
/// segment, the observation whose panorama maps the segment to the largest (visible) image
/// area is selected, and that region is warped to a square texture by sampling the panorama
/// bilinearly at the projection of each texel's 3D point.
#pragma once

#include "model.h"

#include <strata/camera_models.h>

#include <mrpt/poses/CPose3D.h>

#include <opencv2/core.hpp>

#include <cstddef>
#include <vector>

namespace strata::textured_model {

/// One observation: a cylindrical panorama (strata/camera_models.h) and the world pose of its
/// camera centre (camera frame = robot frame translated to the camera centre).
struct View {
  std::size_t frame = 0;  ///< the frame index it came from
  cv::Mat image;          ///< CV_8UC3 BGR, camera.width x camera.height
  CylindricalPanorama camera;
  mrpt::poses::CPose3D cameraPose;  ///< world pose of the camera centre
};

struct ExtractionOptions {
  int textureSize = 256;         ///< Sec. V: textures are 256 x 256 pixels
  long long minMappedArea = 16;  ///< px: a smaller visible region gives no texture (not in paper)
  /// Texels hidden (occluded or outside the image) in the selected view are taken from the
  /// view with the next largest area that sees them (not in the paper, which warps one region).
  bool fillFromOtherViews = true;
  cv::Vec3b unseen{128, 128, 128};  ///< BGR of texels no view sees
};

/// Per pixel of `view`, the index of the first segment its ray meets (-1: none), row-major.
/// Occlusion is tested with the model's own segments (both faces of each quad are opaque).
/// Upright cameras (no pitch or roll) are solved per column, others per pixel.
std::vector<int> segmentIdBuffer(const View& view, const std::vector<Segment>& segments);

/// Visible mapped area (pixels) of every segment in `view`: the pixels of segmentIdBuffer()
/// holding its index.
std::vector<long long> mappedAreas(const View& view, const std::vector<Segment>& segments);

/// Whether world point `p` is seen from the camera of `view` (inside the image, not on the
/// camera axis, no other segment than `self` between the camera centre and p); sets (u, v).
/// `occluders` (from occludersOf(), optional) restricts the occlusion test to those segments.
bool texelVisible(const View& view, const std::vector<Segment>& segments, int self,
                  const mrpt::math::TPoint3D& p, double& u, double& v,
                  const std::vector<int>* occluders = nullptr);

/// The segments that may hide part of segment `self` from the camera of `view`: those meeting
/// the floor-plan triangle (camera centre, a, b) (a superset; the exact test is per texel).
std::vector<int> occludersOf(const View& view, const std::vector<Segment>& segments, int self);

/// Bilinear sample of a panorama at (u, v) (pixel centres at integers; columns wrap around,
/// rows are clamped).
cv::Vec3b samplePanorama(const cv::Mat& image, double u, double v);

struct SegmentTexture {
  int view = -1;               ///< index into the views of the selected one, -1 when none
  long long mappedArea = 0;    ///< its visible mapped area, px
  cv::Mat texture;             ///< textureSize^2 BGR; empty when no view qualifies
  double coverage = 0;         ///< fraction of texels sampled from some view
  double primaryCoverage = 0;  ///< fraction sampled from the selected view
};

struct ExtractionResult {
  std::vector<SegmentTexture> segments;  ///< parallel to the input segments
  /// areas[v][s]: visible mapped area of segment s in view v.
  std::vector<std::vector<long long>> areas;
  double seconds = 0;
};

/// The world point of texel (col, row) of a segment's texture: column 0 at a, column n-1 at b;
/// row 0 at zMax, row n-1 at zMin (the model-files contract).
mrpt::math::TPoint3D texelPoint(const Segment& s, int col, int row, int n);

/// Sec. V for every segment: select the view of the largest mapped area, warp it to a texture.
ExtractionResult extractTextures(const std::vector<Segment>& segments,
                                 const std::vector<View>& views, const ExtractionOptions& options);

}  // namespace strata::textured_model
