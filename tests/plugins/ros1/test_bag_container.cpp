// The bag reader against Debian's rosbag_storage: bags written by rosbag::Bag (through BagSink)
// in all three chunk compressions read back message for message, and the messages decode like
// roscpp's own deserializer decodes them; damaged copies (truncated anywhere, a flipped byte in
// a compressed chunk, no index) give every message before the damage and then a DataError.
#include "recording_damage.h"
#include "ros1/bag_reader.h"
#include "ros1/bag_writer.h"
#include "ros1/ros1_types.h"

#include <strata/errors.h>
#include <strata/rosmsg/codec.h>
#include <strata/testing.h>

#include <nav_msgs/OccupancyGrid.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

using namespace strata;
using namespace strata::rosmsg;
namespace fs = std::filesystem;

namespace {

struct Written {
  std::string topic;
  Time time;
  std::vector<std::uint8_t> bytes;
};

LaserScan scanAt(int i) {
  LaserScan s;
  s.header.seq = static_cast<std::uint32_t>(i);
  s.header.stamp = {1600000000 + i / 10, static_cast<std::uint32_t>((i % 10) * 100000000)};
  s.header.frameId = "laser";
  s.angleMin = -1.5f, s.angleMax = 1.5f, s.angleIncrement = 3.0f / 99;
  s.rangeMin = 0.1f, s.rangeMax = 20.f;
  for (int k = 0; k < 100; ++k)
    s.ranges.push_back(1.0f + 0.01f * static_cast<float>((i * 7 + k) % 300));
  return s;
}

/// A bag of `n` scans, odometry and tf, written by rosbag::Bag; returns what was written.
std::vector<Written> writeBag(const std::string& path, ChunkCompression c, int n) {
  std::vector<Written> out;
  ros1::BagSink sink(path, c, 4096);
  for (int i = 0; i < n; ++i) {
    const LaserScan s = scanAt(i);
    out.push_back({"/scan", s.header.stamp, encode(Encoding::Ros1, s)});
    Odometry o;
    o.header = s.header;
    o.header.frameId = "odom";
    o.childFrameId = "base_link";
    o.pose.pose.position.x = 0.1 * i;
    out.push_back({"/odom", s.header.stamp, encode(Encoding::Ros1, o)});
    if (i % 5 == 0) {
      TFMessage tf;
      tf.transforms.resize(1);
      tf.transforms[0].header = o.header;
      tf.transforms[0].childFrameId = "base_link";
      out.push_back({"/tf", s.header.stamp, encode(Encoding::Ros1, tf)});
    }
  }
  for (const auto& w : out)
    sink.write(w.topic,
               w.topic == "/scan"   ? MessageType::LaserScan
               : w.topic == "/odom" ? MessageType::Odometry
                                    : MessageType::TFMessage,
               w.time, w.bytes, false);
  sink.commit();
  return out;
}

std::unique_ptr<ros1::BagReader> open(const std::string& path) {
  return std::make_unique<ros1::BagReader>(ByteInput::file(path), ros1::decodedMd5);
}

std::vector<std::uint8_t> bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

double toSecondsOf(const Time& t) {
  return ros::Time(static_cast<std::uint32_t>(t.sec), t.nsec).toSec();
}

/// Reads until the end or a DataError; returns the messages read and the error text.
std::pair<std::size_t, std::string> drain(MessageSource& r) {
  RawMessage m;
  std::size_t n = 0;
  try {
    while (r.next(m)) {
      EXPECT_EQ(m.index, n);
      ++n;
    }
  } catch (const DataError& e) {
    EXPECT_EQ(e.record(), n) << e.what();
    return {n, e.what()};
  }
  return {n, ""};
}

class BagContainer : public ::testing::TestWithParam<ChunkCompression> {
 protected:
  void SetUp() override { dir_ = strata::testing::makeTempFolder("strata-bag"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

}  // namespace

TEST_P(BagContainer, ReadsWhatRosbagWroteLikeRosbagReadsIt) {
  const std::string path = dir_ + "/t.bag";
  const auto written = writeBag(path, GetParam(), 300);
  auto reader = open(path);
  ASSERT_TRUE(reader->indexed()) << reader->indexProblem();
  ASSERT_EQ(reader->connections().size(), 3u);
  EXPECT_EQ(reader->connections()[0].topic, "/scan");
  EXPECT_EQ(reader->connections()[0].type, "sensor_msgs/LaserScan");
  EXPECT_EQ(*reader->connections()[0].count, 300u);
  EXPECT_EQ(*reader->connections()[2].count, 60u);
  EXPECT_TRUE(reader->connections()[0].definitionProblem.empty());

  // Ours in file order, exactly as written.
  std::vector<std::tuple<double, std::string, std::vector<std::uint8_t>>> ours, theirs;
  RawMessage m;
  std::size_t n = 0;
  while (reader->next(m)) {
    ASSERT_LT(n, written.size());
    const auto& c = reader->connections()[m.connection];
    EXPECT_EQ(c.topic, written[n].topic);
    EXPECT_EQ(m.recordTime, written[n].time);
    ASSERT_EQ(std::vector<std::uint8_t>(m.data, m.data + m.size), written[n].bytes) << n;
    ours.emplace_back(toSecondsOf(m.recordTime), c.topic, written[n].bytes);
    ++n;
  }
  EXPECT_EQ(n, written.size());
  // rosbag's own view (time order; equal times in no particular order): the same messages.
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  for (const rosbag::MessageInstance& it : rosbag::View(bag)) {
    std::vector<std::uint8_t> data(it.size());
    ros::serialization::OStream out(data.data(), static_cast<std::uint32_t>(data.size()));
    it.write(out);
    theirs.emplace_back(it.getTime().toSec(), it.getTopic(), data);
    if (it.getTopic() == "/scan") {
      // Strata's ROS 1 decoder and roscpp's deserializer agree field by field.
      const auto ref = it.instantiate<sensor_msgs::LaserScan>();
      ASSERT_TRUE(ref);
      LaserScan s;
      decode(Encoding::Ros1, data.data(), data.size(), s);
      EXPECT_EQ(s.header.seq, ref->header.seq);
      EXPECT_EQ(s.header.frameId, ref->header.frame_id);
      EXPECT_EQ(s.header.stamp.nsec, ref->header.stamp.nsec);
      EXPECT_EQ(s.angleIncrement, ref->angle_increment);
      EXPECT_EQ(s.ranges, ref->ranges);
    }
  }
  std::sort(ours.begin(), ours.end());
  std::sort(theirs.begin(), theirs.end());
  EXPECT_TRUE(ours == theirs);
  EXPECT_DOUBLE_EQ(reader->progress(), 1.0);
  const InputSummary s = reader->describeContainer();
  EXPECT_EQ(s.format, "ROS 1 bag 2.0");
  ASSERT_EQ(s.streams.size(), 3u);
  EXPECT_NEAR(*s.streams[0].first, 1600000000.0, 1e-9);
  EXPECT_NEAR(*s.streams[0].last, 1600000029.9, 1e-6);
}

TEST_P(BagContainer, TruncatedAnywhereGivesEverythingBeforeThenADataError) {
  const std::string path = dir_ + "/t.bag";
  const auto written = writeBag(path, GetParam(), 120);
  const auto bytes = bytesOf(path);
  std::size_t previous = 0;
  // Cut at many places, from inside the first chunk to inside the index section.
  for (std::size_t cut = 4200; cut < bytes.size(); cut += 997) {
    auto reader =
        std::make_unique<ros1::BagReader>(ByteInput::memory(bytes.data(), cut), ros1::decodedMd5);
    EXPECT_FALSE(reader->indexed());
    const auto [n, error] = drain(*reader);
    EXPECT_LE(n, written.size());
    EXPECT_GE(n + 20, previous) << "cut at " << cut;  // later cuts keep (nearly) as much
    previous = std::max(previous, n);
    EXPECT_FALSE(error.empty()) << "cut at " << cut;  // no index: always damage
  }
  EXPECT_EQ(previous, written.size());  // a cut in the index section keeps every message
}

TEST_P(BagContainer, UnindexedBagIsReadFromItsChunks) {
  const std::string path = dir_ + "/t.bag";
  const auto written = writeBag(path, GetParam(), 50);
  auto bytes = bytesOf(path);
  // index_pos lives in the bag header record: find it and zero it (an unclosed recording).
  const std::string key = "index_pos=";
  auto at = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  ASSERT_NE(at, bytes.end());
  std::fill(at + key.size(), at + key.size() + 8, 0);
  ros1::BagReader reader(ByteInput::memory(bytes.data(), bytes.size()), ros1::decodedMd5);
  EXPECT_FALSE(reader.indexed());
  EXPECT_NE(reader.indexProblem().find("index_pos is 0"), std::string::npos);
  const auto [n, error] = drain(reader);
  EXPECT_EQ(n, written.size());  // every message, then the missing index as damage
  EXPECT_NE(error.find("no usable index"), std::string::npos) << error;
  EXPECT_EQ(reader.connections().size(), 3u);
}

INSTANTIATE_TEST_SUITE_P(Compressions, BagContainer,
                         ::testing::Values(ChunkCompression::None, ChunkCompression::Bz2,
                                           ChunkCompression::Lz4),
                         [](const auto& info) { return std::string(compressionName(info.param)); });

TEST(BagContainerDamage, CorruptCompressedChunkIsADataError) {
  const std::string dir = strata::testing::makeTempFolder("strata-bag");
  for (ChunkCompression c : {ChunkCompression::Bz2, ChunkCompression::Lz4}) {
    const std::string path = dir + "/c.bag";
    writeBag(path, c, 80);
    auto bytes = bytesOf(path);
    // Flip bytes in the middle of the second chunk's data.
    const std::string key = std::string("compression=") + compressionName(c);
    auto first = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
    auto second = std::search(first + 1, bytes.end(), key.begin(), key.end());
    ASSERT_NE(second, bytes.end());
    for (int k = 0; k < 40; ++k) second[200 + k] ^= 0x5A;
    ros1::BagReader reader(ByteInput::memory(bytes.data(), bytes.size()), ros1::decodedMd5);
    const auto [n, error] = drain(reader);
    EXPECT_GT(n, 0u) << compressionName(c);
    EXPECT_NE(error.find("chunk at byte"), std::string::npos) << error;
  }
  fs::remove_all(dir);
}

TEST(BagContainerDamage, NotABagAndOldFormats) {
  const std::string text = "hello, this is not a bag at all";
  EXPECT_THROW(ros1::BagReader(ByteInput::memory(reinterpret_cast<const std::uint8_t*>(text.data()),
                                                 text.size()),
                               ros1::decodedMd5),
               DataError);
  const std::string v12 = "#ROSBAG V1.2\n" + std::string(100, '\0');
  try {
    ros1::BagReader(
        ByteInput::memory(reinterpret_cast<const std::uint8_t*>(v12.data()), v12.size()),
        ros1::decodedMd5);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("1.2"), std::string::npos) << e.what();
  }
}

// A fuzz_bag finding (tests/fuzz/regressions/bag): a record with a 0-byte header at the index
// position made the memory input copy 0 bytes into an empty vector's null data (memcpy with a
// null argument: undefined behaviour, reported by UBSan in the sanitizer job).
TEST(BagContainerDamage, RecordWithAnEmptyHeaderIsADataErrorOrSkipped) {
  const std::vector<std::uint8_t> none;
  EXPECT_EQ(ByteInput::memory(none.data(), 0)->read(0, 0, nullptr), 0u);
  const std::uint8_t some[4] = {1, 2, 3, 4};
  EXPECT_EQ(ByteInput::memory(some, 4)->read(1, 0, nullptr), 0u);
  const std::string dir = strata::testing::makeTempFolder("strata-bag");
  writeBag(dir + "/b.bag", ChunkCompression::None, 20);
  std::ifstream in(dir + "/b.bag", std::ios::binary);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
  const std::string key = "index_pos=";
  const auto at = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  ASSERT_NE(at, bytes.end());
  std::uint64_t indexPos = 0;
  std::memcpy(&indexPos, &*(at + static_cast<std::ptrdiff_t>(key.size())), 8);
  ASSERT_LT(indexPos + 4, bytes.size());
  std::memset(bytes.data() + indexPos, 0, 4);  // the index's first record: a 0-byte header
  try {
    ros1::BagReader reader(ByteInput::memory(bytes.data(), bytes.size()), ros1::decodedMd5);
    EXPECT_FALSE(reader.indexed());  // the index is unusable: the chunks are read instead
    const auto [n, error] = drain(reader);
    EXPECT_GT(n, 0u) << error;
  } catch (const DataError&) {
  }
  fs::remove_all(dir);
}

// A fuzz_bag finding: a chunk whose record declares more data than the file holds was bounded by
// that declared length, so a 48 KB file could make the reader allocate 512 MiB for the chunk's
// uncompressed size. The bound is on the bytes present: a DataError before allocating.
TEST(BagContainerDamage, ChunkSizeIsBoundedByTheBytesPresent) {
  const std::string dir = strata::testing::makeTempFolder("strata-bag");
  writeBag(dir + "/b.bag", ChunkCompression::Bz2, 20);
  std::ifstream in(dir + "/b.bag", std::ios::binary);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
  auto u32At = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  std::size_t pos = 13;  // after "#ROSBAG V2.0\n": the bag header record, then the first chunk
  pos += 4 + u32At(pos);
  pos += 4 + u32At(pos);
  const std::size_t header = pos + 4, headerLength = u32At(pos);
  const std::string key = "size=";
  const auto field = std::search(bytes.begin() + static_cast<std::ptrdiff_t>(header),
                                 bytes.begin() + static_cast<std::ptrdiff_t>(header + headerLength),
                                 key.begin(), key.end());
  ASSERT_NE(field, bytes.begin() + static_cast<std::ptrdiff_t>(header + headerLength));
  const std::uint32_t uncompressed = 512u << 20, declaredData = 600000;
  std::memcpy(&*(field + static_cast<std::ptrdiff_t>(key.size())), &uncompressed, 4);
  std::memcpy(bytes.data() + header + headerLength, &declaredData, 4);
  ASSERT_LT(bytes.size(), declaredData);
  try {
    ros1::BagReader reader(ByteInput::memory(bytes.data(), bytes.size()), ros1::decodedMd5);
    const auto [n, error] = drain(reader);
    EXPECT_NE(error.find("uncompressed bytes for"), std::string::npos) << error;
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("uncompressed bytes for"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(BagContainerDamage, ForeignDefinitionIsFlagged) {
  const std::string dir = strata::testing::makeTempFolder("strata-bag");
  const std::string path = dir + "/m.bag";
  writeBag(path, ChunkCompression::None, 5);
  auto bytes = bytesOf(path);
  const std::string md5 = ros1::ros1Type(MessageType::LaserScan).md5sum;
  for (auto at = std::search(bytes.begin(), bytes.end(), md5.begin(), md5.end()); at != bytes.end();
       at = std::search(at + 1, bytes.end(), md5.begin(), md5.end()))
    *at = *at == '0' ? '1' : '0';
  ros1::BagReader reader(ByteInput::memory(bytes.data(), bytes.size()), ros1::decodedMd5);
  EXPECT_NE(reader.connections()[0].definitionProblem.find("MD5"), std::string::npos);
  fs::remove_all(dir);
}

TEST(BagContainerReal, ObstacleDetectorBag) {
  const std::string path =
      std::string(STRATA_SHARED_DATASETS) + "/rosbag/obstacle_detector_scans_demo.bag";
  if (!fs::exists(path)) GTEST_SKIP() << "no shared data set at " << path;
  auto reader = open(path);
  ASSERT_TRUE(reader->indexed());
  ASSERT_EQ(reader->connections().size(), 2u);
  const auto [n, error] = drain(*reader);
  EXPECT_EQ(n, 661u);
  EXPECT_EQ(error, "");
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  EXPECT_EQ(rosbag::View(bag).size(), 661u);
}

TEST(BagContainerGrid, GridsAreWrittenThroughRos1bridge) {
  const std::string dir = strata::testing::makeTempFolder("strata-bag");
  const std::string path = dir + "/grid.bag";
  mrpt::maps::COccupancyGridMap2D grid(-1, 1, -2, 2, 0.5);  // 4 x 8 cells
  grid.setCell(0, 0, 0.0f);                                 // occupied
  grid.setCell(1, 0, 1.0f);                                 // free
  {
    ros1::BagSink sink(path, ChunkCompression::Lz4);
    Header h;
    h.stamp = {1700000000, 0};
    h.frameId = "map";
    ASSERT_TRUE(sink.writeGrid("/map", grid, h));
    sink.commit();
  }
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  ASSERT_EQ(view.size(), 1u);
  const auto ref = view.begin()->instantiate<nav_msgs::OccupancyGrid>();
  ASSERT_TRUE(ref);
  EXPECT_EQ(ref->info.width, 4u);
  EXPECT_EQ(ref->info.height, 8u);
  EXPECT_EQ(ref->header.frame_id, "map");
  EXPECT_EQ(ref->data[0], 100);  // MRPT's occupied cell
  EXPECT_EQ(ref->data[1], 0);    // free
  EXPECT_EQ(ref->data[2], -1);   // never observed
  // Strata's own decoder reads what ros1bridge and roscpp wrote.
  auto reader = open(path);
  RawMessage m;
  ASSERT_TRUE(reader->next(m));
  OccupancyGrid g;
  decode(Encoding::Ros1, m.data, m.size, g);
  EXPECT_EQ(g.info.resolution, 0.5f);
  EXPECT_EQ(g.data, std::vector<std::int8_t>(ref->data.begin(), ref->data.end()));
  fs::remove_all(dir);
}

TEST(BagContainerDamage, RandomDamageIsAlwaysADataError) {
  const std::string dir = strata::testing::makeTempFolder("strata-bag");
  for (ChunkCompression c : {ChunkCompression::None, ChunkCompression::Lz4}) {
    const std::string path = dir + "/r.bag";
    writeBag(path, c, 40);
    const auto clean = bytesOf(path);
    strata::test::expectDamageIsDataError(
        clean,
        [](const std::uint8_t* p, std::size_t n) {
          return std::make_unique<ros1::BagReader>(ByteInput::memory(p, n), ros1::decodedMd5);
        },
        400, 17u + static_cast<unsigned>(c));
  }
  fs::remove_all(dir);
}
