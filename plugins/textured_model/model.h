/// @file model.h
/// The textured indoor model of the indoor omnistereo paper (Sec. V-VI): vertical plane
/// segments (one per final layered contour segment) with a 256 x 256 texture each, a floor and
/// a ceiling, and the files of the "indoor model files" contract (README.md of this folder):
/// segments.csv, textures/seg_<i>.png, model.obj + model.mtl, candidates.tum.
///
/// Frames: world frame, metres, z up from the floor. Images are OpenCV CV_8UC3 in BGR order
/// (as mrpt::img::CImage keeps colour images and cv::imwrite expects them).
#pragma once

#include <mrpt/math/TPolygon3D.h>
#include <mrpt/poses/CPose3D.h>

#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <vector>

namespace strata::textured_model {

/// One vertical plane segment: the floor-plan line a -> b between heights zMin and zMax.
struct Segment {
  int layer = 0;  ///< 0..3 as in the paper's Sec. IV
  double ax = 0, ay = 0, bx = 0, by = 0;
  double zMin = 0, zMax = 0;

  double length() const;
};

/// Height bands of the four layers (Sec. IV-A): layer 0 below bounds[0], layer i in
/// [bounds[i-1], bounds[i]) for i = 1..3 (bounds[3] = top of layer 3).
struct LayerBands {
  std::array<double, 4> bounds{0.60, 0.85, 1.20, 1.60};
  /// Layer of a segment from the middle of its height band; a band above the top of layer 3
  /// counts as layer 3.
  int layerOf(double zMin, double zMax) const;
};

/// Segments from the layered_contours product: each polygon must be a vertical quad (4
/// finite vertices over exactly two floor-plan points, each at the quad's lowest and highest
/// z). a = the floor-plan point of vertex 0. Throws strata::DataError(source, i, ...) naming
/// the polygon index `i` on any other shape.
std::vector<Segment> segmentsFromPolygons(const std::vector<mrpt::math::TPolygon3D>& quads,
                                          const LayerBands& bands, const std::string& source);

/// The quad of a segment in the contract's vertex order: a@zMin, b@zMin, b@zMax, a@zMax.
mrpt::math::TPolygon3D toPolygon(const Segment& s);

/// A horizontal surface (floor or ceiling) over the rectangle [xMin, xMax] x [yMin, yMax].
struct Surface {
  double z = 0;
  double xMin = 0, yMin = 0, xMax = 0, yMax = 0;
  cv::Mat texture;  ///< one tile (BGR)
  double tile = 1;  ///< metres covered by one texture image (it repeats)
};

/// One row of segments.csv.
struct SegmentRecord {
  int index = 0;
  Segment segment;
  std::string texture;  ///< relative path of its PNG, "" if none
  long long sourceFrame = -1;
  long long mappedAreaPx = 0;
};

/// The whole model: segments with their textures (empty Mat when none), floor and ceiling.
struct Model {
  std::vector<SegmentRecord> segments;
  std::vector<cv::Mat> textures;  ///< parallel to segments
  Surface floor, ceiling;
};

inline constexpr const char* kSegmentsCsvHeader =
    "index,layer,ax,ay,bx,by,z_min,z_max,texture,source_frame,mapped_area_px";

/// The contract's relative texture path of segment `index`: "textures/seg_<index>.png".
std::string texturePath(int index);

std::string segmentsCsv(const std::vector<SegmentRecord>& rows);
/// Parse segments.csv; throws strata::DataError(path, line, ...) (line 1 = the header).
std::vector<SegmentRecord> parseSegmentsCsv(const std::string& text, const std::string& path);

/// model.obj and model.mtl text (the contract: one object per segment `layer<L>_seg<i>`, then
/// `floor` and `ceiling`). Surfaces use materials `floor` / `ceiling` with textures
/// textures/floor.png and textures/ceiling.png, repeated every `tile` metres.
std::string objText(const Model& model, const std::string& mtlName = "model.mtl");
std::string mtlText(const Model& model);

/// One object read back from an OBJ file.
struct ObjObject {
  std::string name, material;
  std::vector<mrpt::math::TPoint3D> vertices;  ///< of its face, in face order
  std::vector<std::array<double, 2>> uv;       ///< parallel to vertices
};
/// Parse the subset of OBJ written by objText() (v, vt, o, usemtl, f with v/vt, mtllib, #);
/// throws strata::DataError(path, line, ...).
std::vector<ObjObject> parseObj(const std::string& text, const std::string& path);
/// material name -> map_Kd path ("" when the material has none).
std::vector<std::pair<std::string, std::string>> parseMtl(const std::string& text,
                                                          const std::string& path);

/// TUM lines `t x y z qx qy qz qw` of the candidate poses.
std::string tumText(const std::vector<std::pair<double, mrpt::poses::CPose3D>>& poses);

/// Read a model folder written by the plugin: segments.csv, the textures it names, and floor /
/// ceiling from model.obj (their rectangles, heights and textures). Throws strata::DataError.
Model loadModel(const std::string& folder);

/// Parse "R,G,B" (0-255 each); false when malformed.
bool parseColor(const std::string& text, cv::Vec3b& bgr);

}  // namespace strata::textured_model
