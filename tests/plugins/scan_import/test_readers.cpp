// Readers: uos .3d/.pose/.frames, xyz text and OctoMap scan graphs, PCD (ascii, binary,
// binary_compressed), PLY (ascii, binary both endians), compressed input, malformed input.
#include "scan_import_test_util.h"

#include "scan_import/cloud_files.h"
#include "scan_import/input_stream.h"
#include "scan_import/lzf.h"
#include "scan_import/pcd_format.h"
#include "scan_import/ply_format.h"
#include "scan_import/return_filter.h"
#include "scan_import/uos_format.h"
#include "scan_import/xyz_format.h"

#include <strata/errors.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace strata::scan_import;
using scan_test::P;

namespace {

/// Run `f`, expect a DataError whose message contains every one of `parts`.
template <class F>
void expectDataError(F&& f, std::vector<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no DataError";
  } catch (const strata::DataError& e) {
    const std::string m = e.what();
    for (const auto& p : parts)
      EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
  }
}

void expectSame(const ScanData& s, const std::vector<P>& pts, bool intensity, float tol = 1e-6f) {
  ASSERT_EQ(s.points.size(), pts.size());
  if (intensity) {
    ASSERT_EQ(s.intensity.size(), pts.size());
  }
  for (std::size_t k = 0; k < pts.size(); ++k) {
    EXPECT_NEAR(s.points[k].x, pts[k].x, tol);
    EXPECT_NEAR(s.points[k].y, pts[k].y, tol);
    EXPECT_NEAR(s.points[k].z, pts[k].z, tol);
    if (intensity) {
      EXPECT_FLOAT_EQ(s.intensity[k], pts[k].i);
    }
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------- uos

TEST(UosFormat, PlainXyzInCentimetres) {
  const std::string dir = scan_test::scratch("uos-plain");
  scan_test::writeText(dir + "/scan000.3d", "100 50 200\n-10.5 0 3.25e2\n");
  const auto s = readUosScan(dir + "/scan000.3d", {});
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_FLOAT_EQ(s.points[0].x, 2.0f);
  EXPECT_FLOAT_EQ(s.points[0].y, -1.0f);
  EXPECT_FLOAT_EQ(s.points[0].z, 0.5f);
  EXPECT_FLOAT_EQ(s.points[1].x, 3.25f);
  EXPECT_FLOAT_EQ(s.points[1].y, 0.105f);
  EXPECT_FALSE(s.headerDims.has_value());
  EXPECT_EQ(s.columns, 3u);
}

TEST(UosFormat, HeaderLineAndReflectanceColumn) {
  const std::string dir = scan_test::scratch("uos-header");
  scan_test::writeText(dir + "/scan001.3d",
                       "2 x 2\n1 2 3 -7.5\n4 5 6 -8\n\n7 8 9 -9.25\n10 11 12 0\n");
  UosReadOptions o;
  o.intensityColumn = 4;
  const auto s = readUosScan(dir + "/scan001.3d", o);
  ASSERT_TRUE(s.headerDims.has_value());
  EXPECT_EQ(s.headerDims->first, 2u);
  EXPECT_EQ(s.headerDims->second, 2u);
  ASSERT_EQ(s.points.size(), 4u);
  ASSERT_EQ(s.intensity.size(), 4u);
  EXPECT_FLOAT_EQ(s.intensity[2], -9.25f);
  EXPECT_EQ(s.columns, 4u);
  std::size_t n = 0, m = 0;
  EXPECT_TRUE(parseUosHeader("81 x 1000", n, m));
  EXPECT_FALSE(parseUosHeader("81x1000", n, m));
  EXPECT_FALSE(parseUosHeader("1 2 3", n, m));
}

TEST(UosFormat, MalformedLinesNameFileLineAndColumn) {
  const std::string dir = scan_test::scratch("uos-bad");
  const std::string f = dir + "/scan000.3d";
  scan_test::writeText(f, "1 2 3\n4 5 six\n");
  expectDataError([&] { readUosScan(f, {}); }, {f, "line 2", "column 5", "'six'", "x y z"});
  scan_test::writeText(f, "1 2 3\n4 5 6 7\n");
  expectDataError([&] { readUosScan(f, {}); }, {f, "line 2", "4 number(s), expected 3"});
  scan_test::writeText(f, "1 2\n");
  expectDataError([&] { readUosScan(f, {}); }, {"line 1", "at least 3"});
  UosReadOptions o;
  o.intensityColumn = 5;
  scan_test::writeText(f, "1 2 3 4\n");
  expectDataError([&] { readUosScan(f, o); }, {"intensity_column = 5", "4 columns"});
}

TEST(UosFormat, PoseAndFramesFiles) {
  const std::string dir = scan_test::scratch("uos-pose");
  scan_test::writeText(dir + "/scan000.pose", "-3.1 -7.5 156.9\n1.35 -0.85 -0.56\n");
  const auto p = readUosPose(dir + "/scan000.pose");
  EXPECT_DOUBLE_EQ(p.position[2], 156.9);
  EXPECT_DOUBLE_EQ(p.anglesDeg[1], -0.85);
  scan_test::writeText(dir + "/bad.pose", "1 2 3\n4 5\n");
  expectDataError([&] { readUosPose(dir + "/bad.pose"); }, {"bad.pose", "5 number(s), expected 6"});
  scan_test::writeText(dir + "/bad2.pose", "1 2 3\n4 5 x\n");
  expectDataError([&] { readUosPose(dir + "/bad2.pose"); }, {"line 2", "'x'"});
  scan_test::writeText(dir + "/scan000.frames",
                       "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n1 0 0 0 0 1 0 0 0 0 1 0 10 20 30 1 3\n");
  const auto m = readUosFramesLast(dir + "/scan000.frames");
  EXPECT_DOUBLE_EQ(m[12], 10);
  EXPECT_DOUBLE_EQ(m[14], 30);
}

TEST(UosFormat, FolderListing) {
  const std::string dir = scan_test::scratch("uos-list");
  scan_test::writeText(dir + "/scan010.3d", "1 2 3\n");
  scan_test::writeText(dir + "/scan002.3d", "1 2 3\n");
  scan_test::writeText(dir + "/scan002.pose", "0 0 0\n0 0 0\n");
  scan_test::writeText(dir + "/notes.txt", "x\n");
  const auto scans = listUosFolder(dir);
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[0].number, 2);
  EXPECT_FALSE(scans[0].pose.empty());
  EXPECT_EQ(scans[1].number, 10);
  EXPECT_TRUE(scans[1].pose.empty());
  const std::string empty = scan_test::scratch("uos-empty");
  expectDataError([&] { listUosFolder(empty); }, {"no scanNNN.3d"});
}

// ---------------------------------------------------------------------------------- returns

TEST(ScanReturnFilter, ZerosMaxRangeNearAndNan) {
  ScanData s;
  s.file = "synthetic";
  for (int k = 0; k < 2000; ++k) {
    const float r = 1.0f + 0.01f * static_cast<float>(k % 500);
    s.points.emplace_back(r, 0.0f, 0.0f);
  }
  for (int k = 0; k < 40; ++k)
    s.points.emplace_back(32.767f - 0.002f * static_cast<float>(k % 5), 0.0f, 0.0f);
  s.points.emplace_back(0.0f, 0.0f, 0.0f);
  s.points.emplace_back(0.1f, 0.0f, 0.0f);
  s.points.emplace_back(std::nanf(""), 1.0f, 1.0f);
  ReturnFilterOptions o;
  o.minRange = 0.25;
  ReturnCounts c;
  const auto kinds = classifyReturns(s, o, c);
  EXPECT_EQ(c.entries, s.points.size());
  EXPECT_EQ(c.valid, 2000u);
  EXPECT_EQ(c.maxRange, 40u);
  EXPECT_EQ(c.zero, 1u);
  EXPECT_EQ(c.tooNear, 1u);
  EXPECT_EQ(c.notFinite, 1u);
  ASSERT_TRUE(c.noReturnRange.has_value());
  EXPECT_NEAR(*c.noReturnRange, 32.767 * 0.999, 1e-3);
  EXPECT_EQ(kinds[2000], ReturnKind::MaxRange);
}

TEST(ScanReturnFilter, NoMarkerWithoutAnIsolatedCluster) {
  // A far wall: ranges spread up to the maximum, no spike at it.
  std::vector<double> r;
  for (int k = 0; k < 5000; ++k) r.push_back(5.0 + 10.0 * k / 5000.0);
  EXPECT_FALSE(detectNoReturnRange(r).has_value());
  EXPECT_FALSE(detectNoReturnRange(std::vector<double>(1000, 3.0)).has_value());  // a sphere
  // A spike of identical maxima, isolated: a marker.
  for (int k = 0; k < 20; ++k) r.push_back(81.91);
  const auto m = detectNoReturnRange(r);
  ASSERT_TRUE(m.has_value());
  EXPECT_LT(*m, 81.91);
  EXPECT_GT(*m, 81.8);
}

// -------------------------------------------------------------------------- compressed input

TEST(ScanInputStream, ReadsGzipAndBzip2AndReportsTruncation) {
  const std::string dir = scan_test::scratch("stream");
  std::string text;
  for (int k = 0; k < 20000; ++k) text += std::to_string(k) + " 1 2\r\n";
  scan_test::writeBytes(dir + "/a.xyz.gz", scan_test::gzipBytes(text));
  scan_test::writeBytes(dir + "/a.xyz.bz2", scan_test::bzip2Bytes(text));
  for (const char* name : {"/a.xyz.gz", "/a.xyz.bz2"}) {
    InputStream in(dir + name);
    std::string line;
    std::size_t n = 0;
    while (in.readLine(line)) {
      ASSERT_EQ(line, std::to_string(n) + " 1 2");
      ++n;
    }
    EXPECT_EQ(n, 20000u);
    EXPECT_EQ(in.offset(), text.size());
    EXPECT_DOUBLE_EQ(in.progress(), 1.0);
  }
  EXPECT_EQ(InputStream(dir + "/a.xyz.gz").compression(), strata::Compression::Gzip);
  EXPECT_EQ(InputStream(dir + "/a.xyz.bz2").compression(), strata::Compression::Bzip2);
  const std::string gz = scan_test::gzipBytes(text);
  scan_test::writeBytes(dir + "/cut.xyz.gz", gz.substr(0, gz.size() / 2));
  expectDataError(
      [&] {
        InputStream in(dir + "/cut.xyz.gz");
        std::string line;
        while (in.readLine(line)) {
        }
      },
      {"cut.xyz.gz", "truncated gzip file", "truncated"});
  expectDataError([&] { InputStream in(dir + "/missing.xyz"); }, {"missing.xyz", "cannot open"});
}

TEST(PcdLzf, LiteralsAndBackReferences) {
  // "abcabcabcabc": literal "abc" then a back-reference of 9 bytes at offset 3.
  const std::uint8_t in[] = {2, 'a', 'b', 'c', (7 << 5), 0, 2};
  // len field 7 + extra byte 0 -> 7 + 2 = 9 bytes, offset ((0 << 8) | 2) + 1 = 3.
  std::uint8_t out[12];
  ASSERT_TRUE(lzfDecompress(in, sizeof(in), out, sizeof(out)));
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), 12), "abcabcabcabc");
  const std::uint8_t bad[] = {2, 'a', 'b', 'c', (1 << 5), 10};  // reference before the start
  EXPECT_FALSE(lzfDecompress(bad, sizeof(bad), out, 6));
  EXPECT_FALSE(lzfDecompress(in, sizeof(in), out, 11));  // wrong size
}

