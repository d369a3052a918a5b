#include "ply_format.h"

#include "binary_values.h"
#include "input_stream.h"
#include "read_limits.h"
#include "text_parse.h"

#include <strata/errors.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace strata::scan_import {

namespace {

struct PlyType {
  ScalarKind kind;
  std::size_t size;
};

std::optional<PlyType> plyType(std::string_view t) {
  if (t == "char" || t == "int8") return PlyType{ScalarKind::Signed, 1};
  if (t == "uchar" || t == "uint8") return PlyType{ScalarKind::Unsigned, 1};
  if (t == "short" || t == "int16") return PlyType{ScalarKind::Signed, 2};
  if (t == "ushort" || t == "uint16") return PlyType{ScalarKind::Unsigned, 2};
  if (t == "int" || t == "int32") return PlyType{ScalarKind::Signed, 4};
  if (t == "uint" || t == "uint32") return PlyType{ScalarKind::Unsigned, 4};
  if (t == "float" || t == "float32") return PlyType{ScalarKind::Float, 4};
  if (t == "double" || t == "float64") return PlyType{ScalarKind::Float, 8};
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  PlyType type{ScalarKind::Float, 4};
  bool list = false;
  PlyType countType{ScalarKind::Unsigned, 1};
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::uint64_t line = 0;
  std::vector<PlyProperty> props;
};

std::string lineRef(std::uint64_t line) { return "line " + std::to_string(line); }

enum class PlyFormat { Ascii, Little, Big };

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t vertex = 0;  ///< index of the vertex element
};

/// The header after the 'ply' line, up to 'end_header': the format, the elements with their
/// properties, and which element holds the points.
PlyHeader parsePlyHeader(InputStream& in, const std::string& path) {
  std::string line;
  PlyHeader h;
  auto& fmt = h.format;
  auto& elements = h.elements;
  bool haveFormat = false;
  for (;;) {
    if (!in.readLine(line))
      throw DataError(path, DataError::kNoRecord, "the header has no 'end_header' line");
    const std::uint64_t ln = in.lineNumber();
    const auto w = splitWords(trim(line));
    if (w.empty()) continue;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0")
        throw DataError(path, DataError::kNoRecord, lineRef(ln) + ": expected 'format <type> 1.0'");
      if (w[1] == "ascii")
        fmt = PlyFormat::Ascii;
      else if (w[1] == "binary_little_endian")
        fmt = PlyFormat::Little;
      else if (w[1] == "binary_big_endian")
        fmt = PlyFormat::Big;
      else
        throw DataError(path, DataError::kNoRecord,
                        lineRef(ln) + ": format '" + std::string(w[1]) +
                            "' (expected ascii, binary_little_endian or binary_big_endian)");
      haveFormat = true;
    } else if (w[0] == "element") {
      std::vector<double> v;
      if (w.size() != 3 || !parseNumbers(w[2], v) || v.size() != 1 || v[0] < 0 ||
          v[0] != std::floor(v[0]) || v[0] > kMaxElementCount)
        throw DataError(path, DataError::kNoRecord,
                        lineRef(ln) + ": expected 'element <name> <count>'");
      elements.push_back({std::string(w[1]), static_cast<std::size_t>(v[0]), ln, {}});
    } else if (w[0] == "property") {
      if (elements.empty())
        throw DataError(path, DataError::kNoRecord, lineRef(ln) + ": property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        const auto ct = plyType(w[2]), it = plyType(w[3]);
        if (!ct || !it || ct->kind == ScalarKind::Float)
          throw DataError(path, DataError::kNoRecord, lineRef(ln) + ": bad list property types");
        p.list = true;
        p.countType = *ct;
        p.type = *it;
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        const auto t = plyType(w[1]);
        if (!t)
          throw DataError(path, DataError::kNoRecord,
                          lineRef(ln) + ": unknown property type '" + std::string(w[1]) + "'");
        p.type = *t;
        p.name = std::string(w[2]);
      } else {
        throw DataError(path, DataError::kNoRecord,
                        lineRef(ln) +
                            ": expected 'property <type> <name>' or 'property list <count type> "
                            "<item type> <name>'");
      }
      elements.back().props.push_back(p);
    } else {
      throw DataError(path, DataError::kNoRecord,
                      lineRef(ln) + ": unknown header line '" + std::string(w[0]) + "'");
    }
  }
  if (!haveFormat) throw DataError(path, DataError::kNoRecord, "the header has no 'format' line");
  std::size_t vi = elements.size();
  for (std::size_t i = 0; i < elements.size(); ++i)
    if (elements[i].name == "vertex") {
      vi = i;
      break;
    }
  if (vi == elements.size())
    throw DataError(path, DataError::kNoRecord, "no 'vertex' element (expected the points)");
  h.vertex = vi;
  return h;
}

