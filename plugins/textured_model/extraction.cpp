#include "extraction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

namespace strata::textured_model {

namespace {

/// Ray parameter t where C + t d meets the vertical quad of `s` (any t > tMin), or -1.
/// `d` need not be of unit length; the 2D solve is C.xy + t d.xy = a + q (b - a), q in [0, 1].
inline double hitSegment(const Segment& s, double cx, double cy, double cz, double dx, double dy,
                         double dz, double tMin) {
  const double ex = s.bx - s.ax, ey = s.by - s.ay;
  const double denom = dx * ey - dy * ex;
  if (std::abs(denom) < 1e-15) return -1;  // ray parallel to the segment's plane
  const double wx = s.ax - cx, wy = s.ay - cy;
  const double t = (wx * ey - wy * ex) / denom;
  if (!(t > tMin)) return -1;
  const double q = (wx * dy - wy * dx) / denom;
  if (q < 0 || q > 1) return -1;
  const double z = cz + t * dz;
  if (z < s.zMin || z > s.zMax) return -1;
  return t;
}

}  // namespace

std::vector<int> segmentIdBuffer(const View& view, const std::vector<Segment>& segments) {
  const int w = view.camera.width, h = view.camera.height;
  std::vector<int> ids(static_cast<std::size_t>(w) * h, -1);
  const auto& R = view.cameraPose.getRotationMatrix();
  const double cx = view.cameraPose.x(), cy = view.cameraPose.y(), cz = view.cameraPose.z();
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

std::vector<long long> mappedAreas(const View& view, const std::vector<Segment>& segments) {
  std::vector<long long> areas(segments.size(), 0);
  for (int id : segmentIdBuffer(view, segments))
    if (id >= 0) ++areas[static_cast<std::size_t>(id)];
  return areas;
}

bool texelVisible(const View& view, const std::vector<Segment>& segments, int self,
                  const mrpt::math::TPoint3D& p, double& u, double& v) {
  mrpt::math::TPoint3D local;
  view.cameraPose.inverseComposePoint(p, local);
  const auto px = view.camera.pointToPixel(local);
  if (!px || !view.camera.inside(px->first, px->second)) return false;
  u = px->first, v = px->second;
  const double cx = view.cameraPose.x(), cy = view.cameraPose.y(), cz = view.cameraPose.z();
  const double dx = p.x - cx, dy = p.y - cy, dz = p.z - cz;
  // Occluders strictly between the camera and p; the 1e-4 margin keeps a neighbour that
  // shares p's edge (segments meeting at a corner) from hiding it.
  for (std::size_t k = 0; k < segments.size(); ++k) {
    if (static_cast<int>(k) == self) continue;
    const double t = hitSegment(segments[k], cx, cy, cz, dx, dy, dz, 1e-9);
    if (t > 0 && t < 1 - 1e-4) return false;
  }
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

ExtractionResult extractTextures(const std::vector<Segment>& segments,
                                 const std::vector<View>& views, const ExtractionOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  ExtractionResult r;
  r.segments.resize(segments.size());
  r.areas.reserve(views.size());
  for (const auto& view : views) r.areas.push_back(mappedAreas(view, segments));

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
    for (int row = 0; row < n; ++row)
      for (int col = 0; col < n; ++col) {
        const auto p = texelPoint(segments[s], col, row, n);
        for (std::size_t k = 0; k < order.size(); ++k) {
          const View& view = views[static_cast<std::size_t>(order[k])];
          double u, v;
          if (!texelVisible(view, segments, static_cast<int>(s), p, u, v)) continue;
          out.texture.at<cv::Vec3b>(row, col) = samplePanorama(view.image, u, v);
          ++seen;
          if (k == 0) ++primary;
          break;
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
