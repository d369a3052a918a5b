#include "plugin.h"

#include <strata/errors.h>
#include <strata/outputs.h>
#include <strata/param_binding.h>
#include <strata/registry.h>

#include <mrpt/math/TPolygon3D.h>
#include <mrpt/obs/CObservationStereoImages.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <tuple>

namespace strata::textured_model {

namespace {

using Polygons = std::vector<mrpt::math::TPolygon3D>;

void writePng(const std::string& path, const cv::Mat& img) {
  writeAtomically(path, [&](const std::string& tmp) {
    if (!cv::imwrite(tmp, img)) throw OutputError(path, "could not write the PNG");
  });
}

}  // namespace

std::vector<mrpt::poses::CPose3D> parseViewPoses(const std::string& text, std::string& error) {
  std::vector<mrpt::poses::CPose3D> out;
  std::stringstream ss(text);
  std::string item;
  std::size_t k = 0;
  while (std::getline(ss, item, ';')) {
    ++k;
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    const auto v = parse::reals(item, 6);
    if (!v) {
      error = "view " + std::to_string(k) + " ('" + item +
              "') is not 'x y z yaw_deg pitch_deg roll_deg'";
      return {};
    }
    const double d = M_PI / 180.0;
    out.emplace_back((*v)[0], (*v)[1], (*v)[2], (*v)[3] * d, (*v)[4] * d, (*v)[5] * d);
  }
  return out;
}

namespace {

enum class Camera { Upper, Lower };

/// A flat or textured floor or ceiling, as configured.
struct SurfaceSettings {
  std::string texture;  ///< image path; empty: the colour
  std::string colour;   ///< "R,G,B"
  double tile = 1.0;    ///< m per texture image
};

struct MapperSettings {
  std::string segments = "contours.segments";
  std::string stereoLabel = "OMNISTEREO";
  Camera camera = Camera::Upper;
  ExtractionOptions extraction;  ///< `unseen` from unseenColour
  std::string unseenColour = "128,128,128";
  LayerBands bands;
  double ceilingHeight = 2.6;  ///< m (Sec. VI)
  double margin = 0.2;         ///< m
  SurfaceSettings floor{"", "168,160,148", 1.0}, ceiling{"", "232,232,226", 1.0};
  std::string views;        ///< "x y z yaw pitch roll; ..."
  RenderCamera viewCamera;  ///< of every rendered view (its pose from `views`)
  bool scene = true;
};

using strata::ParamBinding;

ParamBinding<SurfaceSettings> surfaceKeys(const std::string& which) {
  using S = SurfaceSettings;
  const std::string Which =
      std::string(1, static_cast<char>(std::toupper(which[0]))) + which.substr(1);
  return ParamBinding<S>()
      .path(which + "_texture", &S::texture)
      .describe(Which + " texture image (one tile); empty: " + which + "_color")
      .string(which + "_color", &S::colour)
      .describe("R,G,B of a flat " + which)
      .real(which + "_tile", &S::tile)
      .unitIs("m")
      .range(0.01, 1000)
      .describe("Metres of " + which + " covered by one " + which + "_texture image");
}

// Sec. V: the textures of the plane segments.
ParamBinding<MapperSettings> textureKeys() {
  using M = MapperSettings;
  using E = ExtractionOptions;
  using B = LayerBands;
  return ParamBinding<M>()
      .group(&M::extraction,
             ParamBinding<E>()
                 .integer("texture_size", &E::textureSize)
                 .range(2, 4096)
                 .unitIs("px")
                 .describe("Side of each square segment texture (Sec. V: 256 x 256)")
                 .integer("min_mapped_area", &E::minMappedArea)
                 .min(1)
                 .unitIs("px")
                 .describe("A segment whose largest visible mapped region is smaller gets no "
                           "texture (not in the paper)")
                 .boolean("fill_from_other_views", &E::fillFromOtherViews)
                 .describe("Texels hidden in the selected view come from the next-largest view "
                           "that sees them (not in the paper)"))
      .string("unseen_color", &M::unseenColour)
      .describe("R,G,B of texels no view sees")
      .group(
          &M::bands,
          ParamBinding<B>()
              .realAt("layer1_bottom", &B::bounds, 0)
              .unitIs("m")
              .describe("Segment layer from its height band: layer 1 from here (Sec. IV-A: 60 cm)")
              .realAt("layer2_bottom", &B::bounds, 1)
              .unitIs("m")
              .describe("Layer 2 from here (Sec. IV-A: 85 cm)")
              .realAt("layer3_bottom", &B::bounds, 2)
              .unitIs("m")
              .describe("Layer 3 from here (Sec. IV-A: 120 cm)")
              .realAt("layer3_top", &B::bounds, 3)
              .unitIs("m")
              .describe("Top of layer 3 (Sec. IV-A: 160 cm)"));
}

// Sec. VI: floor and ceiling; Figs. 9-10: rendered views.
ParamBinding<MapperSettings> surfaceAndViewKeys() {
  using M = MapperSettings;
  using C = RenderCamera;
  return ParamBinding<M>()
      .real("ceiling_height", &M::ceilingHeight)
      .unitIs("m")
      .range(0.1, 100)
      .describe("Ceiling height (Sec. VI: given manually; office.world: 2.6 m)")
      .real("surface_margin", &M::margin)
      .unitIs("m")
      .range(0, 100)
      .describe("Floor and ceiling cover the segments' bounding box grown by this")
      .group(&M::floor, surfaceKeys("floor"))
      .group(&M::ceiling, surfaceKeys("ceiling"))
      .string("views", &M::views)
      .describe(
          "Rendered viewpoints (Figs. 9-10): 'x y z yaw pitch roll' (m, deg) separated by ';'; "
          "written as view_<k>.png")
      .group(&M::viewCamera,
             ParamBinding<C>()
                 .choice("view_model", &C::kind,
                         {{"pinhole", C::Kind::Pinhole}, {"panorama", C::Kind::Panorama}})
                 .describe("Camera of the rendered views: pinhole (x forward, z up) or "
                           "cylindrical panorama")
                 .integer("view_width", &C::width)
                 .range(8, 8192)
                 .unitIs("px")
                 .describe("Rendered view width")
                 .integer("view_height", &C::height)
                 .range(8, 8192)
                 .unitIs("px")
                 .describe("Rendered view height")
                 .real("view_hfov", &C::hfovDeg)
                 .unitIs("deg")
                 .range(1, 179)
                 .describe("Pinhole views: horizontal field of view")
                 .real("view_vfov", &C::vfovDeg)
                 .unitIs("deg")
                 .range(1, 170)
                 .describe("Panoramic views: vertical field of view"))
      .boolean("scene", &M::scene)
      .describe("Also write model.3Dscene (MRPT COpenGLScene, gzipped)");
}

const ParamBinding<MapperSettings>& mapperBinding() {
  using M = MapperSettings;
  static const auto b =
      ParamBinding<M>()
          .string("segments", &M::segments)
          .describe(
              "Product of plane segments (layered_contours: vector<TPolygon3D> of vertical "
              "quads); list this mapper after it")
          .string("stereo_label", &M::stereoLabel)
          .describe("Sensor label of the omnistereo pair (CObservationStereoImages)")
          .choice("camera", &M::camera, {{"upper", Camera::Upper}, {"lower", Camera::Lower}})
          .describe("Panorama textures are taken from: upper (leftImage) or lower (rightImage)")
          .append(textureKeys())
          .append(surfaceAndViewKeys());
  return b;
}

}  // namespace

ParamSchema TexturedModelMapper::schema() {
  ParamSchema s;
  mapperBinding().declare(s);
  return s;
}

void TexturedModelMapper::configure(const Params& p) {
  const std::string& file = context().configFile;
  const std::string& section = p.instance();
  const MapperSettings m = mapperBinding().read(p);
  segmentsName_ = m.segments;
  if (segmentsName_.empty())
    throw ConfigError(file, section, "segments",
                      "must name the plane segments product, e.g. contours.segments");
  label_ = m.stereoLabel;
  if (label_.empty()) throw ConfigError(file, section, "stereo_label", "must not be empty");
  useLower_ = m.camera == Camera::Lower;
  options_ = m.extraction;
  if (!parseColor(m.unseenColour, options_.unseen))
    throw ConfigError(file, section, "unseen_color", "expected R,G,B with 0-255 each");
  const char* keys[4] = {"layer1_bottom", "layer2_bottom", "layer3_bottom", "layer3_top"};
  bands_ = m.bands;
  for (int i = 1; i < 4; ++i)
    if (!(bands_.bounds[i] > bands_.bounds[i - 1]))
      throw ConfigError(file, section, keys[i], std::string("must be above ") + keys[i - 1]);
  ceilingHeight_ = m.ceilingHeight;
  margin_ = m.margin;
  for (auto [prefix, given, sp] :
       {std::tuple{"floor", &m.floor, &floor_}, std::tuple{"ceiling", &m.ceiling, &ceiling_}}) {
    const std::string pre = prefix;
    sp->texture = given->texture;
    if (!parseColor(given->colour, sp->colour))
      throw ConfigError(file, section, pre + "_color", "expected R,G,B with 0-255 each");
    sp->tile = given->tile;
    if (!sp->texture.empty() && !std::filesystem::is_regular_file(sp->texture))
      throw ConfigError(file, section, pre + "_texture",
                        "no such image file '" + sp->texture + "'");
  }
  std::string error;
  const auto poses = parseViewPoses(m.views, error);
  if (!error.empty()) throw ConfigError(file, section, "views", error);
  for (const auto& pose : poses) {
    RenderCamera c = m.viewCamera;
    c.pose = pose;
    renderViews_.push_back(c);
  }
  writeScene_ = m.scene;
  cv::Vec3b u = options_.unseen;
  untextured_ = cv::Mat(4, 4, CV_8UC3, cv::Scalar(u[0], u[1], u[2]));
}

std::vector<ProductDecl> TexturedModelMapper::needs() const {
  return {ProductDecl::of<Polygons>(segmentsName_, "std::vector<TPolygon3D>")};
}

void TexturedModelMapper::process(const Frame& frame, const Trajectory& /*trajectory*/) {
  ++frames_;
  mrpt::obs::CObservationStereoImages::Ptr st;
  for (const auto& o : frame.observations) {
    auto s = std::dynamic_pointer_cast<mrpt::obs::CObservationStereoImages>(o);
    if (!s) continue;
    ++labelsSeen_[s->sensorLabel];
    if (s->sensorLabel == label_ && !st) st = s;
  }
  if (!st) {
    ++framesWithoutStereo_;
    return;
  }
  const auto rig = decodeRig(*st);
  if (!rig)
    throw DataError(frame.sourceRecord, frame.index,
                    "stereo observation '" + label_ +
                        "' does not carry the cylindrical panorama rig of strata/camera_models.h "
                        "(leftCamera/rightCamera cameraName '" +
                        kCylindricalPanoramaName + "')");
  const mrpt::img::CImage& img = useLower_ ? st->imageRight : st->imageLeft;
  if (static_cast<int>(img.getWidth()) != rig->camera.width ||
      static_cast<int>(img.getHeight()) != rig->camera.height)
    throw DataError(frame.sourceRecord, frame.index,
                    "stereo observation '" + label_ + "': the " + (useLower_ ? "lower" : "upper") +
                        " image is " + std::to_string(img.getWidth()) + " x " +
                        std::to_string(img.getHeight()) + ", its camera model says " +
                        std::to_string(rig->camera.width) + " x " +
                        std::to_string(rig->camera.height));
  Kept k;
  k.frame = frame.index;
  k.stamp = frame.timestamp;
  k.record = frame.sourceRecord;
  cv::Mat m = img.asCvMat<cv::Mat>(mrpt::img::SHALLOW_COPY);
  if (m.channels() == 1)
    cv::cvtColor(m, k.image, cv::COLOR_GRAY2BGR);
  else if (m.channels() == 3)
    k.image = m.clone();
  else
    throw DataError(
        frame.sourceRecord, frame.index,
        "stereo image has " + std::to_string(m.channels()) + " channels (expected 1 or 3)");
  if (k.image.depth() != CV_8U)
    throw DataError(frame.sourceRecord, frame.index, "stereo image is not 8-bit");
  k.camera = rig->camera;
  const mrpt::poses::CPose3D cam(useLower_ ? rig->lowerCenter().x : rig->upperCenter().x, 0,
                                 useLower_ ? rig->lowerCenter().z : rig->upperCenter().z, 0, 0, 0);
  k.cameraOnRobot = cam;
  if (frame.pose) k.pose = *frame.pose;
  kept_.push_back(std::move(k));
}

void TexturedModelMapper::trajectoryFinal(const Trajectory& trajectory) { final_ = trajectory; }

Surface TexturedModelMapper::surface(const std::string& prefix, double z,
                                     const std::vector<Segment>& segs) const {
  const SurfaceParams& sp = prefix == "floor" ? floor_ : ceiling_;
  Surface s;
  s.z = z;
  s.xMin = s.yMin = 1e300, s.xMax = s.yMax = -1e300;
  for (const auto& g : segs) {
    s.xMin = std::min({s.xMin, g.ax, g.bx}), s.xMax = std::max({s.xMax, g.ax, g.bx});
    s.yMin = std::min({s.yMin, g.ay, g.by}), s.yMax = std::max({s.yMax, g.ay, g.by});
  }
  if (segs.empty()) s.xMin = s.yMin = s.xMax = s.yMax = 0;
  s.xMin -= margin_, s.yMin -= margin_, s.xMax += margin_, s.yMax += margin_;
  if (s.xMax - s.xMin < 1e-3) s.xMax = s.xMin + 1;
  if (s.yMax - s.yMin < 1e-3) s.yMax = s.yMin + 1;
  s.tile = sp.tile;
  if (!sp.texture.empty()) {
    s.texture = cv::imread(sp.texture, cv::IMREAD_COLOR);
    if (s.texture.empty())
      throw DataError(sp.texture, DataError::kNoRecord,
                      "cannot read the " + prefix + " texture image");
  } else {
    s.texture = cv::Mat(8, 8, CV_8UC3, cv::Scalar(sp.colour[0], sp.colour[1], sp.colour[2]));
  }
  return s;
}

void TexturedModelMapper::compute() {
  const auto polys = context().products->find<Polygons>(segmentsName_);
  if (!polys)
    throw Error("product '" + segmentsName_ + "' needed by '" + context().instance +
                "' has not been published (list this mapper after the layered_contours instance "
                "in [pipeline] mappers, and check the `segments` key)");
  const auto segments =
      segmentsFromPolygons(*polys, bands_, "product '" + segmentsName_ + "' polygon");
  views_.clear();
  candidates_.clear();
  framesWithoutPose_ = 0;
  for (const auto& k : kept_) {
    std::optional<mrpt::poses::CPose3D> pose;
    if (final_) {
      if (const auto e = final_->entryOf(k.frame)) pose = final_->poses()[*e].pose;
    }
    if (!pose) pose = k.pose;
    if (!pose) {
      ++framesWithoutPose_;
      continue;
    }
    if (!std::isfinite(pose->x()) || !std::isfinite(pose->y()) || !std::isfinite(pose->z()) ||
        !std::isfinite(pose->yaw()))
      throw DataError(k.record, k.frame, "the robot pose of this frame is not finite");
    View v;
    v.frame = k.frame;
    v.image = k.image;
    v.camera = k.camera;
    v.cameraPose = *pose + k.cameraOnRobot;
    views_.push_back(std::move(v));
    candidates_.emplace_back(toSeconds(k.stamp), *pose);
  }
  if (views_.empty()) {
    std::string seen;
    for (const auto& [l, n] : labelsSeen_)
      seen += (seen.empty() ? "" : ", ") + ("'" + l + "' x" + std::to_string(n));
    throw DataError(context().instance, DataError::kNoRecord,
                    "no frame had a stereo pair labelled '" + label_ + "' with a pose (" +
                        std::to_string(frames_) + " frames, " + std::to_string(kept_.size()) +
                        " with the pair, " + std::to_string(framesWithoutPose_) +
                        " of them without a pose; " +
                        "stereo labels seen: " + (seen.empty() ? "none" : seen) +
                        "): textures need the omnistereo panoramas (stereo_label) and poses");
  }
  extraction_ = extractTextures(segments, views_, options_);
  model_ = Model{};
  for (std::size_t i = 0; i < segments.size(); ++i) {
    SegmentRecord r;
    r.index = static_cast<int>(i);
    r.segment = segments[i];
    const auto& t = extraction_.segments[i];
    if (t.view >= 0) {
      r.texture = texturePath(r.index);
      r.sourceFrame = static_cast<long long>(views_[static_cast<std::size_t>(t.view)].frame);
      r.mappedAreaPx = t.mappedArea;
    }
    model_.segments.push_back(r);
    model_.textures.push_back(t.texture);
  }
  model_.floor = surface("floor", 0.0, segments);
  model_.ceiling = surface("ceiling", ceilingHeight_, segments);
  computed_ = true;
}

void TexturedModelMapper::finalize() {
  // Mappers finalize in config order: layered_contours publishes its segments in its
  // finalize() when its inputs were there, else only in its save(); then compute in save().
  if (context().products->find<Polygons>(segmentsName_)) compute();
}

void TexturedModelMapper::save() {
  if (!computed_) {
    context().log.warn(
        "the segments product appeared only after this mapper's finalize(): computed in save()");
    compute();
  }
  const std::string dir = context().outputDir;
  std::filesystem::create_directories(joinPath(dir, "textures"));
  for (std::size_t i = 0; i < model_.segments.size(); ++i)
    if (!model_.segments[i].texture.empty())
      writePng(joinPath(dir, model_.segments[i].texture), model_.textures[i]);
  writePng(joinPath(dir, "textures/floor.png"), model_.floor.texture);
  writePng(joinPath(dir, "textures/ceiling.png"), model_.ceiling.texture);
  writeTextFile(joinPath(dir, "segments.csv"), segmentsCsv(model_.segments));
  writeTextFile(joinPath(dir, "model.mtl"), mtlText(model_));
  writeTextFile(joinPath(dir, "model.obj"), objText(model_));
  writeTextFile(joinPath(dir, "candidates.tum"), tumText(candidates_));
  if (writeScene_) {
    const auto scene = buildScene(model_, untextured_);
    const std::string path = joinPath(dir, "model.3Dscene");
    writeAtomically(path, [&](const std::string& tmp) { saveScene(*scene, tmp); });
  }
  const auto quads = modelQuads(model_, untextured_);
  for (std::size_t k = 0; k < renderViews_.size(); ++k)
    writePng(joinPath(dir, "view_" + std::to_string(k) + ".png"),
             renderQuads(quads, renderViews_[k]).image);
}

Report TexturedModelMapper::report() const {
  Report r;
  r.texts["segments_product"] = segmentsName_;
  r.numbers["frames"] = static_cast<double>(frames_);
  r.numbers["frames_without_stereo"] = static_cast<double>(framesWithoutStereo_);
  r.numbers["frames_without_pose"] = static_cast<double>(framesWithoutPose_);
  r.numbers["views"] = static_cast<double>(views_.size());
  if (!computed_) return r;
  std::size_t textured = 0;
  double coverage = 0;
  for (const auto& s : extraction_.segments)
    if (s.view >= 0) ++textured, coverage += s.coverage;
  r.numbers["segments"] = static_cast<double>(model_.segments.size());
  r.numbers["segments_textured"] = static_cast<double>(textured);
  r.numbers["mean_texel_coverage"] = textured ? coverage / textured : 0;
  r.numbers["extraction_seconds"] = extraction_.seconds;
  return r;
}

}  // namespace strata::textured_model

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::textured_model::TexturedModelMapper>(
    "textured_model", "1.0.0",
    "Textured indoor model (indoor omnistereo paper Sec. V-VI): per plane segment the panorama "
    "of largest mapped area warped to a 256 x 256 texture; OBJ/MTL, .3Dscene, rendered views"))
