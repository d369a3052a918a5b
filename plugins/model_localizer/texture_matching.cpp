#include "texture_matching.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace strata::model_localizer {

namespace {

struct ColumnHit {
  double rho;  ///< horizontal distance from the camera axis (m)
  double s;    ///< position along a -> b in [0, 1]
  const ModelSegment* seg;
};

/// Segments near the candidate (within maxDistance of (x, y)).
std::vector<const ModelSegment*> nearSegments(const std::vector<ModelSegment>& segments, double x,
                                              double y, double maxDistance) {
  std::vector<const ModelSegment*> out;
  for (const ModelSegment& s : segments) {
    const double ex = s.bx - s.ax, ey = s.by - s.ay;
    double t = ((x - s.ax) * ex + (y - s.ay) * ey) / (ex * ex + ey * ey);
    t = std::clamp(t, 0.0, 1.0);
    if (std::hypot(s.ax + t * ex - x, s.ay + t * ey - y) <= maxDistance) out.push_back(&s);
  }
  return out;
}

/// Lowest z_min and highest z_max of the segments.
std::pair<double, double> heightBand(const std::vector<const ModelSegment*>& segs) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const ModelSegment* s : segs) {
    lo = std::min(lo, s->zMin);
    hi = std::max(hi, s->zMax);
  }
  return {lo, hi};
}

/// Per panorama column, the segments whose azimuth span (seen from (x, y) with heading yaw)
/// covers it, so that a column's ray is only intersected with what can lie in it.
std::vector<std::vector<const ModelSegment*>> columnBuckets(
    const std::vector<const ModelSegment*>& segs, const CylindricalPanorama& camera, double x,
    double y, double yaw) {
  const int w = camera.width;
  std::vector<std::vector<const ModelSegment*>> buckets(static_cast<std::size_t>(w));
  for (const ModelSegment* s : segs) {
    // Robot-frame azimuths of the end points; the span is the shorter arc between them.
    const double a0 = std::atan2(s->ay - y, s->ax - x) - yaw;
    const double a1 = std::atan2(s->by - y, s->bx - x) - yaw;
    double span = std::remainder(a1 - a0, 2 * M_PI);
    // Column of an azimuth decreases with the azimuth (camera_models.h): u(a0) .. u(a0 + span).
    const double c0 = camera.column(a0), c1 = camera.column(a0 + span);
    double lo = std::min(c0, c1), hi = std::max(c0, c1);
    if (hi - lo > 0.5 * w) {  // wrapped across the seam u = 0 / W
      std::swap(lo, hi);
      hi += w;
    }
    for (int u = static_cast<int>(std::floor(lo)) - 1; u <= static_cast<int>(std::ceil(hi)) + 1;
         ++u)
      buckets[static_cast<std::size_t>(((u % w) + w) % w)].push_back(s);
  }
  return buckets;
}

/// Hits of the horizontal ray (x, y) + r (dx, dy) with the segments, nearest first.
void castColumn(const std::vector<const ModelSegment*>& segs, double x, double y, double dx,
                double dy, std::vector<ColumnHit>& hits) {
  hits.clear();
  for (const ModelSegment* s : segs) {
    const double ex = s->bx - s->ax, ey = s->by - s->ay;
    const double den = dx * ey - dy * ex;
    if (std::abs(den) < 1e-12) continue;
    const double qx = s->ax - x, qy = s->ay - y;
    const double r = (qx * ey - qy * ex) / den;
    const double u = (qx * dy - qy * dx) / den;
    if (r <= 1e-3 || u < 0 || u > 1) continue;
    hits.push_back({r, u, s});
  }
  std::sort(hits.begin(), hits.end(),
            [](const ColumnHit& a, const ColumnHit& b) { return a.rho < b.rho; });
}

/// The nearest quad seen at elevation tangent `tanEl` along the column, or nullptr.
const ColumnHit* surfaceAt(const std::vector<ColumnHit>& hits, double cameraHeight, double tanEl,
                           double bandMin, double bandMax, double& z) {
  for (const ColumnHit& h : hits) {
    const double zz = cameraHeight + h.rho * tanEl;
    // z moves away from the camera height with rho: once outside every segment's band along
    // this direction, no farther hit can contain it.
    if ((tanEl < 0 && zz < bandMin) || (tanEl > 0 && zz > bandMax)) return nullptr;
    if (zz >= h.seg->zMin && zz <= h.seg->zMax) {
      z = zz;
      return &h;
    }
  }
  return nullptr;
}

