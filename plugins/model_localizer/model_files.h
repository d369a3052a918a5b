/// @file model_files.h
/// The indoor model files written by the `textured_model` mapper and read by this localizer
/// (the contract is documented in README.md): `segments.csv`, `textures/seg_<index>.png`
/// (256 x 256 RGB) and `candidates.tum`. `model.obj` / `model.mtl` hold the same segments and
/// are not needed for localization.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace strata::model_localizer {

/// An 8-bit RGB image, row-major, 3 bytes per pixel (R, G, B).
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;

  bool empty() const { return width <= 0 || height <= 0; }
  const std::uint8_t* at(int col, int row) const {
    return &rgb[3 * (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(col))];
  }
  std::uint8_t* at(int col, int row) {
    return &rgb[3 * (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(col))];
  }
};

/// Side of the square segment textures (contract: 256 x 256).
inline constexpr int kTextureSize = 256;

/// One vertical plane segment of the model (world frame, metres). a -> b is its floor-plan
/// line; texture column 0 lies at a, column 255 at b; row 0 at zMax, row 255 at zMin.
struct ModelSegment {
  int index = 0;
  int layer = 0;  ///< 0..3 (indoor paper Sec. IV-A)
  double ax = 0, ay = 0, bx = 0, by = 0;
  double zMin = 0, zMax = 0;
  std::string texturePath;  ///< relative to the model folder; empty when none
  int sourceFrame = -1;
  double mappedAreaPx = 0;
  RgbImage texture;  ///< loaded texture (empty when none)
};

/// A candidate point: a modelling acquisition position (metres, radians).
struct Candidate {
  double time = 0;
  double x = 0, y = 0, yaw = 0;
};

struct Model {
  std::string folder;
  std::vector<ModelSegment> segments;
  std::vector<Candidate> candidates;
};

/// Header line of segments.csv (exactly).
inline constexpr const char* kSegmentsHeader =
    "index,layer,ax,ay,bx,by,z_min,z_max,texture,source_frame,mapped_area_px";

/// Read segments.csv (and, with `loadTextures`, each segment's PNG). Throws strata::DataError
/// naming the file and the 1-based line (the record) on a bad header, a wrong field count, a
/// malformed number, a layer outside 0..3, z_max <= z_min, a zero-length segment, a duplicate
/// index, or a texture that is missing or not 256 x 256.
std::vector<ModelSegment> readSegments(const std::string& csvPath, bool loadTextures = true);

/// Read candidates.tum (strata::loadTum: `t x y z qx qy qz qw`).
std::vector<Candidate> readCandidates(const std::string& tumPath);

/// Read a model folder: segments.csv, its textures and candidates.tum.
Model loadModel(const std::string& folder, bool loadTextures = true);

/// Write segments.csv, textures/seg_<index>.png and candidates.tum into `folder` (created when
/// missing), atomically per file: what a modelling run writes, used by tests and benchmarks.
void writeModel(const std::string& folder, const Model& model);

/// Read / write a PNG as RGB (strata::DataError / strata::OutputError naming the file).
RgbImage readPng(const std::string& path);
void writePng(const std::string& path, const RgbImage& image);

}  // namespace strata::model_localizer
