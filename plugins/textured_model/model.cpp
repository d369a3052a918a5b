#include "model.h"

#include <strata/errors.h>
#include <strata/params.h>

#include <mrpt/math/CQuaternion.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace strata::textured_model {

namespace {

constexpr double kSameXy = 1e-3;  // m: vertices closer than this share a floor-plan point

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else if (c != '\r')
      out.back() += c;
  }
  return out;
}

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> out;
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

double realOrThrow(const std::string& text, const std::string& path, std::size_t line,
                   const std::string& what) {
  const auto v = parse::real(text);
  if (!v) throw DataError(path, line, what + ": expected a finite number, got '" + text + "'");
  return *v;
}

long long intOrThrow(const std::string& text, const std::string& path, std::size_t line,
                     const std::string& what) {
  const auto v = parse::integer(text);
  if (!v) throw DataError(path, line, what + ": expected an integer, got '" + text + "'");
  return *v;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path, DataError::kNoRecord, "cannot open the file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace

double Segment::length() const { return std::hypot(bx - ax, by - ay); }

int LayerBands::layerOf(double zMin, double zMax) const {
  const double mid = 0.5 * (zMin + zMax);
  for (int l = 0; l < 3; ++l)
    if (mid < bounds[l]) return l;
  return 3;
}

std::vector<Segment> segmentsFromPolygons(const std::vector<mrpt::math::TPolygon3D>& quads,
                                          const LayerBands& bands, const std::string& source) {
  std::vector<Segment> out;
  out.reserve(quads.size());
  for (std::size_t i = 0; i < quads.size(); ++i) {
    const auto& q = quads[i];
    if (q.size() != 4)
      throw DataError(source, i,
                      "plane segment polygon has " + std::to_string(q.size()) +
                          " vertices (expected a vertical quad of 4)");
    for (const auto& p : q)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw DataError(source, i, "plane segment polygon has a non-finite vertex");
    Segment s;
    s.ax = q[0].x;
    s.ay = q[0].y;
    bool haveB = false;
    s.zMin = q[0].z;
    s.zMax = q[0].z;
    for (const auto& p : q) {
      s.zMin = std::min(s.zMin, p.z);
      s.zMax = std::max(s.zMax, p.z);
      if (std::hypot(p.x - s.ax, p.y - s.ay) <= kSameXy) continue;
      if (!haveB) {
        s.bx = p.x, s.by = p.y, haveB = true;
      } else if (std::hypot(p.x - s.bx, p.y - s.by) > kSameXy) {
        throw DataError(source, i,
                        "plane segment polygon is not vertical (its vertices lie over more than "
                        "two floor-plan points)");
      }
    }
    if (!haveB) throw DataError(source, i, "plane segment polygon has zero length on the floor");
    if (!(s.zMax - s.zMin > 1e-6))
      throw DataError(source, i, "plane segment polygon has zero height");
    // Each floor-plan point must carry the bottom and the top edge.
    for (int end = 0; end < 2; ++end) {
      const double x = end ? s.bx : s.ax, y = end ? s.by : s.ay;
      bool low = false, high = false;
      for (const auto& p : q) {
        if (std::hypot(p.x - x, p.y - y) > kSameXy) continue;
        low = low || std::abs(p.z - s.zMin) < 1e-6;
        high = high || std::abs(p.z - s.zMax) < 1e-6;
      }
      if (!low || !high)
        throw DataError(source, i,
                        "plane segment polygon is not a vertical rectangle (an end lacks its "
                        "bottom or top vertex)");
    }
    s.layer = bands.layerOf(s.zMin, s.zMax);
    out.push_back(s);
  }
  return out;
}

mrpt::math::TPolygon3D toPolygon(const Segment& s) {
  mrpt::math::TPolygon3D q;
  q.emplace_back(s.ax, s.ay, s.zMin);
  q.emplace_back(s.bx, s.by, s.zMin);
  q.emplace_back(s.bx, s.by, s.zMax);
  q.emplace_back(s.ax, s.ay, s.zMax);
  return q;
}

std::string texturePath(int index) { return "textures/seg_" + std::to_string(index) + ".png"; }

std::string segmentsCsv(const std::vector<SegmentRecord>& rows) {
  std::string out = std::string(kSegmentsCsvHeader) + "\n";
  char buf[512];
  for (const auto& r : rows) {
    const Segment& s = r.segment;
    std::snprintf(buf, sizeof buf, "%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%s,%lld,%lld\n", r.index,
                  s.layer, s.ax, s.ay, s.bx, s.by, s.zMin, s.zMax, r.texture.c_str(), r.sourceFrame,
                  r.mappedAreaPx);
    out += buf;
  }
  return out;
}

std::vector<SegmentRecord> parseSegmentsCsv(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  std::size_t lineNo = 0;
  std::vector<SegmentRecord> rows;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineNo == 1) {
      if (line != kSegmentsCsvHeader)
        throw DataError(
            path, lineNo,
            "expected the header '" + std::string(kSegmentsCsvHeader) + "', got '" + line + "'");
      continue;
    }
    if (line.empty()) continue;
    const auto f = splitCsv(line);
    if (f.size() != 11)
      throw DataError(path, lineNo,
                      "expected 11 comma-separated fields, got " + std::to_string(f.size()));
    SegmentRecord r;
    r.index = static_cast<int>(intOrThrow(f[0], path, lineNo, "index"));
    r.segment.layer = static_cast<int>(intOrThrow(f[1], path, lineNo, "layer"));
    if (r.segment.layer < 0 || r.segment.layer > 3)
      throw DataError(path, lineNo, "layer must be 0..3, got " + f[1]);
    const char* names[6] = {"ax", "ay", "bx", "by", "z_min", "z_max"};
    double v[6];
    for (int k = 0; k < 6; ++k) v[k] = realOrThrow(f[2 + k], path, lineNo, names[k]);
    r.segment.ax = v[0], r.segment.ay = v[1], r.segment.bx = v[2], r.segment.by = v[3];
    r.segment.zMin = v[4], r.segment.zMax = v[5];
    if (!(r.segment.zMax > r.segment.zMin))
      throw DataError(path, lineNo, "z_max must be above z_min");
    r.texture = f[8];
    r.sourceFrame = intOrThrow(f[9], path, lineNo, "source_frame");
    r.mappedAreaPx = intOrThrow(f[10], path, lineNo, "mapped_area_px");
    rows.push_back(r);
  }
  if (lineNo == 0) throw DataError(path, DataError::kNoRecord, "empty file (no header)");
  return rows;
}