/// Which vertex properties are x, y, z and the intensity.
struct VertexLayout {
  int ix = -1, iy = -1, iz = -1, ii = -1;
};

VertexLayout layoutOf(const PlyElement& vertex, const CloudReadOptions& o,
                      const std::string& path) {
  VertexLayout l;
  for (std::size_t i = 0; i < vertex.props.size(); ++i) {
    const auto& p = vertex.props[i];
    if (p.list) continue;
    if (p.name == "x") l.ix = static_cast<int>(i);
    if (p.name == "y") l.iy = static_cast<int>(i);
    if (p.name == "z") l.iz = static_cast<int>(i);
    if (!o.intensityField.empty() &&
        (p.name == o.intensityField || p.name == "scalar_" + o.intensityField))
      l.ii = static_cast<int>(i);
  }
  if (l.ix < 0 || l.iy < 0 || l.iz < 0)
    throw DataError(path, DataError::kNoRecord,
                    lineRef(vertex.line) + ": the vertex element lacks x, y or z");
  return l;
}

/// Appends a vertex, from the values of its properties, to the scan; checks its coordinate.
class VertexSink {
 public:
  VertexSink(ScanData& scan, const VertexLayout& l, const CloudReadOptions& o,
             const std::string& path)
      : scan_(scan), l_(l), o_(o), path_(path), scale_(metresPer(o.unit)) {}

  /// `line`: the ascii line the vertex was read from, 0 for binary data.
  void push(const std::vector<double>& values, std::uint64_t line = 0) {
    auto at = [&](int i) { return values[static_cast<std::size_t>(i)]; };
    const auto p = toMrpt(o_.axes, at(l_.ix), at(l_.iy), at(l_.iz), scale_);
    if (const std::string bad = implausibleCoordinate(p); !bad.empty())
      throw DataError(path_, DataError::kNoRecord,
                      "vertex " + std::to_string(scan_.points.size()) +
                          (line ? " (" + lineRef(line) + ")" : "") + ": " + bad);
    scan_.points.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y),
                              static_cast<float>(p.z));
    if (l_.ii >= 0) scan_.intensity.push_back(static_cast<float>(at(l_.ii)));
  }

 private:
  ScanData& scan_;
  const VertexLayout& l_;
  const CloudReadOptions& o_;
  const std::string& path_;
  double scale_;
};

/// `format ascii`: one line per element; the elements before the vertices are skipped.
void readPlyAscii(InputStream& in, const PlyHeader& h, const std::string& path, VertexSink& sink) {
  const std::size_t vi = h.vertex;
  const auto& elements = h.elements;
  std::string line;
  std::vector<double> values(elements[vi].props.size(), 0.0);
  std::vector<double> v;
  NumberError err;
  for (std::size_t e = 0; e <= vi; ++e) {
    const PlyElement& el = elements[e];
    for (std::size_t k = 0; k < el.count; ++k) {
      do {
        if (!in.readLine(line))
          throw DataError(path, DataError::kNoRecord,
                          "truncated: the data ends at " + el.name + " " + std::to_string(k) +
                              " of " + std::to_string(el.count) + " (after line " +
                              std::to_string(in.lineNumber()) + ")");
      } while (trim(line).empty());
      if (e < vi) continue;  // skipped element: one line each
      if (!parseNumbers(trim(line), v, &err))
        throw DataError(path, DataError::kNoRecord,
                        lineRef(in.lineNumber()) + ", " + describe(err) + " (vertex " +
                            std::to_string(k) + ")");
      std::size_t t = 0;
      for (std::size_t pi = 0; pi < el.props.size(); ++pi) {
        const auto& p = el.props[pi];
        if (t >= v.size())
          throw DataError(path, DataError::kNoRecord,
                          lineRef(in.lineNumber()) + ": too few values for vertex " +
                              std::to_string(k) + " (property '" + p.name + "' missing)");
        if (p.list) {
          const double c = v[t++];
          if (c < 0 || c != std::floor(c) || c > static_cast<double>(v.size() - t))
            throw DataError(path, DataError::kNoRecord,
                            lineRef(in.lineNumber()) + ": bad list length");
          t += static_cast<std::size_t>(c);
        } else {
          values[pi] = v[t++];
        }
      }
      if (t != v.size())
        throw DataError(path, DataError::kNoRecord,
                        lineRef(in.lineNumber()) + ": " + std::to_string(v.size()) +
                            " values for vertex " + std::to_string(k) + ", expected " +
                            std::to_string(t));
      sink.push(values, in.lineNumber());
    }
  }
}

