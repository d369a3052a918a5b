#include "extraction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

namespace strata::textured_model {

namespace {

/// Floor-plan solve: the ray parameter t > tMin where C.xy + t d.xy meets the segment
/// a + q (b - a), q in [0, 1], or -1 (parallel, behind, or beside the segment). `d` need not
/// be of unit length.
inline double planHit(const Segment& s, double cx, double cy, double dx, double dy, double tMin) {
  const double ex = s.bx - s.ax, ey = s.by - s.ay;
  const double denom = dx * ey - dy * ex;
  if (std::abs(denom) < 1e-15) return -1;  // ray parallel to the segment's plane
  const double wx = s.ax - cx, wy = s.ay - cy;
  const double t = (wx * ey - wy * ex) / denom;
  if (!(t > tMin)) return -1;
  const double q = (wx * dy - wy * dx) / denom;
  if (q < 0 || q > 1) return -1;
  return t;
}

/// Ray parameter t where C + t d meets the vertical quad of `s` (any t > tMin), or -1.
inline double hitSegment(const Segment& s, double cx, double cy, double cz, double dx, double dy,
                         double dz, double tMin) {
  const double t = planHit(s, cx, cy, dx, dy, tMin);
  if (t < 0) return -1;
  const double z = cz + t * dz;
  if (z < s.zMin || z > s.zMax) return -1;
  return t;
}

}  // namespace

namespace {

/// Whether the camera's z axis is the world's (no pitch or roll): then every column of a
/// cylindrical panorama is one vertical half-plane, and the floor-plan solve is per column.
bool upright(const View& view) {
  const auto& R = view.cameraPose.getRotationMatrix();
  return std::abs(R(2, 0)) < 1e-9 && std::abs(R(2, 1)) < 1e-9 && R(2, 2) > 0;
}

}  // namespace

std::vector<int> segmentIdBuffer(const View& view, const std::vector<Segment>& segments) {
  const int w = view.camera.width, h = view.camera.height;
  std::vector<int> ids(static_cast<std::size_t>(w) * h, -1);
  const auto& R = view.cameraPose.getRotationMatrix();
  const double cx = view.cameraPose.x(), cy = view.cameraPose.y(), cz = view.cameraPose.z();
  if (upright(view)) {
    // Per column: the segments its vertical half-plane meets, nearest first; per row the
    // first of them whose height band holds the ray at that distance (same result as the
    // per-pixel solve below).
    const double f = view.camera.focal(), c0 = view.camera.cy();
    std::vector<std::pair<double, int>> hits;
    for (int u = 0; u < w; ++u) {
      const double az = view.camera.azimuth(u);
      const double lx = std::cos(az), ly = std::sin(az);
      const double dx = R(0, 0) * lx + R(0, 1) * ly, dy = R(1, 0) * lx + R(1, 1) * ly;
      hits.clear();
      for (std::size_t k = 0; k < segments.size(); ++k) {
        const double rho = planHit(segments[k], cx, cy, dx, dy, 1e-9);
        if (rho > 0) hits.emplace_back(rho, static_cast<int>(k));
      }
      if (hits.empty()) continue;
      std::sort(hits.begin(), hits.end());
      for (int v = 0; v < h; ++v) {
        const double slope = (c0 - v) / f;  // tan(elevation) of the row
        for (const auto& [rho, k] : hits) {
          const double z = cz + rho * slope;
          const Segment& s = segments[static_cast<std::size_t>(k)];
          if (z >= s.zMin && z <= s.zMax) {
            ids[static_cast<std::size_t>(v) * w + u] = k;
            break;
          }
        }
      }
    }
    return ids;
  }
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const auto r = view.camera.pixelToRay(u, v);
      const double dx = R(0, 0) * r.x + R(0, 1) * r.y + R(0, 2) * r.z;
      const double dy = R(1, 0) * r.x + R(1, 1) * r.y + R(1, 2) * r.z;
      const double dz = R(2, 0) * r.x + R(2, 1) * r.y + R(2, 2) * r.z;
      double best = 1e300;
      int id = -1;
      for (std::size_t k = 0; k < segments.size(); ++k) {
        const double t = hitSegment(segments[k], cx, cy, cz, dx, dy, dz, 1e-9);
        if (t > 0 && t < best) best = t, id = static_cast<int>(k);
      }
      ids[static_cast<std::size_t>(v) * w + u] = id;
    }
  return ids;
}

