/// @file texture_matching.h
/// Appearance matching of the indoor paper (Sec. VII, Fig. 12): the model's plane segments are
/// projected into the current frame's upper panorama at a candidate pose and orientation, and
/// the segments' textures are compared with the image by the sum of absolute differences over
/// the mapped region.
#pragma once

#include "model_files.h"

#include <strata/camera_models.h>

#include <cstddef>
#include <vector>

namespace strata::model_localizer {

struct TextureOptions {
  double maxDistance = 10.0;  ///< m; segments farther from the candidate are not projected
  int pixelStride = 1;        ///< compare every n-th column and row
  /// A candidate whose mapped region covers less than this fraction of the compared pixels
  /// gets no texture score (+inf): too little of the model is in view to judge it.
  double minMappedFraction = 0.02;
  int workingSize = 64;  ///< textures are box-filtered to this side for matching (reduceTexture)
};

struct TextureMatch {
  double sad = 0;            ///< mean |image - texture| per pixel and channel (grey levels)
  std::size_t mapped = 0;    ///< pixels of the mapped region
  std::size_t compared = 0;  ///< pixels looked at
  double sadSum = 0;         ///< plain sum of absolute differences over the mapped region
};

/// The image region each segment maps to and the texture comparison, for a robot at (x, y, yaw)
/// (world frame, metres, radians) whose upper camera centre is `cameraHeight` above the floor.
/// For every compared pixel the ray of the cylindrical panorama (camera_models.h) is cast into
/// the segments (vertical quads); the nearest quad hit is the surface seen there; when it has a
/// texture the pixel belongs to the mapped region and adds |image - texture| (texture column
/// = (width - 1) * position along a -> b, row = (height - 1) * (z_max - z) / (z_max - z_min),
/// nearest texel; any texture size).
/// The score is the mean over the mapped region (the SAD normalised by its area, so that
/// candidates seeing regions of different sizes compare fairly).
TextureMatch matchTexture(const std::vector<ModelSegment>& segments, const RgbImage& image,
                          const CylindricalPanorama& camera, double cameraHeight, double x,
                          double y, double yaw, const TextureOptions& options);

/// A square texture box-filtered down to size x size (size must divide the side; the texture
/// is returned unchanged otherwise). Panorama pixels cover a few centimetres of a segment, so a
/// smaller working copy loses nothing and keeps the textures in cache.
RgbImage reduceTexture(const RgbImage& texture, int size);

/// The same projection, writing the model's textures into an image of the panorama's size
/// (black where nothing is mapped) and, when `mask` is given, 255 in the mapped region.
RgbImage renderModelView(const std::vector<ModelSegment>& segments,
                         const CylindricalPanorama& camera, double cameraHeight, double x, double y,
                         double yaw, double maxDistance, RgbImage* mask = nullptr);

}  // namespace strata::model_localizer
