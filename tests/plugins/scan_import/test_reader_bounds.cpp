// Sizes read from a file header (PCD WIDTH / HEIGHT / POINTS / COUNT, binary_compressed sizes,
// PLY element counts and list lengths) never size an allocation or a loop beyond the data
// present: each such file is a DataError naming the file, or is read in bounded memory and
// time. Most cases are findings of the fuzz targets (tests/fuzz), whose reproducers are kept in
// tests/fuzz/regressions/.
#include "scan_import_test_util.h"

#include "scan_import/pcd_format.h"
#include "scan_import/ply_format.h"
#include "scan_import/uos_format.h"
#include "scan_import/xyz_format.h"

#include <strata/errors.h>

#include <gtest/gtest.h>

#include <chrono>

using namespace strata::scan_import;

namespace {

class ReaderBounds : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scan_test::scratch("bounds"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) {
    const std::string path = dir_ + "/" + name;
    scan_test::writeBytes(path, bytes);
    return path;
  }

  /// Reading `path` with `read` is a DataError naming the file and containing `part`.
  template <class F>
  void expectDataError(F&& read, const std::string& path, const std::string& part) {
    try {
      read(path);
      ADD_FAILURE() << "no DataError for " << path;
    } catch (const strata::DataError& e) {
      EXPECT_EQ(e.source(), path);
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }

  std::string dir_;
};

ScanData pcd(const std::string& path) { return readPcd(path, CloudReadOptions{}); }
ScanData ply(const std::string& path) { return readPly(path, CloudReadOptions{}); }

std::string pcdHeader(const std::string& fields, const std::string& size, const std::string& type,
                      const std::string& count, const std::string& points,
                      const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " +
         count + "\nWIDTH " + points + "\nHEIGHT 1\nPOINTS " + points + "\nDATA " + data + "\n";
}

}  // namespace

TEST_F(ReaderBounds, PcdFieldCountZeroIsRejected) {
  // x with COUNT 0 has no bytes in a record: its value was read from the next field's (or past
  // the record buffer's end: a heap overflow under ASan).
  const std::string text =
      pcdHeader("y z x", "4 4 4", "F F F", "1 1 0", "2", "binary") + std::string(16, '\0');
  expectDataError(pcd, write("count0.pcd", text), "field count 0");
  expectDataError(pcd,
                  write("count0_ascii.pcd",
                        pcdHeader("x y z", "4 4 4", "F F F", "0 1 1", "1", "ascii") + "1 2\n"),
                  "field count 0");
}

TEST_F(ReaderBounds, PcdRecordSizeIsBounded) {
  // 3 x 8 x 100,000,000 bytes per point: the 4096-point read buffer would take 9.8 TB.
  expectDataError(pcd,
                  write("record.pcd", pcdHeader("x y z", "8 8 8", "F F F",
                                                "100000000 100000000 100000000", "10", "binary")),
                  "point record of 2400000000 bytes");
}

TEST_F(ReaderBounds, PcdDeclaredPointsDoNotSizeTheReservation) {
  // WIDTH x HEIGHT = 4e9 x 4e9 points of 12 bytes (no POINTS line): reserving them failed
  // (std::length_error, exit 1).
  std::string text = pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", "4000000000", "binary");
  text.replace(text.find("HEIGHT 1"), 8, "HEIGHT 4000000000");
  text.erase(text.find("POINTS 4000000000\n"), 18);
  expectDataError(pcd, write("points.pcd", text), "more data than any file holds");
  // 4e9 points of which the file holds 2: truncated, in the memory of 2 points.
  const std::string shortData =
      pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", "4000000000", "binary") + std::string(24, '\0');
  expectDataError(pcd, write("short.pcd", shortData), "point 2 of 4000000000 is incomplete");
  expectDataError(
      pcd,
      write("short_ascii.pcd",
            pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", "4000000000", "ascii") + "1 2 3\n"),
      "truncated: 1 point lines");
}

TEST_F(ReaderBounds, PcdCompressedSizesAreBoundedByTheData) {
  auto compressed = [](std::uint32_t packed, std::uint32_t raw, const std::string& body) {
    std::string s = pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", std::to_string(raw / 12),
                              "binary_compressed");
    scan_test::put(s, packed);
    scan_test::put(s, raw);
    return s + body;
  };
  // A compressed size of 4 GiB with 10 bytes present: truncated, without a 4 GiB buffer.
  expectDataError(pcd, write("packed.pcd", compressed(0xFFFFFFF0u, 1200, std::string(10, '\1'))),
                  "10 of 4294967280 compressed bytes");
  // 12 compressed bytes cannot hold 1,200,000,000 bytes (LZF expands at most 88 times).
  expectDataError(pcd, write("ratio.pcd", compressed(12, 1200000000u, std::string(12, '\1'))),
                  "LZF expands at most 88 times");
}