// ---------------------------------------------------------------------------------------- xyz

TEST(XyzFormat, CommentsCommasExtraColumns) {
  const std::string dir = scan_test::scratch("xyz");
  scan_test::writeText(
      dir + "/a.xyz",
      "# exported cloud\n1,2,3,0.5\n  4 5 6 0.25  # trailing comment\n\n7\t8\t9\t1\n");
  XyzOptions o;
  o.intensityColumn = 4;
  XyzReader r(dir + "/a.xyz", o);
  XyzChunk c;
  ASSERT_TRUE(r.next(c));
  ASSERT_EQ(c.data.points.size(), 3u);
  EXPECT_FLOAT_EQ(c.data.points[1].y, 5.0f);
  EXPECT_FLOAT_EQ(c.data.intensity[1], 0.25f);
  EXPECT_FALSE(c.nodePose.has_value());
  EXPECT_FALSE(r.next(c));
}

TEST(XyzFormat, OctomapScanGraphNodes) {
  const std::string dir = scan_test::scratch("graph");
  scan_test::writeText(dir + "/g.graph",
                       "NODE 1 2 0 0 0 1.5707963267948966\n1 0 0\n2 0 0\n"
                       "NODE 5 0 0.5 0.1 0.2 0.3\n0 1 0\n");
  XyzReader r(dir + "/g.graph", {});
  XyzChunk c;
  ASSERT_TRUE(r.next(c));
  ASSERT_TRUE(c.nodePose.has_value());
  EXPECT_EQ(c.node, 0u);
  EXPECT_EQ(c.firstLine, 1u);
  EXPECT_EQ(c.data.points.size(), 2u);
  EXPECT_NEAR(c.nodePose->yaw(), M_PI / 2, 1e-12);
  EXPECT_NEAR(c.nodePose->x(), 1.0, 1e-12);
  ASSERT_TRUE(r.next(c));
  EXPECT_EQ(c.node, 1u);
  EXPECT_EQ(c.firstLine, 4u);
  EXPECT_NEAR(c.nodePose->roll(), 0.1, 1e-12);
  EXPECT_NEAR(c.nodePose->pitch(), 0.2, 1e-12);
  EXPECT_NEAR(c.nodePose->yaw(), 0.3, 1e-12);
  EXPECT_EQ(c.data.points.size(), 1u);
  EXPECT_FALSE(r.next(c));
  EXPECT_TRUE(r.sawNodes());
}

