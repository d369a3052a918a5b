#include "geometry_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::model_localizer {

namespace {
constexpr double kTwoPi = 2.0 * M_PI;

int binOf(double azimuth, int bins) {
  double a = std::fmod(azimuth, kTwoPi);
  if (a < 0) a += kTwoPi;
  int b = static_cast<int>(a / kTwoPi * bins);
  return std::min(std::max(b, 0), bins - 1);
}

DistanceDistribution emptyDistribution(int bins, float fill, std::uint8_t observed) {
  DistanceDistribution d;
  d.bins = bins;
  d.value.assign(static_cast<std::size_t>(kLayers * bins), fill);
  d.observed.assign(static_cast<std::size_t>(kLayers * bins), observed);
  return d;
}
}  // namespace

int GeometryOptions::stereoLayer(double z) const {
  for (int l = 1; l <= 3; ++l)
    if (z >= layerBounds[l - 1] && z < layerBounds[l]) return l;
  return -1;
}

double GeometryOptions::binWidth() const { return kTwoPi / bins; }

std::size_t DistanceDistribution::observedCount() const {
  return static_cast<std::size_t>(std::count(observed.begin(), observed.end(), 1));
}

DistanceDistribution modelDistribution(const std::vector<ModelSegment>& segments, double x,
                                       double y, const GeometryOptions& o) {
  const float cap = static_cast<float>(o.maxDistance);
  DistanceDistribution d = emptyDistribution(o.bins, cap, 1);
  const double w = o.binWidth();
  for (const ModelSegment& s : segments) {
    if (s.layer < 0 || s.layer >= kLayers || !o.layerEnabled[s.layer]) continue;
    // Sec. VII: only segments within maxDistance of the candidate point.
    const double ex = s.bx - s.ax, ey = s.by - s.ay;
    const double len2 = ex * ex + ey * ey;
    double t = ((x - s.ax) * ex + (y - s.ay) * ey) / len2;
    t = std::clamp(t, 0.0, 1.0);
    if (std::hypot(s.ax + t * ex - x, s.ay + t * ey - y) > o.maxDistance) continue;
    // Bins whose centre ray can meet the segment: the angular span of its end points.
    const double a0 = std::atan2(s.ay - y, s.ax - x), a1 = std::atan2(s.by - y, s.bx - x);
    double span = a1 - a0;
    while (span > M_PI) span -= kTwoPi;
    while (span < -M_PI) span += kTwoPi;
    const double start = span >= 0 ? a0 : a1;
    const int first = static_cast<int>(std::floor(start / w - 0.5)) - 1;
    const int count = static_cast<int>(std::ceil(std::abs(span) / w)) + 3;
    for (int k = 0; k < count; ++k) {
      int j = (first + k) % o.bins;
      if (j < 0) j += o.bins;
      const double az = (j + 0.5) * w;
      const double dx = std::cos(az), dy = std::sin(az);
      // Ray (x, y) + r (dx, dy) against segment a + u e, u in [0, 1].
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double qx = s.ax - x, qy = s.ay - y;
      const double r = (qx * ey - qy * ex) / den;
      const double u = (qx * dy - qy * dx) / den;
      if (r <= 0 || u < 0 || u > 1) continue;
      float& v = d.at(s.layer, j);
      v = std::min(v, static_cast<float>(std::min(r, o.maxDistance)));
    }
  }
  return d;
}

DistanceDistribution localDistribution(const std::vector<LocalPoint>& points,
                                       const GeometryOptions& o) {
  const float cap = static_cast<float>(o.maxDistance);
  DistanceDistribution d = emptyDistribution(o.bins, cap, 0);
  std::vector<std::vector<float>> perBin(static_cast<std::size_t>(kLayers * o.bins));
  for (const LocalPoint& p : points) {
    if (p.layer >= kLayers || !o.layerEnabled[p.layer]) continue;
    const double rho = std::hypot(p.x, p.y);
    if (!(rho >= o.minPointRange)) continue;
    const int b = binOf(std::atan2(p.y, p.x), o.bins);
    perBin[static_cast<std::size_t>(p.layer * o.bins + b)].push_back(
        static_cast<float>(std::min(rho, o.maxDistance)));
  }
  for (std::size_t i = 0; i < perBin.size(); ++i) {
    auto& v = perBin[i];
    if (static_cast<int>(v.size()) < o.minPointsPerBin || v.empty()) continue;
    const std::size_t k = std::min(
        v.size() - 1, static_cast<std::size_t>(std::floor(o.binQuantile * (v.size() - 1) + 0.5)));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    d.value[i] = std::min(cap, v[k]);
    d.observed[i] = 1;
  }
  return d;
}

double sadAtShift(const DistanceDistribution& model, const DistanceDistribution& local, int shift,
                  double differenceCap) {
  const int n = local.bins;
  const float cap = differenceCap > 0 ? static_cast<float>(differenceCap)
                                      : std::numeric_limits<float>::infinity();
  double sad = 0;
  for (int l = 0; l < kLayers; ++l)
    for (int i = 0; i < n; ++i) {
      if (!local.observed[static_cast<std::size_t>(l * n + i)]) continue;
      sad += std::min(std::abs(model.at(l, (i + shift) % n) - local.at(l, i)), cap);
    }
  return sad;
}

GeometryMatch matchDistributions(const DistanceDistribution& model,
                                 const DistanceDistribution& local, int hypotheses, int separation,
                                 double differenceCap) {
  GeometryMatch best;
  const float cap = differenceCap > 0 ? static_cast<float>(differenceCap)
                                      : std::numeric_limits<float>::infinity();
  const int n = local.bins;
  if (model.bins != n || n <= 0) return best;
  best.comparedBins = local.observedCount();
  // Model values repeated twice so that bin i + shift needs no modulo. The loop over shifts is
  // innermost: contiguous and free of a cross-lane reduction, so the compiler vectorises it.
  std::vector<float> m2(static_cast<std::size_t>(2 * n)), sads(static_cast<std::size_t>(n), 0.0f);
  for (int l = 0; l < kLayers; ++l) {
    for (int i = 0; i < n; ++i)
      m2[static_cast<std::size_t>(i)] = m2[static_cast<std::size_t>(i + n)] = model.at(l, i);
    for (int i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(l * n + i);
      if (!local.observed[k]) continue;
      const float lv = local.value[k];
      const float* m = &m2[static_cast<std::size_t>(i)];
      float* out = sads.data();
      for (int s = 0; s < n; ++s) out[s] += std::min(std::abs(m[s] - lv), cap);
    }
  }
  best.sad = std::numeric_limits<double>::infinity();
  std::vector<char> excluded(static_cast<std::size_t>(n), 0);
  for (int h = 0; h < std::max(1, hypotheses); ++h) {
    int arg = -1;
    for (int s = 0; s < n; ++s)
      if (!excluded[static_cast<std::size_t>(s)] &&
          (arg < 0 || sads[static_cast<std::size_t>(s)] < sads[static_cast<std::size_t>(arg)]))
        arg = s;
    if (arg < 0) break;
    best.alternatives.emplace_back(arg, sads[static_cast<std::size_t>(arg)]);
    for (int d = -separation + 1; d < separation; ++d)
      excluded[static_cast<std::size_t>(((arg + d) % n + n) % n)] = 1;
  }
  best.shift = best.alternatives.front().first;
  best.sad = best.alternatives.front().second;
  best.yaw = best.shift * (2.0 * M_PI / n);
  return best;
}

}  // namespace strata::model_localizer
