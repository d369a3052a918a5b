/// @file localizer_core.h
/// The localization of the indoor paper (Sec. VII) on plain inputs: the local 3D map of the last
/// frames chained by odometry, geometric matching of every candidate point, then appearance
/// matching of the candidates kept after the geometry.
#pragma once

#include <strata/place_recognition.h>
#include "geometry_matching.h"
#include "model_files.h"
#include "texture_matching.h"

#include <strata/camera_models.h>

#include <deque>
#include <optional>
#include <vector>

namespace strata::model_localizer {

/// A planar pose (metres, radians).
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

/// a (+) b.
Pose2 compose(const Pose2& a, const Pose2& b);
/// a^-1.
Pose2 inverse(const Pose2& a);

/// The local 3D map of the test data (Sec. VII: "a local 3D map from several (currently, 10)
/// consecutive data of omnidirectional stereo and LRF"): the points of the last `frames`
/// frames, each in its own robot frame, brought into the newest frame's robot frame through
/// the odometry increments between them.
class LocalMapBuilder {
 public:
  explicit LocalMapBuilder(std::size_t frames = 10) : frames_(frames) {}
  /// Add a frame: its points (its robot frame) and the odometry increment from the previous
  /// frame to it (robot frame of the previous one; ignored for the first frame).
  void push(std::vector<LocalPoint> points, const Pose2& increment);
  /// Every kept point in the newest frame's robot frame.
  std::vector<LocalPoint> points() const;
  std::size_t size() const { return entries_.size(); }
  void clear() { entries_.clear(); }

 private:
  struct Entry {
    Pose2 odometry;  ///< integrated odometry of the frame
    std::vector<LocalPoint> points;
  };
  std::size_t frames_;
  std::deque<Entry> entries_;
};

/// Geometry (and, when computed, texture) score of one candidate for one frame.
struct CandidateResult {
  std::size_t candidate = 0;
  GeometryMatch geometry;
  std::optional<TextureMatch> texture;
  /// The orientation (rad) the texture matched best among the geometry's hypotheses (the
  /// geometry's best one when no texture was computed).
  double yaw = 0;
};

struct LocalizerOptions {
  GeometryOptions geometry;
  TextureOptions texture;
  /// (candidates, kept) pairs whose kept candidates get a texture score: the localizer's own
  /// configuration and every evaluated Table I row.
  std::vector<TableRowSpec> textureRows;
  /// Orientation hypotheses per candidate: the best SAD shifts at least `hypothesisSeparation`
  /// bins apart; the texture matching tries each and keeps the best (symmetric places such as
  /// a corridor give the geometry two orientations of similar SAD).
  int hypotheses = 3;
  /// m; kept candidates at least this far apart (keptAfterGeometry; 0 = the paper's best k).
  double keptSeparation = 0;
  int hypothesisSeparation = 30;
  /// Each hypothesis's orientation is searched by the texture SAD over +- yawSearch (rad) in
  /// steps of yawSearchStep, comparing every yawSearchStride-th pixel, before the full
  /// comparison at the best one (the geometry's orientation is off by 4 deg median, 10 deg at
  /// the 90th percentile at the candidates nearest to the truth; a few degrees of azimuth
  /// misregister every texture). 0: the geometry's orientations only (the paper).
  double yawSearch = 0;
  double yawSearchStep = 0.0523598775598;  // 3 deg
  int yawSearchStride = 3;
};

/// The test image of one frame for the appearance matching.
struct FrameImage {
  const RgbImage* image = nullptr;  ///< upper panorama
  CylindricalPanorama camera;
  double cameraHeight = 1.3;  ///< upper camera centre above the floor (m)
};

class ModelLocalizerCore {
 public:
  /// Precomputes every candidate's distance distribution (std::invalid_argument when the model
  /// has no candidate).
  ModelLocalizerCore(Model model, LocalizerOptions options);

  const Model& model() const { return model_; }
  const LocalizerOptions& options() const { return options_; }
  const DistanceDistribution& candidateDistribution(std::size_t i) const { return dists_.at(i); }

  /// Score every candidate against the local map's distribution; texture scores for the union
  /// of the candidates kept by `options.textureRows` when `image` has one.
  std::vector<CandidateResult> scoreFrame(const DistanceDistribution& local,
                                          const FrameImage& image) const;

  /// Of `results` (one per candidate, in candidate order), the chosen candidate index for a
  /// (candidates, kept) configuration: the best texture among the best `kept` by geometry.
  std::size_t choose(const std::vector<CandidateResult>& results, const TableRowSpec& row) const;

  /// Texture SAD search of the orientation around `yaw` (LocalizerOptions::yawSearch); `yaw`
  /// itself when the search is off.
  double searchYawByTexture(const Candidate& c, double yaw, const FrameImage& image) const;
  /// The orientation of candidate `candidate` refined by the texture SAD over yaw +- `bins`
  /// angular bins around `yaw` (the geometry's orientation has the bin width as step and is
  /// found at the candidate point, not at the test position). Returns `yaw` without an image.
  double refineYaw(std::size_t candidate, double yaw, const FrameImage& image, int bins) const;

 private:
  /// The orientation of yaw + k step, |k| <= steps, with the least texture SAD at candidate c.
  double bestYawByTexture(const Candidate& c, double yaw, const FrameImage& image, int steps,
                          double step, const TextureOptions& texture) const;

  Model model_;
  LocalizerOptions options_;
  std::vector<DistanceDistribution> dists_;
};

/// The per-candidate CSV rows of one frame (distance to truth from `truth`).
std::vector<CandidateScore> toScores(std::size_t frame, const Pose2& truth, const Model& model,
                                     const std::vector<CandidateResult>& results);

}  // namespace strata::model_localizer