TEST(XyzFormat, MalformedInput) {
  const std::string dir = scan_test::scratch("xyz-bad");
  scan_test::writeText(dir + "/a.xyz", "1 2 3\n4 5 6\n7 8 nine\n");
  expectDataError(
      [&] {
        XyzReader r(dir + "/a.xyz", {});
        XyzChunk c;
        r.next(c);
      },
      {"a.xyz", "line 3", "column 5", "'nine'"});
  scan_test::writeText(dir + "/b.graph", "NODE 1 2 3\n1 2 3\n");
  expectDataError(
      [&] {
        XyzReader r(dir + "/b.graph", {});
        XyzChunk c;
        r.next(c);
      },
      {"line 1", "NODE with 3 numbers, expected 6"});
  scan_test::writeText(dir + "/empty.xyz", "# nothing\n");
  expectDataError(
      [&] {
        XyzReader r(dir + "/empty.xyz", {});
        XyzChunk c;
        r.next(c);
      },
      {"empty.xyz", "no points"});
}

// ---------------------------------------------------------------------------------------- PCD

TEST(PcdFormat, RoundTripAsciiBinaryCompressed) {
  const std::string dir = scan_test::scratch("pcd");
  const auto pts = scan_test::samplePoints(1000);
  for (const char* data : {"ascii", "binary", "binary_compressed"}) {
    const std::string f = dir + "/c_" + data + ".pcd";
    scan_test::writeBytes(f, scan_test::pcdBytes(pts, data));
    PcdHeader h;
    const auto s = readPcd(f, {}, &h);
    EXPECT_EQ(h.data, data);
    EXPECT_EQ(h.fields.size(), 5u);
    EXPECT_EQ(h.fields[4].count, 3u);
    EXPECT_FALSE(s.organised());
    expectSame(s, pts, true, std::string(data) == "ascii" ? 1e-6f : 0.0f);
  }
  // gzip-compressed binary PCD.
  scan_test::writeBytes(dir + "/z.pcd.gz",
                        scan_test::gzipBytes(scan_test::pcdBytes(pts, "binary")));
  expectSame(readPcd(dir + "/z.pcd.gz", {}), pts, true, 0.0f);
}

