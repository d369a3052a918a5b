#include "pcd_format.h"

#include "binary_values.h"
#include "input_stream.h"
#include "lzf.h"
#include "read_limits.h"
#include "text_parse.h"

#include <strata/errors.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

namespace strata::scan_import {

namespace {

std::string lineRef(std::uint64_t line) { return "line " + std::to_string(line); }

std::size_t parseCount(const std::string& path, std::uint64_t line, std::string_view word,
                       const char* what) {
  std::vector<double> v;
  if (!parseNumbers(word, v) || v.size() != 1 || v[0] < 0 || v[0] != std::floor(v[0]) || v[0] > 4e9)
    throw DataError(path, DataError::kNoRecord,
                    lineRef(line) + ": '" + std::string(word) + "' is not a valid " + what);
  return static_cast<std::size_t>(v[0]);
}

ScalarKind kindOf(char t) {
  return t == 'F' ? ScalarKind::Float : (t == 'I' ? ScalarKind::Signed : ScalarKind::Unsigned);
}

/// The header up to and including its DATA line, checked: every field with its size, type and
/// count, the point count agreeing with WIDTH x HEIGHT.
PcdHeader parsePcdHeader(InputStream& in, const std::string& path) {
  PcdHeader h;
  std::string line;
  std::map<std::string, std::uint64_t> seen;
  std::vector<std::string> names, types;
  std::vector<std::size_t> sizes, counts;
  bool haveWidth = false, havePoints = false;
  while (true) {
    if (!in.readLine(line))
      throw DataError(path, DataError::kNoRecord,
                      "the header ends before its DATA line (expected a PCD header: VERSION, "
                      "FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA)");
    const std::uint64_t ln = in.lineNumber();
    const std::string_view body = trim(stripComment(line));
    if (body.empty()) continue;
    const auto words = splitWords(body);
    const std::string key(words[0]);
    if (seen.count(key))
      throw DataError(path, DataError::kNoRecord,
                      lineRef(ln) + ": " + key + " given twice (also on line " +
                          std::to_string(seen[key]) + ")");
    seen[key] = ln;
    const std::size_t nArgs = words.size() - 1;
    if (key == "VERSION") {
      h.version = nArgs ? std::string(words[1]) : "";
    } else if (key == "FIELDS") {
      for (std::size_t i = 1; i < words.size(); ++i) names.emplace_back(words[i]);
    } else if (key == "SIZE") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        const std::size_t s = parseCount(path, ln, words[i], "field size");
        if (s != 1 && s != 2 && s != 4 && s != 8)
          throw DataError(
              path, DataError::kNoRecord,
              lineRef(ln) + ": field size " + std::to_string(s) + " (expected 1, 2, 4 or 8)");
        sizes.push_back(s);
      }
    } else if (key == "TYPE") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        if (words[i] != "F" && words[i] != "I" && words[i] != "U")
          throw DataError(
              path, DataError::kNoRecord,
              lineRef(ln) + ": field type '" + std::string(words[i]) + "' (expected F, I or U)");
        types.emplace_back(words[i]);
      }
    } else if (key == "COUNT") {
      for (std::size_t i = 1; i < words.size(); ++i) {
        counts.push_back(parseCount(path, ln, words[i], "field count"));
        if (counts.back() == 0)
          throw DataError(path, DataError::kNoRecord,
                          lineRef(ln) + ": field count 0 (expected at least 1 element)");
      }
    } else if (key == "WIDTH") {
      if (nArgs != 1)
        throw DataError(path, DataError::kNoRecord, lineRef(ln) + ": WIDTH needs one number");
      h.width = parseCount(path, ln, words[1], "width");
      haveWidth = true;
    } else if (key == "HEIGHT") {
      if (nArgs != 1)
        throw DataError(path, DataError::kNoRecord, lineRef(ln) + ": HEIGHT needs one number");
      h.height = parseCount(path, ln, words[1], "height");
    } else if (key == "VIEWPOINT") {
      std::vector<double> v;
      if (!parseNumbers(body.substr(9), v) || v.size() != 7)
        throw DataError(path, DataError::kNoRecord,
                        lineRef(ln) + ": VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
      for (std::size_t i = 0; i < 7; ++i) h.viewpoint[i] = v[i];
    } else if (key == "POINTS") {
      if (nArgs != 1)
        throw DataError(path, DataError::kNoRecord, lineRef(ln) + ": POINTS needs one number");
      h.points = parseCount(path, ln, words[1], "point count");
      havePoints = true;
    } else if (key == "DATA") {
      if (nArgs != 1 ||
          (words[1] != "ascii" && words[1] != "binary" && words[1] != "binary_compressed"))
        throw DataError(path, DataError::kNoRecord,
                        lineRef(ln) + ": DATA must be ascii, binary or binary_compressed");
      h.data = std::string(words[1]);
      h.headerLines = ln;
      break;
    } else {
      throw DataError(path, DataError::kNoRecord,
                      lineRef(ln) + ": unknown header entry '" + key +
                          "' (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, "
                          "VIEWPOINT, POINTS or DATA)" +
                          (ln == 1 ? "; is this a PCD file?" : ""));
    }
  }
  h.dataOffset = in.offset();
  if (names.empty()) throw DataError(path, DataError::kNoRecord, "the header has no FIELDS line");
  if (counts.empty()) counts.assign(names.size(), 1);
  if (sizes.size() != names.size() || types.size() != names.size() || counts.size() != names.size())
    throw DataError(path, DataError::kNoRecord,
                    "FIELDS lists " + std::to_string(names.size()) + " fields but SIZE has " +
                        std::to_string(sizes.size()) + ", TYPE " + std::to_string(types.size()) +
                        " and COUNT " + std::to_string(counts.size()) + " entries");
  for (std::size_t i = 0; i < names.size(); ++i) {
    PcdField f{names[i], sizes[i], types[i][0], counts[i]};
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      throw DataError(
          path, DataError::kNoRecord,
          "field '" + f.name + "' is F with size " + std::to_string(f.size) + " (expected 4 or 8)");
    h.fields.push_back(f);
  }
  if (!havePoints && !haveWidth)
    throw DataError(path, DataError::kNoRecord, "the header has neither WIDTH nor POINTS");
  if (!haveWidth) h.width = h.points, h.height = 1;
  if (!havePoints) h.points = h.width * h.height;
  if (h.points != h.width * h.height)
    throw DataError(path, DataError::kNoRecord,
                    "POINTS " + std::to_string(h.points) + " differs from WIDTH x HEIGHT = " +
                        std::to_string(h.width) + " x " + std::to_string(h.height));

  return h;
}