TEST_F(ReaderBounds, PlyElementCountsAreBounded) {
  const std::string header = "ply\nformat binary_little_endian 1.0\n";
  const std::string vertex = "property float x\nproperty float y\nproperty float z\n";
  // A count beyond 2^53 (converting 1e300 to size_t was undefined behaviour).
  expectDataError(ply,
                  write("huge.ply", header + "element vertex 1e300\n" + vertex + "end_header\n"),
                  "expected 'element <name> <count>'");
  // A vertex count far beyond the data: truncated, in the memory of what was read.
  expectDataError(ply,
                  write("short.ply", header + "element vertex 4000000000000\n" + vertex +
                                         "end_header\n" + std::string(12, '\0')),
                  "vertex 1 of 4000000000000 is incomplete");
}

TEST_F(ReaderBounds, PlyElementWithoutPropertiesTakesNoTime) {
  // 10^15 instances of zero bytes before the vertices: once a loop of 10^15 empty iterations.
  std::string text =
      "ply\nformat binary_little_endian 1.0\nelement empty 1000000000000000\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n";
  for (float v : {1.0f, 2.0f, 3.0f}) scan_test::put(text, v);
  const auto start = std::chrono::steady_clock::now();
  const ScanData scan = ply(write("empty.ply", text));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  ASSERT_EQ(scan.points.size(), 1u);
}

TEST_F(ReaderBounds, PlyListLengthsAreCheckedAndSkippedInBoundedMemory) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement face 1\n"
      "property list int int vertex_indices\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  std::string negative = header;
  scan_test::put(negative, std::int32_t{-5});
  expectDataError(ply, write("negative.ply", negative), "has length -5");
  // A list of 2^31 - 1 ints (8 GiB) with 8 bytes present: truncated, without the 8 GiB buffer.
  std::string huge = header;
  scan_test::put(huge, std::int32_t{0x7FFFFFFF});
  huge += std::string(8, '\0');
  expectDataError(ply, write("list.ply", huge), "list 'vertex_indices' of face 0");
  // ASCII: a list length beyond the line (a length of 1e300 was converted to size_t).
  expectDataError(ply,
                  write("ascii.ply",
                        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                        "property float y\nproperty float z\nproperty list uchar int idx\n"
                        "end_header\n1 2 3 1e300 4\n"),
                  "bad list length");
}

// The uos mutant: four values replaced by nan, -inf, 1e308 and 99999999999999999999.
// NaN and infinities are no-return markers (kept, dropped later); the finite absurd values once
// reached virtual_scans, whose buckets they sized (std::bad_alloc, exit 1). They are data errors
// naming the file and the line.
TEST_F(ReaderBounds, AbsurdCoordinatesAreDataErrorsNamingTheLine) {
  auto uos = [](const std::string& path) { return readUosScan(path, UosReadOptions{}); };
  const ScanData kept = uos(write("markers.3d", "100 20 300\nnan 20 300\n100 -inf 300\n"));
  EXPECT_EQ(kept.points.size(), 3u);
  expectDataError(uos, write("nines.3d", "100 20 300\n99999999999999999999 -40.39 112.47\n"),
                  "line 2: a coordinate of");
  expectDataError(uos, write("e308.3d", "100 20 300\n100 20 300\n95.09 1e308 63.38\n"),
                  "line 3: a coordinate of 1e+306 m");
  auto xyz = [](const std::string& path) {
    XyzReader r(path, XyzOptions{});
    XyzChunk c;
    while (r.next(c)) {
    }
  };
  expectDataError(xyz, write("far.xyz", "1 2 3\n# far\n1 2 3e9\n"), "line 3: a coordinate");
  expectDataError(pcd,
                  write("far.pcd", pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", "2", "ascii") +
                                       "1 2 3\n1 2e30 3\n"),
                  "point 1 (line 11): a coordinate of 2e+30 m");
  expectDataError(ply,
                  write("far.ply",
                        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n-5e8 0 0\n"),
                  "vertex 0 (line 8): a coordinate of -5e+08 m");
}