namespace {

double orient(double px, double py, double qx, double qy, double rx, double ry) {
  return (qx - px) * (ry - py) - (qy - py) * (rx - px);
}

/// Conservative 2D test: may the segment p1-p2 meet the closed triangle (t0, t1, t2)? Near
/// degenerate configurations answer yes (the exact test per texel follows).
bool mayMeetTriangle(double p1x, double p1y, double p2x, double p2y, const double (&t)[6]) {
  const double eps = 1e-9;
  auto inside = [&](double x, double y) {
    const double d0 = orient(t[0], t[1], t[2], t[3], x, y);
    const double d1 = orient(t[2], t[3], t[4], t[5], x, y);
    const double d2 = orient(t[4], t[5], t[0], t[1], x, y);
    return (d0 >= -eps && d1 >= -eps && d2 >= -eps) || (d0 <= eps && d1 <= eps && d2 <= eps);
  };
  if (inside(p1x, p1y) || inside(p2x, p2y)) return true;
  for (int e = 0; e < 3; ++e) {
    const double ax = t[2 * e], ay = t[2 * e + 1];
    const double bx = t[(2 * e + 2) % 6], by = t[(2 * e + 3) % 6];
    const double d1 = orient(ax, ay, bx, by, p1x, p1y), d2 = orient(ax, ay, bx, by, p2x, p2y);
    const double d3 = orient(p1x, p1y, p2x, p2y, ax, ay), d4 = orient(p1x, p1y, p2x, p2y, bx, by);
    if (d1 * d2 <= eps && d3 * d4 <= eps) return true;
  }
  return false;
}

}  // namespace

std::vector<int> occludersOf(const View& view, const std::vector<Segment>& segments, int self) {
  const Segment& s = segments[static_cast<std::size_t>(self)];
  const double tri[6] = {view.cameraPose.x(), view.cameraPose.y(), s.ax, s.ay, s.bx, s.by};
  std::vector<int> out;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    if (static_cast<int>(k) == self) continue;
    const Segment& o = segments[k];
    if (mayMeetTriangle(o.ax, o.ay, o.bx, o.by, tri)) out.push_back(static_cast<int>(k));
  }
  return out;
}

std::vector<long long> mappedAreas(const View& view, const std::vector<Segment>& segments) {
  std::vector<long long> areas(segments.size(), 0);
  for (int id : segmentIdBuffer(view, segments))
    if (id >= 0) ++areas[static_cast<std::size_t>(id)];
  return areas;
}

bool texelVisible(const View& view, const std::vector<Segment>& segments, int self,
                  const mrpt::math::TPoint3D& p, double& u, double& v,
                  const std::vector<int>* occluders) {
  mrpt::math::TPoint3D local;
  view.cameraPose.inverseComposePoint(p, local);
  const auto px = view.camera.pointToPixel(local);
  if (!px || !view.camera.inside(px->first, px->second)) return false;
  u = px->first, v = px->second;
  const double cx = view.cameraPose.x(), cy = view.cameraPose.y(), cz = view.cameraPose.z();
  const double dx = p.x - cx, dy = p.y - cy, dz = p.z - cz;
  // Occluders strictly between the camera and p; the 1e-4 margin keeps a neighbour that
  // shares p's edge (segments meeting at a corner) from hiding it.
  auto hides = [&](std::size_t k) {
    const double t = hitSegment(segments[k], cx, cy, cz, dx, dy, dz, 1e-9);
    return t > 0 && t < 1 - 1e-4;
  };
  if (occluders) {
    for (int k : *occluders)
      if (hides(static_cast<std::size_t>(k))) return false;
    return true;
  }
  for (std::size_t k = 0; k < segments.size(); ++k)
    if (static_cast<int>(k) != self && hides(k)) return false;
  return true;
}

cv::Vec3b samplePanorama(const cv::Mat& image, double u, double v) {
  const int w = image.cols, h = image.rows;
  const double fu = std::floor(u), fv = std::floor(v);
  const double au = u - fu, av = v - fv;
  int u0 = static_cast<int>(fu) % w;
  if (u0 < 0) u0 += w;
  const int u1 = (u0 + 1) % w;
  const int v0 = std::clamp(static_cast<int>(fv), 0, h - 1);
  const int v1 = std::clamp(static_cast<int>(fv) + 1, 0, h - 1);
  const auto& p00 = image.at<cv::Vec3b>(v0, u0);
  const auto& p01 = image.at<cv::Vec3b>(v0, u1);
  const auto& p10 = image.at<cv::Vec3b>(v1, u0);
  const auto& p11 = image.at<cv::Vec3b>(v1, u1);
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) {
    const double top = (1 - au) * p00[c] + au * p01[c];
    const double bottom = (1 - au) * p10[c] + au * p11[c];
    out[c] = static_cast<unsigned char>(std::clamp((1 - av) * top + av * bottom + 0.5, 0.0, 255.0));
  }
  return out;
}

mrpt::math::TPoint3D texelPoint(const Segment& s, int col, int row, int n) {
  const double a = n > 1 ? static_cast<double>(col) / (n - 1) : 0.5;
  const double b = n > 1 ? static_cast<double>(row) / (n - 1) : 0.5;
  return {s.ax + a * (s.bx - s.ax), s.ay + a * (s.by - s.ay), s.zMax - b * (s.zMax - s.zMin)};
}