const std::uint8_t* texel(const ColumnHit& h, double z) {
  const ModelSegment& s = *h.seg;
  const int w = s.texture.width, ht = s.texture.height;
  const int col = std::clamp(static_cast<int>(h.s * (w - 1) + 0.5), 0, w - 1);
  const int row =
      std::clamp(static_cast<int>((s.zMax - z) / (s.zMax - s.zMin) * (ht - 1) + 0.5), 0, ht - 1);
  return s.texture.at(col, row);
}

}  // namespace

RgbImage reduceTexture(const RgbImage& t, int size) {
  if (t.empty() || size <= 0 || size >= t.width || t.width % size != 0 || t.height % size != 0)
    return t;
  const int fx = t.width / size, fy = t.height / size;
  RgbImage out;
  out.width = out.height = size;
  out.rgb.resize(3 * static_cast<std::size_t>(size) * static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c)
      for (int k = 0; k < 3; ++k) {
        int sum = 0;
        for (int y = 0; y < fy; ++y)
          for (int x = 0; x < fx; ++x) sum += t.at(c * fx + x, r * fy + y)[k];
        out.at(c, r)[k] = static_cast<std::uint8_t>((sum + fx * fy / 2) / (fx * fy));
      }
  return out;
}

TextureMatch matchTexture(const std::vector<ModelSegment>& segments, const RgbImage& image,
                          const CylindricalPanorama& camera, double cameraHeight, double x,
                          double y, double yaw, const TextureOptions& o) {
  TextureMatch m;
  m.sad = std::numeric_limits<double>::infinity();
  if (image.width != camera.width || image.height != camera.height) return m;
  const auto near = nearSegments(segments, x, y, o.maxDistance);
  const auto band = heightBand(near);
  const auto buckets = columnBuckets(near, camera, x, y, yaw);
  const int stride = std::max(1, o.pixelStride);
  const double f = camera.focal(), cy = camera.cy();
  std::vector<ColumnHit> hits;
  std::uint64_t sum = 0;
  for (int u = 0; u < camera.width; u += stride) {
    const double az = camera.azimuth(u) + yaw;
    castColumn(buckets[static_cast<std::size_t>(u)], x, y, std::cos(az), std::sin(az), hits);
    for (int v = 0; v < camera.height; v += stride) {
      ++m.compared;
      if (hits.empty()) continue;
      double z = 0;
      const ColumnHit* h = surfaceAt(hits, cameraHeight, (cy - v) / f, band.first, band.second, z);
      if (!h || h->seg->texture.empty()) continue;
      const std::uint8_t* t = texel(*h, z);
      const std::uint8_t* p = image.at(u, v);
      sum += static_cast<std::uint64_t>(std::abs(int(p[0]) - int(t[0])) +
                                        std::abs(int(p[1]) - int(t[1])) +
                                        std::abs(int(p[2]) - int(t[2])));
      ++m.mapped;
    }
  }
  m.sadSum = static_cast<double>(sum);
  if (m.compared > 0 && m.mapped >= 1 &&
      static_cast<double>(m.mapped) >= o.minMappedFraction * static_cast<double>(m.compared))
    m.sad = m.sadSum / (3.0 * static_cast<double>(m.mapped));
  return m;
}

RgbImage renderModelView(const std::vector<ModelSegment>& segments,
                         const CylindricalPanorama& camera, double cameraHeight, double x, double y,
                         double yaw, double maxDistance, RgbImage* mask) {
  RgbImage out;
  out.width = camera.width;
  out.height = camera.height;
  out.rgb.assign(3 * static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), 0);
  if (mask) *mask = out;
  const auto near = nearSegments(segments, x, y, maxDistance);
  const auto band = heightBand(near);
  const auto buckets = columnBuckets(near, camera, x, y, yaw);
  std::vector<ColumnHit> hits;
  for (int u = 0; u < camera.width; ++u) {
    const double az = camera.azimuth(u) + yaw;
    castColumn(buckets[static_cast<std::size_t>(u)], x, y, std::cos(az), std::sin(az), hits);
    for (int v = 0; v < camera.height; ++v) {
      double z = 0;
      const ColumnHit* h = surfaceAt(hits, cameraHeight, (camera.cy() - v) / camera.focal(),
                                     band.first, band.second, z);
      if (!h || h->seg->texture.empty()) continue;
      std::copy_n(texel(*h, z), 3, out.at(u, v));
      if (mask) std::fill_n(mask->at(u, v), 3, std::uint8_t{255});
    }
  }
  return out;
}

}  // namespace strata::model_localizer