TEST(PcdFormat, OrganisedWithNanAndViewpoint) {
  const std::string dir = scan_test::scratch("pcd-org");
  auto pts = scan_test::samplePoints(12);
  pts[5].x = pts[5].y = pts[5].z = std::nanf("");
  scan_test::writeBytes(dir + "/o.pcd", scan_test::pcdBytes(pts, "binary", 4, 3, "1 2 3 1 0 0 0"));
  const auto s = readPcd(dir + "/o.pcd", {});
  EXPECT_TRUE(s.organised());
  EXPECT_EQ(s.width, 4u);
  EXPECT_EQ(s.height, 3u);
  EXPECT_DOUBLE_EQ(s.origin.x, 1.0);
  EXPECT_DOUBLE_EQ(s.origin.z, 3.0);
  ReturnCounts c;
  classifyReturns(s, {}, c);
  EXPECT_EQ(c.notFinite, 1u);
  EXPECT_EQ(c.valid, 11u);
}

TEST(PcdFormat, TruncatedAndMalformed) {
  const std::string dir = scan_test::scratch("pcd-bad");
  const auto pts = scan_test::samplePoints(100);
  const std::string full = scan_test::pcdBytes(pts, "binary");
  scan_test::writeBytes(dir + "/t.pcd", full.substr(0, full.size() - 10));
  expectDataError(
      [&] { readPcd(dir + "/t.pcd", {}); },
      {"t.pcd", "truncated binary data at byte offset", "point 99 of 100", "28-byte records"});
  const std::string compressed = scan_test::pcdBytes(pts, "binary_compressed");
  scan_test::writeBytes(dir + "/tc.pcd", compressed.substr(0, compressed.size() - 10));
  expectDataError([&] { readPcd(dir + "/tc.pcd", {}); },
                  {"tc.pcd", "truncated", "compressed bytes"});
  const std::string ascii = scan_test::pcdBytes(pts, "ascii");
  scan_test::writeBytes(dir + "/ta.pcd", ascii.substr(0, ascii.size() - 40));
  expectDataError([&] { readPcd(dir + "/ta.pcd", {}); }, {"ta.pcd"});
  scan_test::writeText(
      dir + "/h.pcd",
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectDataError([&] { readPcd(dir + "/h.pcd", {}); },
                  {"h.pcd", "FIELDS lists 3 fields but SIZE has 2"});
  scan_test::writeText(dir + "/k.pcd", "VERSION 0.7\nFIELDS x y z\nCOLOUR 1\n");
  expectDataError([&] { readPcd(dir + "/k.pcd", {}); },
                  {"k.pcd", "line 3", "unknown header entry 'COLOUR'"});
  scan_test::writeText(
      dir + "/n.pcd",
      "VERSION 0.7\nFIELDS x y q\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectDataError([&] { readPcd(dir + "/n.pcd", {}); }, {"lacks x, y or z"});
  scan_test::writeText(dir + "/v.pcd",
                       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA "
                       "ascii\n1 2 3\n4 5 x\n");
  expectDataError([&] { readPcd(dir + "/v.pcd", {}); }, {"v.pcd", "line 9", "'x'", "point 1"});
}

TEST(PcdFormat, EveryTruncationOfABinaryFileIsADataError) {
  const std::string dir = scan_test::scratch("pcd-cut");
  const auto pts = scan_test::samplePoints(4);
  for (const char* data : {"binary", "binary_compressed"}) {
    const std::string full = scan_test::pcdBytes(pts, data);
    for (std::size_t cut = 0; cut < full.size(); ++cut) {
      scan_test::writeBytes(dir + "/c.pcd", full.substr(0, cut));
      EXPECT_THROW(readPcd(dir + "/c.pcd", {}), strata::DataError) << data << " cut at " << cut;
    }
    scan_test::writeBytes(dir + "/c.pcd", full);
    EXPECT_EQ(readPcd(dir + "/c.pcd", {}).points.size(), pts.size());
  }
}

// ---------------------------------------------------------------------------------------- PLY

TEST(PlyFormat, RoundTripAsciiAndBinary) {
  const std::string dir = scan_test::scratch("ply");
  const auto pts = scan_test::samplePoints(500);
  for (const char* fmt : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    const std::string f = dir + "/c_" + fmt + ".ply";
    scan_test::writeBytes(f, scan_test::plyBytes(pts, fmt));
    expectSame(readPly(f, {}), pts, true, std::string(fmt) == "ascii" ? 1e-6f : 0.0f);
  }
  // An element before the vertices (skipped, with a list property) in binary.
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement camera 1\nproperty list uchar float k\n"
      "element vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  s.push_back(2);
  scan_test::put(s, 1.5f), scan_test::put(s, 2.5f);
  for (float v : {1.f, 2.f, 3.f, 4.f, 5.f, 6.f}) scan_test::put(s, v);
  scan_test::writeBytes(dir + "/cam.ply", s);
  const auto c = readPly(dir + "/cam.ply", {});
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_FLOAT_EQ(c.points[1].z, 6.f);
}

// An element before the vertices with more scalar properties than the vertex has: its values
// are read and dropped (they were once stored at the vertex's property indices, past the end of
// the vertex's values: a heap overflow that ASan reports).
TEST(PlyFormat, AWiderElementBeforeTheVerticesIsSkipped) {
  const std::string dir = scan_test::scratch("ply-wide");
  std::string s = "ply\nformat binary_little_endian 1.0\nelement camera 1\n";
  for (int i = 0; i < 12; ++i) s += "property double c" + std::to_string(i) + "\n";
  s += "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (int i = 0; i < 12; ++i) {
    const double v = 100.0 + i;
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  for (float v : {1.f, 2.f, 3.f}) scan_test::put(s, v);
  scan_test::writeBytes(dir + "/wide.ply", s);
  const auto c = readPly(dir + "/wide.ply", {});
  ASSERT_EQ(c.points.size(), 1u);
  EXPECT_FLOAT_EQ(c.points[0].x, 1.f);
  EXPECT_FLOAT_EQ(c.points[0].z, 3.f);
}

TEST(PlyFormat, TruncatedAndMalformed) {
  const std::string dir = scan_test::scratch("ply-bad");
  const auto pts = scan_test::samplePoints(50);
  const std::string full = scan_test::plyBytes(pts, "binary_little_endian");
  const std::size_t header = full.find("end_header\n") + 11;
  scan_test::writeBytes(dir + "/t.ply", full.substr(0, header + 29 * 20 + 7));
  expectDataError([&] { readPly(dir + "/t.ply", {}); },
                  {"t.ply", "truncated binary data at byte offset", "vertex 20 of 50"});
  scan_test::writeText(dir + "/f.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n");
  expectDataError([&] { readPly(dir + "/f.ply", {}); },
                  {"f.ply", "line 2", "binary_middle_endian"});
  scan_test::writeText(
      dir + "/p.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n");
  expectDataError([&] { readPly(dir + "/p.ply", {}); },
                  {"line 4", "unknown property type 'float128'"});
  scan_test::writeText(dir + "/a.ply",
                       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float "
                       "y\nproperty float z\nend_header\n1 2 3\n4 5\n");
  expectDataError([&] { readPly(dir + "/a.ply", {}); }, {"a.ply", "line 9", "vertex 1"});
  scan_test::writeText(dir + "/n.ply", "plyx\n");
  expectDataError([&] { readPly(dir + "/n.ply", {}); }, {"not a PLY file"});
}

TEST(PlyFormat, EveryTruncationBeforeTheLastVertexIsADataError) {
  const std::string dir = scan_test::scratch("ply-cut");
  const auto pts = scan_test::samplePoints(4);
  for (const char* fmt : {"binary_little_endian", "binary_big_endian"}) {
    const std::string full = scan_test::plyBytes(pts, fmt);
    const std::size_t vertexEnd = full.find("end_header\n") + 11 + 29 * pts.size();
    for (std::size_t cut = 0; cut < vertexEnd; ++cut) {
      scan_test::writeBytes(dir + "/c.ply", full.substr(0, cut));
      EXPECT_THROW(readPly(dir + "/c.ply", {}), strata::DataError) << fmt << " cut at " << cut;
    }
    scan_test::writeBytes(dir + "/c.ply", full.substr(0, vertexEnd));  // faces are not read
    EXPECT_EQ(readPly(dir + "/c.ply", {}).points.size(), pts.size());
  }
}

// ------------------------------------------------------------------------------- file lists

TEST(PointCloudFiles, FolderPatternAndFormatDetection) {
  const std::string dir = scan_test::scratch("files");
  const auto pts = scan_test::samplePoints(3);
  scan_test::writeBytes(dir + "/b.pcd", scan_test::pcdBytes(pts, "ascii"));
  scan_test::writeBytes(dir + "/a.ply", scan_test::plyBytes(pts, "ascii"));
  scan_test::writeText(dir + "/c.xyz.bz2", scan_test::bzip2Bytes("1 2 3\n"));
  scan_test::writeText(dir + "/readme.md", "not a cloud\n");
  scan_test::writeBytes(dir + "/noext", scan_test::pcdBytes(pts, "ascii"));
  const auto all = expandCloudInput(dir);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_NE(all[0].find("a.ply"), std::string::npos);
  const auto pcds = expandCloudInput(dir + "/*.pcd");
  ASSERT_EQ(pcds.size(), 1u);
  EXPECT_EQ(detectCloudFormat(dir + "/b.pcd"), CloudFormat::Pcd);
  EXPECT_EQ(detectCloudFormat(dir + "/c.xyz.bz2"), CloudFormat::Xyz);
  EXPECT_EQ(detectCloudFormat(dir + "/noext"), CloudFormat::Pcd);
  expectDataError([&] { expandCloudInput(dir + "/*.las"); }, {"no file matches"});
}
