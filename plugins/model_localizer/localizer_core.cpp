#include "localizer_core.h"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace strata::model_localizer {

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, a.yaw + b.yaw};
}

Pose2 inverse(const Pose2& a) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, -a.yaw};
}

void LocalMapBuilder::push(std::vector<LocalPoint> points, const Pose2& increment) {
  Entry e;
  e.odometry = entries_.empty() ? Pose2{} : compose(entries_.back().odometry, increment);
  e.points = std::move(points);
  entries_.push_back(std::move(e));
  while (entries_.size() > frames_) entries_.pop_front();
}

std::vector<LocalPoint> LocalMapBuilder::points() const {
  std::vector<LocalPoint> out;
  if (entries_.empty()) return out;
  const Pose2 toCurrent = inverse(entries_.back().odometry);
  std::size_t n = 0;
  for (const Entry& e : entries_) n += e.points.size();
  out.reserve(n);
  for (const Entry& e : entries_) {
    const Pose2 rel = compose(toCurrent, e.odometry);
    const double c = std::cos(rel.yaw), s = std::sin(rel.yaw);
    for (const LocalPoint& p : e.points)
      out.push_back({static_cast<float>(rel.x + c * p.x - s * p.y),
                     static_cast<float>(rel.y + s * p.x + c * p.y), p.layer});
  }
  return out;
}

ModelLocalizerCore::ModelLocalizerCore(Model model, LocalizerOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  if (model_.candidates.empty()) throw std::invalid_argument("the model has no candidate point");
  for (ModelSegment& s : model_.segments)
    s.texture = reduceTexture(s.texture, options_.texture.workingSize);
  dists_.reserve(model_.candidates.size());
  for (const Candidate& c : model_.candidates)
    dists_.push_back(modelDistribution(model_.segments, c.x, c.y, options_.geometry));
}

std::vector<CandidateResult> ModelLocalizerCore::scoreFrame(const DistanceDistribution& local,
                                                            const FrameImage& image) const {
  const std::size_t n = model_.candidates.size();
  std::vector<CandidateResult> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i].candidate = i;
    out[i].geometry =
        matchDistributions(dists_[i], local, options_.hypotheses, options_.hypothesisSeparation,
                           options_.geometry.differenceCap);
    out[i].yaw = out[i].geometry.yaw;
  }
  if (!image.image || image.image->empty()) return out;
  // The union of the kept sets of every configuration that needs texture scores.
  std::vector<CandidateScore> g(n);
  for (std::size_t i = 0; i < n; ++i) {
    g[i].candidate = i;
    g[i].geometrySad = out[i].geometry.sad;
    g[i].candidateX = model_.candidates[i].x;
    g[i].candidateY = model_.candidates[i].y;
  }
  std::set<std::size_t> need;
  for (const TableRowSpec& row : options_.textureRows)
    for (std::size_t k : keptAfterGeometry(g, candidateSubset(n, row.candidates), row.kept,
                                           options_.keptSeparation))
      need.insert(k);
  const double binWidth = options_.geometry.binWidth();
  for (std::size_t i : need) {
    const Candidate& c = model_.candidates[i];
    for (const auto& [shift, sad] : out[i].geometry.alternatives) {
      const double yaw = searchYawByTexture(c, shift * binWidth, image);
      const TextureMatch m = matchTexture(model_.segments, *image.image, image.camera,
                                          image.cameraHeight, c.x, c.y, yaw, options_.texture);
      if (!out[i].texture || m.sad < out[i].texture->sad) {
        out[i].texture = m;
        out[i].yaw = yaw;
      }
    }
  }
  return out;
}

double ModelLocalizerCore::bestYawByTexture(const Candidate& c, double yaw, const FrameImage& image,
                                            int steps, double step,
                                            const TextureOptions& texture) const {
  double best = yaw, bestSad = std::numeric_limits<double>::infinity();
  for (int k = -steps; k <= steps; ++k) {
    const double y = yaw + k * step;
    const TextureMatch m = matchTexture(model_.segments, *image.image, image.camera,
                                        image.cameraHeight, c.x, c.y, y, texture);
    if (m.sad < bestSad) bestSad = m.sad, best = y;
  }
  return best;
}

double ModelLocalizerCore::searchYawByTexture(const Candidate& c, double yaw,
                                              const FrameImage& image) const {
  if (!(options_.yawSearch > 0) || !(options_.yawSearchStep > 0)) return yaw;
  TextureOptions coarse = options_.texture;
  coarse.pixelStride = std::max(coarse.pixelStride, options_.yawSearchStride);
  const int steps = static_cast<int>(std::floor(options_.yawSearch / options_.yawSearchStep));
  return bestYawByTexture(c, yaw, image, steps, options_.yawSearchStep, coarse);
}

std::size_t ModelLocalizerCore::choose(const std::vector<CandidateResult>& results,
                                       const TableRowSpec& row) const {
  std::vector<CandidateScore> g(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    g[i].candidate = results[i].candidate;
    g[i].geometrySad = results[i].geometry.sad;
    g[i].textureSad = results[i].texture ? results[i].texture->sad : std::nan("");
    g[i].candidateX = model_.candidates[results[i].candidate].x;
    g[i].candidateY = model_.candidates[results[i].candidate].y;
  }
  const auto kept = keptAfterGeometry(g, candidateSubset(results.size(), row.candidates), row.kept,
                                      options_.keptSeparation);
  return g[bestByTexture(g, kept)].candidate;
}

double ModelLocalizerCore::refineYaw(std::size_t candidate, double yaw, const FrameImage& image,
                                     int bins) const {
  if (!image.image || image.image->empty() || bins <= 0) return yaw;
  const double step = options_.geometry.binWidth() / 2;  // half-bin steps
  return bestYawByTexture(model_.candidates.at(candidate), yaw, image, 2 * bins, step,
                          options_.texture);
}

std::vector<CandidateScore> toScores(std::size_t frame, const Pose2& truth, const Model& model,
                                     const std::vector<CandidateResult>& results) {
  std::vector<CandidateScore> out;
  out.reserve(results.size());
  for (const CandidateResult& r : results) {
    const Candidate& c = model.candidates.at(r.candidate);
    CandidateScore s;
    s.frame = frame;
    s.trueX = truth.x;
    s.trueY = truth.y;
    s.trueYaw = truth.yaw;
    s.candidate = r.candidate;
    s.candidateX = c.x;
    s.candidateY = c.y;
    s.geometrySad = r.geometry.sad;
    s.orientation = r.yaw;
    s.textureSad = r.texture ? r.texture->sad : std::nan("");
    s.textureMappedPx = r.texture ? r.texture->mapped : 0;
    s.distanceToTruth = std::hypot(c.x - truth.x, c.y - truth.y);
    out.push_back(s);
  }
  return out;
}

}  // namespace strata::model_localizer