/// Where x, y, z and the intensity sit in a point: bytes of a binary record, numbers of an
/// ascii line.
struct PcdLayout {
  int ix = -1, iy = -1, iz = -1, ii = -1;
  std::vector<std::size_t> byteOffset, tokenOffset;
  std::size_t record = 0, tokens = 0;  ///< bytes per binary record, numbers per ascii line
};

PcdLayout layoutOf(const PcdHeader& h, const CloudReadOptions& o, const std::string& path) {
  PcdLayout l;
  l.byteOffset.resize(h.fields.size());
  l.tokenOffset.resize(h.fields.size());
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const auto& f = h.fields[i];
    if (f.name == "x") l.ix = static_cast<int>(i);
    if (f.name == "y") l.iy = static_cast<int>(i);
    if (f.name == "z") l.iz = static_cast<int>(i);
    if (!o.intensityField.empty() && f.name == o.intensityField) l.ii = static_cast<int>(i);
    l.byteOffset[i] = l.record;
    l.tokenOffset[i] = l.tokens;
    l.record += f.size * f.count;
    l.tokens += f.count;
  }
  if (l.ix < 0 || l.iy < 0 || l.iz < 0)
    throw DataError(path, DataError::kNoRecord, "FIELDS lacks x, y or z (expected at least x y z)");
  if (l.record > kMaxPointRecordBytes)
    throw DataError(path, DataError::kNoRecord,
                    "a point record of " + std::to_string(l.record) +
                        " bytes (the fields' SIZE x COUNT), more than the " +
                        std::to_string(kMaxPointRecordBytes) + " a reader accepts");
  if (h.points > std::numeric_limits<std::size_t>::max() / l.record)
    throw DataError(path, DataError::kNoRecord,
                    "POINTS " + std::to_string(h.points) + " of " + std::to_string(l.record) +
                        "-byte records: more data than any file holds");
  return l;
}

