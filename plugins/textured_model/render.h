/// @file render.h
/// Pictures of the textured model without a GPU (Sec. VI, Figs. 9-10): every pixel's ray is
/// cast against the model's textured rectangles (segments, floor, ceiling) and the nearest one
/// is sampled bilinearly. Pinhole views use the simulator's convention (sim_world/render.h
/// renderPinhole: looking along the pose's x axis, z up, pixel centres at integers); panoramic
/// views the cylindrical panorama of strata/camera_models.h. Also the MRPT `.3Dscene` export.
#pragma once

#include "model.h"

#include <strata/camera_models.h>

#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/poses/CPose3D.h>

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace strata::textured_model {

/// A textured rectangle origin + a e1 + b e2, (a, b) in [0, 1]^2, e1 perpendicular to e2.
struct TexturedQuad {
  mrpt::math::TPoint3D origin;
  mrpt::math::TVector3D e1, e2;
  const cv::Mat* texture = nullptr;  ///< BGR
  /// false: the image spans the quad once, texel centres at the corners (column = a (W-1),
  /// row = b (H-1): the segment texture contract). true: the image repeats every `tile`
  /// metres like OBJ texture coordinates (u = a |e1| / tile, v = b |e2| / tile, v bottom-up).
  bool tiled = false;
  double tile = 1;
};

/// The quads of a model: one per segment (textureless segments use `untextured`, which must
/// outlive the quads), the floor and the ceiling.
std::vector<TexturedQuad> modelQuads(const Model& model, const cv::Mat& untextured);

struct RenderCamera {
  enum class Kind { Pinhole, Panorama } kind = Kind::Pinhole;
  int width = 640, height = 480;
  double hfovDeg = 90;        ///< pinhole horizontal field of view
  double vfovDeg = 60;        ///< panorama vertical field of view
  mrpt::poses::CPose3D pose;  ///< world pose of the camera centre (x forward, z up)
};

struct Rendering {
  cv::Mat image;    ///< CV_8UC3 BGR, black where nothing is hit
  cv::Mat covered;  ///< CV_8U, 255 where a quad is hit
};

Rendering renderQuads(const std::vector<TexturedQuad>& quads, const RenderCamera& camera);

/// The model as an MRPT scene: one mrpt::opengl::CSetOfTexturedTriangles per segment (two
/// triangles, texture coordinates (0,0) at image row 0 / column 0), the floor and ceiling as
/// grids of tiles.
mrpt::opengl::COpenGLScene::Ptr buildScene(const Model& model, const cv::Mat& untextured);
/// Save a scene gzip-compressed, as MRPT's apps (SceneViewer3D) write and read `.3Dscene` files.
void saveScene(const mrpt::opengl::COpenGLScene& scene, const std::string& path);

/// Mean absolute difference (grey levels, over the three channels) of two same-size BGR
/// images over the pixels where `mask` is non-zero; -1 when the mask is empty.
double meanAbsDifference(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask);

}  // namespace strata::textured_model
