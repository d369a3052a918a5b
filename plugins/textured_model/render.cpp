#include "render.h"

#include <strata/errors.h>

#include <mrpt/img/CImage.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/opengl/CSetOfTexturedTriangles.h>
#include <mrpt/serialization/CArchive.h>

#include <algorithm>
#include <cmath>

namespace strata::textured_model {

namespace {

using mrpt::math::TPoint3D;
using mrpt::math::TVector3D;

double dot(const TVector3D& a, const TVector3D& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
TVector3D cross(const TVector3D& a, const TVector3D& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Bilinear sample at continuous pixel coordinates (x, y), pixel centres at integers; `wrap`
/// repeats the image, else coordinates are clamped.
cv::Vec3b sample(const cv::Mat& img, double x, double y, bool wrap) {
  const int w = img.cols, h = img.rows;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  auto idx = [&](int i, int n) {
    if (wrap) {
      i %= n;
      return i < 0 ? i + n : i;
    }
    return std::clamp(i, 0, n - 1);
  };
  const int x0 = idx(static_cast<int>(fx), w), x1 = idx(static_cast<int>(fx) + 1, w);
  const int y0 = idx(static_cast<int>(fy), h), y1 = idx(static_cast<int>(fy) + 1, h);
  const auto &p00 = img.at<cv::Vec3b>(y0, x0), &p01 = img.at<cv::Vec3b>(y0, x1);
  const auto &p10 = img.at<cv::Vec3b>(y1, x0), &p11 = img.at<cv::Vec3b>(y1, x1);
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<unsigned char>(std::clamp(
        (1 - ay) * ((1 - ax) * p00[c] + ax * p01[c]) + ay * ((1 - ax) * p10[c] + ax * p11[c]) + 0.5,
        0.0, 255.0));
  return out;
}

struct PreparedQuad {
  const TexturedQuad* q;
  TVector3D n;
  double l1sq, l2sq;
};

mrpt::img::CImage toCImage(const cv::Mat& bgr) {
  return mrpt::img::CImage(bgr, mrpt::img::DEEP_COPY);
}

}  // namespace

std::vector<TexturedQuad> modelQuads(const Model& m, const cv::Mat& untextured) {
  std::vector<TexturedQuad> quads;
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    const Segment& s = m.segments[i].segment;
    TexturedQuad q;
    q.origin = {s.ax, s.ay, s.zMax};  // texture row 0 / column 0 (the contract)
    q.e1 = {s.bx - s.ax, s.by - s.ay, 0};
    q.e2 = {0, 0, s.zMin - s.zMax};
    q.texture = i < m.textures.size() && !m.textures[i].empty() ? &m.textures[i] : &untextured;
    quads.push_back(q);
  }
  for (const Surface* f : {&m.floor, &m.ceiling}) {
    if (f->texture.empty()) continue;
    TexturedQuad q;
    q.origin = {f->xMin, f->yMin, f->z};
    q.e1 = {f->xMax - f->xMin, 0, 0};
    q.e2 = {0, f->yMax - f->yMin, 0};
    q.texture = &f->texture;
    q.tiled = true;
    q.tile = f->tile;
    quads.push_back(q);
  }
  return quads;
}

Rendering renderQuads(const std::vector<TexturedQuad>& quads, const RenderCamera& cam) {
  Rendering r;
  r.image = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 0, 0));
  r.covered = cv::Mat(cam.height, cam.width, CV_8U, cv::Scalar(0));
  std::vector<PreparedQuad> prepared;
  for (const auto& q : quads) {
    if (!q.texture || q.texture->empty()) continue;
    prepared.push_back({&q, cross(q.e1, q.e2), dot(q.e1, q.e1), dot(q.e2, q.e2)});
  }
  CylindricalPanorama pano;
  pano.width = cam.width, pano.height = cam.height, pano.vfovDeg = cam.vfovDeg;
  const double f = 0.5 * cam.width / std::tan(0.5 * cam.hfovDeg * M_PI / 180.0);
  const double cx = 0.5 * (cam.width - 1), cy = 0.5 * (cam.height - 1);
  const auto& R = cam.pose.getRotationMatrix();
  const TPoint3D c(cam.pose.x(), cam.pose.y(), cam.pose.z());
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      TVector3D l;
      if (cam.kind == RenderCamera::Kind::Pinhole) {
        l = {f, cx - u, cy - v};
      } else {
        const auto ray = pano.pixelToRay(u, v);
        l = {ray.x, ray.y, ray.z};
      }
      const TVector3D d{R(0, 0) * l.x + R(0, 1) * l.y + R(0, 2) * l.z,
                        R(1, 0) * l.x + R(1, 1) * l.y + R(1, 2) * l.z,
                        R(2, 0) * l.x + R(2, 1) * l.y + R(2, 2) * l.z};
      double best = 1e300;
      const PreparedQuad* hit = nullptr;
      double ha = 0, hb = 0;
      for (const auto& pq : prepared) {
        const double dn = dot(d, pq.n);
        if (std::abs(dn) < 1e-15) continue;
        const TVector3D w{pq.q->origin.x - c.x, pq.q->origin.y - c.y, pq.q->origin.z - c.z};
        const double t = dot(w, pq.n) / dn;
        if (!(t > 1e-9) || t >= best) continue;
        const TVector3D rel{c.x + t * d.x - pq.q->origin.x, c.y + t * d.y - pq.q->origin.y,
                            c.z + t * d.z - pq.q->origin.z};
        const double a = dot(rel, pq.q->e1) / pq.l1sq, b = dot(rel, pq.q->e2) / pq.l2sq;
        if (a < 0 || a > 1 || b < 0 || b > 1) continue;
        best = t, hit = &pq, ha = a, hb = b;
      }
      if (!hit) continue;
      const cv::Mat& tex = *hit->q->texture;
      cv::Vec3b colour;
      if (hit->q->tiled) {
        const double su = ha * std::sqrt(hit->l1sq) / hit->q->tile;
        const double sv = hb * std::sqrt(hit->l2sq) / hit->q->tile;
        colour = sample(tex, (su - std::floor(su)) * tex.cols - 0.5,
                        (1 - (sv - std::floor(sv))) * tex.rows - 0.5, true);
      } else {
        colour = sample(tex, ha * (tex.cols - 1), hb * (tex.rows - 1), false);
      }
      r.image.at<cv::Vec3b>(v, u) = colour;
      r.covered.at<unsigned char>(v, u) = 255;
    }
  return r;
}