/// Appends the points to the scan, each checked for a plausible coordinate.
class PointSink {
 public:
  PointSink(ScanData& scan, const CloudReadOptions& o, const std::string& path, bool intensity)
      : scan_(scan), o_(o), path_(path), intensity_(intensity), scale_(metresPer(o.unit)) {}

  /// `line`: the ascii line the point was read from, 0 for binary data.
  void push(double x, double y, double z, double intensity, std::uint64_t line = 0) {
    const auto p = toMrpt(o_.axes, x, y, z, scale_);
    if (const std::string bad = implausibleCoordinate(p); !bad.empty())
      throw DataError(path_, DataError::kNoRecord,
                      "point " + std::to_string(scan_.points.size()) +
                          (line ? " (" + lineRef(line) + ")" : "") + ": " + bad);
    scan_.points.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y),
                              static_cast<float>(p.z));
    if (intensity_) scan_.intensity.push_back(static_cast<float>(intensity));
  }

 private:
  ScanData& scan_;
  const CloudReadOptions& o_;
  const std::string& path_;
  bool intensity_;
  double scale_;
};

/// `DATA ascii`: one point per line, its numbers the fields with their counts.
void readAscii(InputStream& in, const PcdHeader& h, const PcdLayout& l, const std::string& path,
               PointSink& sink) {
  std::string line;
  std::vector<double> v;
  NumberError err;
  std::size_t n = 0;
  while (in.readLine(line)) {
    const std::string_view body = trim(stripComment(line));
    if (body.empty()) continue;
    if (n == h.points)
      throw DataError(path, DataError::kNoRecord,
                      lineRef(in.lineNumber()) + ": more data than the " +
                          std::to_string(h.points) + " points the header declares");
    if (!parseNumbers(body, v, &err))
      throw DataError(path, DataError::kNoRecord,
                      lineRef(in.lineNumber()) + ", " + describe(err) + " (point " +
                          std::to_string(n) + ": expected " + std::to_string(l.tokens) +
                          " numbers)");
    if (v.size() != l.tokens)
      throw DataError(path, DataError::kNoRecord,
                      lineRef(in.lineNumber()) + ": " + std::to_string(v.size()) +
                          " numbers for point " + std::to_string(n) + ", expected " +
                          std::to_string(l.tokens) + " (FIELDS with their COUNTs)");
    auto val = [&](int i) { return v[l.tokenOffset[static_cast<std::size_t>(i)]]; };
    sink.push(val(l.ix), val(l.iy), val(l.iz), l.ii >= 0 ? val(l.ii) : 0.0, in.lineNumber());
    ++n;
  }
  if (n != h.points)
    throw DataError(path, DataError::kNoRecord,
                    "truncated: " + std::to_string(n) +
                        " point lines after the header, the header declares " +
                        std::to_string(h.points));
}

double fieldValue(const PcdField& f, const unsigned char* bytes) {
  return decodeScalar(bytes, kindOf(f.type), f.size, false);
}

/// `DATA binary`: packed little-endian records, read 4,096 at a time.
void readBinary(InputStream& in, const PcdHeader& h, const PcdLayout& l, const std::string& path,
                PointSink& sink) {
  const std::size_t record = l.record;
  std::vector<unsigned char> buf(record * 4096);
  std::size_t n = 0;
  while (n < h.points) {
    const std::size_t want = std::min<std::size_t>(4096, h.points - n);
    const std::size_t got = in.read(reinterpret_cast<char*>(buf.data()), want * record);
    const std::size_t full = got / record;
    for (std::size_t k = 0; k < full; ++k) {
      const unsigned char* rec = buf.data() + k * record;
      auto val = [&](int i) {
        const auto f = static_cast<std::size_t>(i);
        return fieldValue(h.fields[f], rec + l.byteOffset[f]);
      };
      sink.push(val(l.ix), val(l.iy), val(l.iz), l.ii >= 0 ? val(l.ii) : 0.0);
    }
    n += full;
    if (got < want * record)
      throw DataError(path, DataError::kNoRecord,
                      "truncated binary data at byte offset " + std::to_string(in.offset()) +
                          ": point " + std::to_string(n) + " of " + std::to_string(h.points) +
                          " is incomplete (expected " + std::to_string(h.points * record) +
                          " bytes of " + std::to_string(record) + "-byte records from offset " +
                          std::to_string(h.dataOffset) + ")");
  }
}