/// `format binary_*_endian`: packed elements; lists of the skipped elements read in slices.
void readPlyBinary(InputStream& in, const PlyHeader& h, const std::string& path, VertexSink& sink) {
  const std::size_t vi = h.vertex;
  const auto& elements = h.elements;
  std::vector<double> values(elements[vi].props.size(), 0.0);
  const bool big = h.format == PlyFormat::Big;
  unsigned char b[8];
  auto readExactly = [&](std::size_t n, const PlyElement& el, std::size_t k,
                         const std::string& what) {
    if (in.read(reinterpret_cast<char*>(b), n) != n)
      throw DataError(path, DataError::kNoRecord,
                      "truncated binary data at byte offset " + std::to_string(in.offset()) + ": " +
                          el.name + " " + std::to_string(k) + " of " + std::to_string(el.count) +
                          " is incomplete (expected " + what + ")");
  };
  std::vector<char> skip(1 << 16);
  for (std::size_t e = 0; e <= vi; ++e) {
    const PlyElement& el = elements[e];
    if (el.props.empty()) continue;  // zero bytes per element, whatever its count
    for (std::size_t k = 0; k < el.count; ++k) {
      for (std::size_t pi = 0; pi < el.props.size(); ++pi) {
        const auto& p = el.props[pi];
        if (p.list) {
          readExactly(p.countType.size, el, k, "the length of list '" + p.name + "'");
          const double c = decodeScalar(b, p.countType.kind, p.countType.size, big);
          if (c < 0)
            throw DataError(path, DataError::kNoRecord,
                            "byte offset " + std::to_string(in.offset()) + ": list '" + p.name +
                                "' of " + el.name + " " + std::to_string(k) + " has length " +
                                std::to_string(static_cast<long long>(c)));
          // Skipped in slices: a corrupt length costs reading, not memory.
          std::size_t bytes = static_cast<std::size_t>(c) * p.type.size;
          while (bytes > 0) {
            const std::size_t slice = std::min(bytes, skip.size());
            if (in.read(skip.data(), slice) != slice)
              throw DataError(path, DataError::kNoRecord,
                              "truncated binary data at byte offset " +
                                  std::to_string(in.offset()) + ": list '" + p.name + "' of " +
                                  el.name + " " + std::to_string(k));
            bytes -= slice;
          }
        } else {
          readExactly(p.type.size, el, k, "property '" + p.name + "'");
          if (e == vi) values[pi] = decodeScalar(b, p.type.kind, p.type.size, big);
        }
      }
      if (e == vi) sink.push(values);
    }
  }
}

}  // namespace

ScanData readPly(const std::string& path, const CloudReadOptions& o) {
  InputStream in(path);
  std::string line;
  if (!in.readLine(line) || trim(line) != "ply")
    throw DataError(path, DataError::kNoRecord, "line 1: expected 'ply' (not a PLY file)");
  const PlyHeader h = parsePlyHeader(in, path);
  const PlyElement& vertex = h.elements[h.vertex];
  const VertexLayout l = layoutOf(vertex, o, path);
  ScanData scan;
  scan.file = path;
  scan.points.reserve(reservedPoints(vertex.count));
  if (l.ii >= 0) scan.intensity.reserve(reservedPoints(vertex.count));
  VertexSink sink(scan, l, o, path);
  if (h.format == PlyFormat::Ascii)
    readPlyAscii(in, h, path, sink);
  else
    readPlyBinary(in, h, path, sink);
  return scan;
}

}  // namespace strata::scan_import
