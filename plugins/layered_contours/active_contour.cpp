#include "active_contour.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace strata::layered_contours {

namespace {

double norm(const cv::Point2d& v) { return std::hypot(v.x, v.y); }

double pointSegment(const cv::Point2d& p, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d ab = b - a;
  const double len2 = ab.dot(ab);
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::max(0.0, std::min(1.0, t));
  return norm(p - (a + t * ab));
}

}  // namespace

double internalEnergy(const cv::Point2d& c, const cv::Point2d* prev, const cv::Point2d* next,
                      double k) {
  double e = 0;
  // Eq. 4: ||v_c - v_p|| + ||v_c - v_n||.
  if (prev) e += norm(c - *prev);
  if (next) e += norm(c - *next);
  // Eq. 5: ||(v_n - v_c) - (v_c - v_p)||, defined only with both neighbours.
  if (prev && next) e += norm((*next - c) - (c - *prev));
  // Eq. 6: | ||v_n - v_c|| - k | + | ||v_c - v_p|| - k |.
  if (next) e += std::abs(norm(*next - c) - k);
  if (prev) e += std::abs(norm(c - *prev) - k);
  return e;
}

double betweenEnergy(double d1, double range, double scale) {
  // Eq. 8: -100 / (D_1 + 1) for 0 <= D_1 < 10, else 0.
  if (d1 >= 0 && d1 < range) return -scale / (d1 + 1);
  return 0;
}

double distanceToChains(const cv::Point2d& p, const Chains& chains) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& ch : chains) {
    if (ch.size() == 1) best = std::min(best, norm(p - cv::Point2d(ch[0])));
    for (std::size_t i = 1; i < ch.size(); ++i)
      best = std::min(best, pointSegment(p, ch[i - 1], ch[i]));
  }
  return best;
}

ActiveContours::ActiveContours(const LayerMaps& maps, const AcmOptions& options)
    : maps_(maps), options_(options) {}

void ActiveContours::setAll(const Chains& chains) {
  for (auto& l : layers_) l = chains;
}

double ActiveContours::energy(int layer, std::size_t chain, std::size_t index, const cv::Point& at,
                              const Weights& w, EnergyTerms* terms) const {
  const Raster& r = maps_.raster;
  if (!r.inside(at.x, at.y)) return std::numeric_limits<double>::infinity();
  const auto& ch = layers_[layer][chain];
  const cv::Point2d c(at);
  cv::Point2d prev, next;
  if (index > 0) prev = ch[index - 1];
  if (index + 1 < ch.size()) next = ch[index + 1];
  EnergyTerms t;
  t.internal = internalEnergy(c, index > 0 ? &prev : nullptr,
                              index + 1 < ch.size() ? &next : nullptr, options_.k);
  t.external = maps_.external[layer].at<float>(at.y, at.x);  // eq. 7 (already -G * I_obs)
  if (w.gamma != 0) {
    for (int nb : {layer - 1, layer + 1})
      if (nb >= 0 && nb < kLayers)
        t.between += betweenEnergy(distanceToChains(c, layers_[nb]) / options_.betweenUnit,
                                   options_.betweenRange, options_.betweenScale);
  }
  t.free = maps_.freeDistance[layer].at<float>(at.y, at.x);  // eq. 9: D_2 inside free space
  if (terms) *terms = t;
  // Eq. 3.
  return w.alpha * t.internal + w.beta * t.external + w.gamma * t.between + w.epsilon * t.free;
}

double ActiveContours::totalEnergy(const Weights& w) const {
  double e = 0;
  for (int l = 0; l < kLayers; ++l)
    for (std::size_t c = 0; c < layers_[l].size(); ++c)
      for (std::size_t i = 0; i < layers_[l][c].size(); ++i)
        e += energy(l, c, i, layers_[l][c][i], w);
  return e;
}

std::size_t ActiveContours::round(const Weights& w) {
  static const cv::Point kNeighbours[8] = {{1, 0},  {1, 1},   {0, 1},  {-1, 1},
                                           {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  std::size_t moved = 0;
  for (int l = kLayers - 1; l >= 0; --l) {  // for i = 3 to 0
    auto& chains = layers_[l];
    for (std::size_t c = 0; c < chains.size(); ++c)
      for (std::size_t i = 0; i < chains[c].size(); ++i) {
        const cv::Point here = chains[c][i];
        double best = energy(l, c, i, here, w);
        cv::Point to = here;
        for (const auto& d : kNeighbours) {
          const double e = energy(l, c, i, here + d, w);
          if (e < best - 1e-9) {
            best = e;
            to = here + d;
          }
        }
        if (to != here) {
          chains[c][i] = to;
          ++moved;
        }
      }
  }
  return moved;
}

std::uint64_t ActiveContours::stateHash() const {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over every coordinate
  auto mix = [&](std::int64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= static_cast<std::uint64_t>(v >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (const auto& layer : layers_)
    for (const auto& ch : layer)
      for (const auto& p : ch) {
        mix(p.x);
        mix(p.y);
      }
  return h;
}

std::size_t ActiveContours::apply(const Weights& w, ApplyOutcome* outcome) {
  ApplyOutcome out;
  std::unordered_set<std::uint64_t> seen{stateHash()};
  while (out.rounds < options_.maxRounds) {
    const std::size_t m = round(w);
    ++out.rounds;
    out.moves += m;
    if (m == 0) {  // no point has moved in this round
      out.converged = true;
      break;
    }
    // Greedy moves can cycle (a point's move changes its neighbours' energies): a configuration
    // seen before repeats forever, so stop there.
    if (!seen.insert(stateHash()).second) {
      out.cycled = true;
      break;
    }
  }
  if (outcome) *outcome = out;
  return out.rounds;
}

AcmStats ActiveContours::refine() {
  const auto t0 = std::chrono::steady_clock::now();
  AcmStats s;
  for (int phase = 0; phase < 2; ++phase) {
    ApplyOutcome out;
    apply(phase == 0 ? options_.first : options_.second, &out);
    s.rounds[phase] = out.rounds;
    s.moves[phase] = out.moves;
    s.converged[phase] = out.converged;
    s.cycled[phase] = out.cycled;
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace strata::layered_contours