/// `DATA binary_compressed`: two little-endian uint32 sizes, then the LZF-compressed fields
/// stored one after the other.
void readBinaryCompressed(InputStream& in, const PcdHeader& h, const PcdLayout& l,
                          const std::string& path, PointSink& sink) {
  unsigned char sizesBuf[8];
  if (in.read(reinterpret_cast<char*>(sizesBuf), 8) != 8)
    throw DataError(path, DataError::kNoRecord,
                    "truncated at byte offset " + std::to_string(in.offset()) +
                        ": expected the two uint32 sizes of binary_compressed data");
  const auto compressed =
      static_cast<std::size_t>(decodeScalar(sizesBuf, ScalarKind::Unsigned, 4, false));
  const auto uncompressed =
      static_cast<std::size_t>(decodeScalar(sizesBuf + 4, ScalarKind::Unsigned, 4, false));
  if (uncompressed != h.points * l.record)
    throw DataError(path, DataError::kNoRecord,
                    "binary_compressed data declares " + std::to_string(uncompressed) +
                        " bytes, the header's fields need " + std::to_string(h.points * l.record));
  // Read in slices: the buffer grows with the bytes present, not with the declared size.
  std::vector<unsigned char> packed;
  while (packed.size() < compressed) {
    const std::size_t have = packed.size();
    const std::size_t slice = std::min<std::size_t>(compressed - have, std::size_t{1} << 20);
    packed.resize(have + slice);
    const std::size_t got = in.read(reinterpret_cast<char*>(packed.data() + have), slice);
    if (got != slice)
      throw DataError(path, DataError::kNoRecord,
                      "truncated at byte offset " + std::to_string(in.offset()) + ": " +
                          std::to_string(have + got) + " of " + std::to_string(compressed) +
                          " compressed bytes");
  }
  if (uncompressed > kLzfMaxExpansion * compressed)
    throw DataError(path, DataError::kNoRecord,
                    "binary_compressed data declares " + std::to_string(uncompressed) +
                        " bytes from " + std::to_string(compressed) +
                        " compressed ones: LZF expands at most " +
                        std::to_string(kLzfMaxExpansion) + " times");
  std::vector<unsigned char> raw(uncompressed);
  if (uncompressed > 0 && !lzfDecompress(packed.data(), compressed, raw.data(), uncompressed))
    throw DataError(path, DataError::kNoRecord,
                    "corrupt LZF data after byte offset " + std::to_string(h.dataOffset + 8));
  // Fields one after the other: field i of point k at points * byteOffset[i] + k * size * count.
  for (std::size_t k = 0; k < h.points; ++k) {
    auto val = [&](int i) {
      const auto& f = h.fields[static_cast<std::size_t>(i)];
      return fieldValue(f, raw.data() + h.points * l.byteOffset[static_cast<std::size_t>(i)] +
                               k * f.size * f.count);
    };
    sink.push(val(l.ix), val(l.iy), val(l.iz), l.ii >= 0 ? val(l.ii) : 0.0);
  }
}

}  // namespace

ScanData readPcd(const std::string& path, const CloudReadOptions& o, PcdHeader* headerOut) {
  InputStream in(path);
  const PcdHeader h = parsePcdHeader(in, path);
  const PcdLayout l = layoutOf(h, o, path);
  ScanData scan;
  scan.file = path;
  scan.width = h.width;
  scan.height = h.height;
  scan.columns = l.tokens;
  scan.origin = toMrpt(o.axes, h.viewpoint[0], h.viewpoint[1], h.viewpoint[2], metresPer(o.unit));
  scan.points.reserve(reservedPoints(h.points));
  if (l.ii >= 0) scan.intensity.reserve(reservedPoints(h.points));
  PointSink sink(scan, o, path, l.ii >= 0);
  if (h.data == "ascii")
    readAscii(in, h, l, path, sink);
  else if (h.data == "binary")
    readBinary(in, h, l, path, sink);
  else
    readBinaryCompressed(in, h, l, path, sink);
  if (headerOut) *headerOut = h;
  return scan;
}

}  // namespace strata::scan_import