mrpt::opengl::COpenGLScene::Ptr buildScene(const Model& m, const cv::Mat& untextured) {
  using mrpt::opengl::CSetOfTexturedTriangles;
  using TTriangle = CSetOfTexturedTriangles::TTriangle;
  auto scene = mrpt::opengl::COpenGLScene::Create();
  auto vertex = [](TTriangle& t, int k, const TPoint3D& p, float u, float v) {
    auto& vx = t.vertices[k];
    vx.xyzrgba.pt = mrpt::math::TPoint3Df(static_cast<float>(p.x), static_cast<float>(p.y),
                                          static_cast<float>(p.z));
    vx.xyzrgba.r = vx.xyzrgba.g = vx.xyzrgba.b = vx.xyzrgba.a = 255;
    vx.uv = mrpt::math::TVector2Df(u, v);
  };
  // Rectangle p00 (uv u0,v0) .. p11, two triangles.
  auto addRect = [&](CSetOfTexturedTriangles& obj, const TPoint3D& o, const TVector3D& e1,
                     const TVector3D& e2, float u0, float v0, float u1, float v1) {
    const TPoint3D p10(o.x + e1.x, o.y + e1.y, o.z + e1.z);
    const TPoint3D p01(o.x + e2.x, o.y + e2.y, o.z + e2.z);
    const TPoint3D p11(p10.x + e2.x, p10.y + e2.y, p10.z + e2.z);
    TTriangle a, b;
    vertex(a, 0, o, u0, v0), vertex(a, 1, p10, u1, v0), vertex(a, 2, p11, u1, v1);
    vertex(b, 0, o, u0, v0), vertex(b, 1, p11, u1, v1), vertex(b, 2, p01, u0, v1);
    a.computeNormals(), b.computeNormals();
    obj.insertTriangle(a), obj.insertTriangle(b);
  };
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    const SegmentRecord& r = m.segments[i];
    const Segment& s = r.segment;
    auto obj = CSetOfTexturedTriangles::Create();
    obj->setName("layer" + std::to_string(s.layer) + "_seg" + std::to_string(r.index));
    const cv::Mat& tex =
        i < m.textures.size() && !m.textures[i].empty() ? m.textures[i] : untextured;
    obj->assignImage(toCImage(tex));
    addRect(*obj, {s.ax, s.ay, s.zMax}, {s.bx - s.ax, s.by - s.ay, 0}, {0, 0, s.zMin - s.zMax}, 0,
            0, 1, 1);
    scene->insert(obj);
  }
  for (const Surface* f : {&m.floor, &m.ceiling}) {
    if (f->texture.empty()) continue;
    auto obj = CSetOfTexturedTriangles::Create();
    obj->setName(f == &m.floor ? "floor" : "ceiling");
    obj->assignImage(toCImage(f->texture));
    // Whole tiles of `tile` metres (at most 100 x 100; partial tiles at the far edges).
    const double tile = std::max(f->tile, std::max(f->xMax - f->xMin, f->yMax - f->yMin) / 100);
    for (double x = f->xMin; x < f->xMax - 1e-9; x += tile)
      for (double y = f->yMin; y < f->yMax - 1e-9; y += tile) {
        const double wx = std::min(tile, f->xMax - x), wy = std::min(tile, f->yMax - y);
        // Image row 0 at the tile's north edge (v grows southwards from there).
        addRect(*obj, {x, y + wy, f->z}, {wx, 0, 0}, {0, -wy, 0}, 0,
                static_cast<float>(1 - wy / tile), static_cast<float>(wx / tile), 1);
      }
    scene->insert(obj);
  }
  return scene;
}

void saveScene(const mrpt::opengl::COpenGLScene& scene, const std::string& path) {
  mrpt::io::CFileGZOutputStream out;
  if (!out.open(path)) throw OutputError(path, "cannot open for writing");
  auto arch = mrpt::serialization::archiveFrom(out);
  arch << scene;
  out.close();
}

double meanAbsDifference(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  double sum = 0;
  long long n = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      if (!mask.at<unsigned char>(y, x)) continue;
      const auto &p = a.at<cv::Vec3b>(y, x), &q = b.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) sum += std::abs(int(p[c]) - int(q[c]));
      ++n;
    }
  return n ? sum / (3.0 * n) : -1;
}

}  // namespace strata::textured_model