std::string objText(const Model& model, const std::string& mtlName) {
  std::ostringstream o;
  o.precision(6);
  o << std::fixed;
  o << "# Strata textured_model: vertical plane segments (world frame, metres, z up)\n";
  o << "mtllib " << mtlName << "\n";
  std::size_t base = 0;  // vertices (and texture coordinates) written so far
  auto face = [&](const std::string& name, const std::string& material,
                  const std::array<mrpt::math::TPoint3D, 4>& v,
                  const std::array<std::array<double, 2>, 4>& uv) {
    o << "o " << name << "\n";
    for (const auto& p : v) o << "v " << p.x << " " << p.y << " " << p.z << "\n";
    for (const auto& t : uv) o << "vt " << t[0] << " " << t[1] << "\n";
    o << "usemtl " << material << "\n";
    o << "f";
    for (std::size_t k = 1; k <= 4; ++k) o << " " << base + k << "/" << base + k;
    o << "\n";
    base += 4;
  };
  for (const auto& r : model.segments) {
    const Segment& s = r.segment;
    face("layer" + std::to_string(s.layer) + "_seg" + std::to_string(r.index),
         "seg_" + std::to_string(r.index),
         {{{s.ax, s.ay, s.zMin}, {s.bx, s.by, s.zMin}, {s.bx, s.by, s.zMax}, {s.ax, s.ay, s.zMax}}},
         {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  }
  auto surface = [&](const std::string& name, const Surface& f, bool facingUp) {
    const double ru = (f.xMax - f.xMin) / f.tile, rv = (f.yMax - f.yMin) / f.tile;
    if (facingUp)
      face(name, name,
           {{{f.xMin, f.yMin, f.z},
             {f.xMax, f.yMin, f.z},
             {f.xMax, f.yMax, f.z},
             {f.xMin, f.yMax, f.z}}},
           {{{0, 0}, {ru, 0}, {ru, rv}, {0, rv}}});
    else
      face(name, name,
           {{{f.xMin, f.yMin, f.z},
             {f.xMin, f.yMax, f.z},
             {f.xMax, f.yMax, f.z},
             {f.xMax, f.yMin, f.z}}},
           {{{0, 0}, {0, rv}, {ru, rv}, {ru, 0}}});
  };
  surface("floor", model.floor, true);
  surface("ceiling", model.ceiling, false);
  return o.str();
}

std::string mtlText(const Model& model) {
  std::ostringstream o;
  o << "# Strata textured_model materials\n";
  for (const auto& r : model.segments) {
    o << "newmtl seg_" << r.index << "\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\n";
    if (!r.texture.empty()) o << "map_Kd " << r.texture << "\n";
    o << "\n";
  }
  o << "newmtl floor\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd textures/floor.png\n\n";
  o << "newmtl ceiling\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd textures/ceiling.png\n";
  return o.str();
}

std::vector<ObjObject> parseObj(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  std::size_t lineNo = 0;
  std::vector<mrpt::math::TPoint3D> v;
  std::vector<std::array<double, 2>> vt;
  std::vector<ObjObject> objects;
  std::string material;
  while (std::getline(in, line)) {
    ++lineNo;
    const auto w = splitWords(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "v") {
      if (w.size() != 4) throw DataError(path, lineNo, "'v' needs 3 coordinates");
      v.emplace_back(realOrThrow(w[1], path, lineNo, "v x"), realOrThrow(w[2], path, lineNo, "v y"),
                     realOrThrow(w[3], path, lineNo, "v z"));
    } else if (w[0] == "vt") {
      if (w.size() < 3) throw DataError(path, lineNo, "'vt' needs 2 coordinates");
      vt.push_back(
          {realOrThrow(w[1], path, lineNo, "vt u"), realOrThrow(w[2], path, lineNo, "vt v")});
    } else if (w[0] == "o") {
      if (w.size() != 2) throw DataError(path, lineNo, "'o' needs one name");
      objects.push_back(ObjObject{w[1], "", {}, {}});
    } else if (w[0] == "usemtl") {
      if (w.size() != 2) throw DataError(path, lineNo, "'usemtl' needs one name");
      material = w[1];
      if (!objects.empty()) objects.back().material = material;
    } else if (w[0] == "f") {
      if (objects.empty()) throw DataError(path, lineNo, "face before any 'o' object");
      for (std::size_t k = 1; k < w.size(); ++k) {
        const auto slash = w[k].find('/');
        const long long iv = intOrThrow(w[k].substr(0, slash), path, lineNo, "face vertex");
        if (iv < 1 || iv > static_cast<long long>(v.size()))
          throw DataError(path, lineNo,
                          "face vertex index " + std::to_string(iv) + " out of range");
        objects.back().vertices.push_back(v[iv - 1]);
        std::array<double, 2> uv{0, 0};
        if (slash != std::string::npos) {
          const std::string rest = w[k].substr(slash + 1);
          const std::string t = rest.substr(0, rest.find('/'));
          if (!t.empty()) {
            const long long it = intOrThrow(t, path, lineNo, "face texture index");
            if (it < 1 || it > static_cast<long long>(vt.size()))
              throw DataError(path, lineNo,
                              "face texture index " + std::to_string(it) + " out of range");
            uv = vt[it - 1];
          }
        }
        objects.back().uv.push_back(uv);
      }
    } else if (w[0] != "mtllib" && w[0] != "s" && w[0] != "g" && w[0] != "vn") {
      throw DataError(path, lineNo, "unsupported OBJ statement '" + w[0] + "'");
    }
  }
  return objects;
}

std::vector<std::pair<std::string, std::string>> parseMtl(const std::string& text,
                                                          const std::string& path) {
  std::istringstream in(text);
  std::string line;
  std::size_t lineNo = 0;
  std::vector<std::pair<std::string, std::string>> out;
  while (std::getline(in, line)) {
    ++lineNo;
    const auto w = splitWords(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "newmtl") {
      if (w.size() != 2) throw DataError(path, lineNo, "'newmtl' needs one name");
      out.emplace_back(w[1], "");
    } else if (w[0] == "map_Kd") {
      if (out.empty() || w.size() != 2)
        throw DataError(path, lineNo, "'map_Kd' needs one path, inside a material");
      out.back().second = w[1];
    }
  }
  return out;
}

std::string tumText(const std::vector<std::pair<double, mrpt::poses::CPose3D>>& poses) {
  std::string out;
  char buf[256];
  for (const auto& [t, p] : poses) {
    mrpt::math::CQuaternionDouble q;
    p.getAsQuaternion(q);
    std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t, p.x(), p.y(),
                  p.z(), q.x(), q.y(), q.z(), q.r());
    out += buf;
  }
  return out;
}

bool parseColor(const std::string& text, cv::Vec3b& bgr) {
  std::string s = text;
  std::replace(s.begin(), s.end(), ',', ' ');
  const auto w = splitWords(s);
  if (w.size() != 3) return false;
  int c[3];
  for (int k = 0; k < 3; ++k) {
    const auto v = parse::integer(w[k]);
    if (!v || *v < 0 || *v > 255) return false;
    c[k] = static_cast<int>(*v);
  }
  bgr = cv::Vec3b(static_cast<unsigned char>(c[2]), static_cast<unsigned char>(c[1]),
                  static_cast<unsigned char>(c[0]));
  return true;
}

Model loadModel(const std::string& folder) {
  Model m;
  const std::string csvPath = folder + "/segments.csv";
  m.segments = parseSegmentsCsv(readText(csvPath), csvPath);
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    const auto& r = m.segments[i];
    cv::Mat t;
    if (!r.texture.empty()) {
      const std::string p = folder + "/" + r.texture;
      t = cv::imread(p, cv::IMREAD_COLOR);
      if (t.empty())
        throw DataError(csvPath, i + 2, "cannot read the texture '" + p + "' this line names");
    }
    m.textures.push_back(t);
  }
  const std::string objPath = folder + "/model.obj", mtlPath = folder + "/model.mtl";
  const auto objects = parseObj(readText(objPath), objPath);
  const auto materials = parseMtl(readText(mtlPath), mtlPath);
  for (const char* name : {"floor", "ceiling"}) {
    Surface& s = std::string(name) == "floor" ? m.floor : m.ceiling;
    const auto it = std::find_if(objects.begin(), objects.end(),
                                 [&](const ObjObject& o) { return o.name == name; });
    if (it == objects.end() || it->vertices.size() != 4)
      throw DataError(objPath, DataError::kNoRecord,
                      std::string("no 4-vertex object '") + name + "'");
    s.xMin = s.xMax = it->vertices[0].x;
    s.yMin = s.yMax = it->vertices[0].y;
    s.z = it->vertices[0].z;
    double uMax = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      s.xMin = std::min(s.xMin, it->vertices[k].x), s.xMax = std::max(s.xMax, it->vertices[k].x);
      s.yMin = std::min(s.yMin, it->vertices[k].y), s.yMax = std::max(s.yMax, it->vertices[k].y);
      uMax = std::max(uMax, it->uv[k][0]);
    }
    s.tile = uMax > 0 ? (s.xMax - s.xMin) / uMax : 1.0;
    const auto mt = std::find_if(materials.begin(), materials.end(),
                                 [&](const auto& p) { return p.first == it->material; });
    if (mt == materials.end() || mt->second.empty())
      throw DataError(mtlPath, DataError::kNoRecord,
                      "no material '" + it->material + "' with a map_Kd for '" + name + "'");
    s.texture = cv::imread(folder + "/" + mt->second, cv::IMREAD_COLOR);
    if (s.texture.empty())
      throw DataError(mtlPath, DataError::kNoRecord,
                      "cannot read the texture '" + folder + "/" + mt->second + "'");
  }
  return m;
}

}  // namespace strata::textured_model