namespace {

/// One texture column (the texels at fixed x, y of a segment) seen from an upright camera:
/// every texel of it lies in one image column, its image row is linear in z, and the floor-plan
/// ray from the camera centre towards it meets each occluder at the same parameter t. This is
/// texelVisible() solved once per column instead of once per texel (same formulas).
struct ColumnVisibility {
  bool seen = false;  ///< the column is inside the image horizontally and off the camera axis
  double u = 0, vTop = 0, vPerMetre = 0, zTop = 0, cz = 0;
  struct Hit {
    double t, zMin, zMax;
  };
  std::vector<Hit> hits;  ///< occluders strictly between the camera and the column

  bool visible(double z, int height, double& uOut, double& vOut) const {
    if (!seen) return false;
    const double v = vTop + vPerMetre * (zTop - z);
    if (!(v >= -0.5 && v < height - 0.5)) return false;
    for (const Hit& h : hits) {
      const double zz = cz + h.t * (z - cz);
      if (zz >= h.zMin && zz <= h.zMax) return false;
    }
    uOut = u, vOut = v;
    return true;
  }
};

ColumnVisibility columnVisibility(const View& view, const std::vector<Segment>& segments,
                                  const std::vector<int>& occluders, double x, double y,
                                  double zTop) {
  ColumnVisibility c;
  mrpt::math::TPoint3D local;
  view.cameraPose.inverseComposePoint({x, y, zTop}, local);
  const double rho = std::hypot(local.x, local.y);
  if (rho < 1e-9) return c;
  const double f = view.camera.focal();
  c.seen = true;
  c.u = view.camera.column(std::atan2(local.y, local.x));
  c.vTop = view.camera.cy() - f * local.z / rho;
  c.vPerMetre = f / rho;
  c.zTop = zTop;
  const double cx = view.cameraPose.x(), cy = view.cameraPose.y();
  c.cz = view.cameraPose.z();
  const double dx = x - cx, dy = y - cy;
  for (int k : occluders) {
    const Segment& s = segments[static_cast<std::size_t>(k)];
    const double t = planHit(s, cx, cy, dx, dy, 1e-9);
    if (t > 0 && t < 1 - 1e-4) c.hits.push_back({t, s.zMin, s.zMax});  // texelVisible()'s margins
  }
  return c;
}

}  // namespace

ExtractionResult extractTextures(const std::vector<Segment>& segments,
                                 const std::vector<View>& views, const ExtractionOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  ExtractionResult r;
  r.segments.resize(segments.size());
  r.areas.reserve(views.size());
  for (const auto& view : views) r.areas.push_back(mappedAreas(view, segments));
  std::vector<bool> isUpright;
  for (const auto& view : views) isUpright.push_back(upright(view));

  const int n = o.textureSize;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    // Sec. V: "we select the robot position which maximizes the area of the mapped region".
    std::vector<int> order;
    for (std::size_t v = 0; v < views.size(); ++v)
      if (r.areas[v][s] > 0) order.push_back(static_cast<int>(v));
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return r.areas[a][s] > r.areas[b][s]; });
    SegmentTexture& out = r.segments[s];
    if (order.empty() || r.areas[order[0]][s] < o.minMappedArea) continue;
    out.view = order[0];
    out.mappedArea = r.areas[order[0]][s];
    if (!o.fillFromOtherViews) order.resize(1);
    out.texture = cv::Mat(n, n, CV_8UC3, cv::Scalar(o.unseen[0], o.unseen[1], o.unseen[2]));
    long long seen = 0, primary = 0;
    // Occluder candidates per view, computed when a texel first needs that view; for upright
    // cameras the visibility of a whole texture column at once (ColumnVisibility).
    std::vector<std::vector<int>> occluders(order.size());
    std::vector<bool> ready(order.size(), false);
    std::vector<ColumnVisibility> column(order.size());
    std::vector<bool> columnReady(order.size(), false);
    for (int col = 0; col < n; ++col) {
      std::fill(columnReady.begin(), columnReady.end(), false);
      for (int row = 0; row < n; ++row) {
        const auto p = texelPoint(segments[s], col, row, n);
        for (std::size_t k = 0; k < order.size(); ++k) {
          const View& view = views[static_cast<std::size_t>(order[k])];
          if (!ready[k]) occluders[k] = occludersOf(view, segments, static_cast<int>(s));
          ready[k] = true;
          double u, v;
          if (isUpright[static_cast<std::size_t>(order[k])]) {
            if (!columnReady[k]) {
              const auto top = texelPoint(segments[s], col, 0, n);
              column[k] = columnVisibility(view, segments, occluders[k], top.x, top.y, top.z);
              columnReady[k] = true;
            }
            if (!column[k].visible(p.z, view.camera.height, u, v)) continue;
          } else if (!texelVisible(view, segments, static_cast<int>(s), p, u, v, &occluders[k])) {
            continue;
          }
          out.texture.at<cv::Vec3b>(row, col) = samplePanorama(view.image, u, v);
          ++seen;
          if (k == 0) ++primary;
          break;
        }
      }
    }
    const double total = static_cast<double>(n) * n;
    out.coverage = seen / total;
    out.primaryCoverage = primary / total;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace strata::textured_model
