// The MCAP reader on what McapSink writes (all three compressions) and on layouts the
// specification allows and other writers produce (no summary, messages outside chunks,
// attachments, metadata and unknown opcodes on the way); damaged copies (truncated anywhere, a
// chunk that fails its CRC, a summary that fails its CRC) give every message before the damage
// and then a DataError, or are read from their data section.
#include "mcap/mcap_file_writer.h"
#include "mcap/mcap_reader.h"
#include "mcap/mcap_records.h"
#include "mcap/ros2_definitions.h"
#include "recording_damage.h"

#include <strata/errors.h>
#include <strata/rosmsg/codec.h>
#include <strata/testing.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace strata;
using namespace strata::rosmsg;
namespace fs = std::filesystem;

namespace {

struct Sent {
  std::string topic;
  std::vector<std::uint8_t> bytes;
};

LaserScan scanAt(int i) {
  LaserScan s;
  s.header.stamp = {1700000000 + i / 10, static_cast<std::uint32_t>((i % 10) * 100000000)};
  s.header.frameId = "laser";
  s.angleMin = -1, s.angleMax = 1, s.angleIncrement = 0.02f;
  s.rangeMax = 30;
  for (int k = 0; k < 101; ++k) s.ranges.push_back(1.0f + 0.001f * static_cast<float>(i * k % 997));
  return s;
}

std::vector<Sent> writeMcap(const std::string& path, ChunkCompression c, int n) {
  std::vector<Sent> out;
  mcap::McapSink sink(path, c, 8192);
  for (int i = 0; i < n; ++i) {
    const LaserScan s = scanAt(i);
    out.push_back({"/scan", encode(Encoding::Cdr, s)});
    sink.write("/scan", MessageType::LaserScan, s.header.stamp, out.back().bytes, false);
    Odometry o;
    o.header = s.header;
    o.pose.pose.position.x = i;
    out.push_back({"/odom", encode(Encoding::Cdr, o)});
    sink.write("/odom", MessageType::Odometry, s.header.stamp, out.back().bytes, false);
  }
  sink.commit();
  return out;
}

std::vector<std::uint8_t> bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::pair<std::size_t, std::string> drain(MessageSource& r, std::vector<Sent>* got = nullptr) {
  RawMessage m;
  std::size_t n = 0;
  try {
    while (r.next(m)) {
      EXPECT_EQ(m.index, n);
      if (got) got->push_back({r.connections()[m.connection].topic, {m.data, m.data + m.size}});
      ++n;
    }
  } catch (const DataError& e) {
    EXPECT_EQ(e.record(), n) << e.what();
    return {n, e.what()};
  }
  return {n, ""};
}

std::unique_ptr<mcap::McapReader> reader(const std::vector<std::uint8_t>& b) {
  return std::make_unique<mcap::McapReader>(ByteInput::memory(b.data(), b.size()));
}

/// An MCAP file built record by record (the layouts other writers produce).
class Builder {
 public:
  Builder() {
    out_.assign(mcap::kMagic, mcap::kMagic + 8);
    std::vector<std::uint8_t> h;
    mcap::FieldWriter w(h);
    w.string("ros2");
    w.string("test");
    mcap::appendRecord(out_, mcap::kHeader, h);
  }
  void schema(std::uint16_t id, MessageType t, const std::string& text) {
    std::vector<std::uint8_t> c;
    mcap::FieldWriter w(c);
    w.u16(id);
    w.string(ros2Name(t));
    w.string("ros2msg");
    w.bytes32(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
    mcap::appendRecord(out_, mcap::kSchema, c);
  }
  void channel(std::uint16_t id, std::uint16_t schema, const std::string& topic) {
    std::vector<std::uint8_t> c;
    mcap::FieldWriter w(c);
    w.u16(id);
    w.u16(schema);
    w.string(topic);
    w.string("cdr");
    w.stringMap({});
    mcap::appendRecord(out_, mcap::kChannel, c);
  }
  void message(std::uint16_t channel, std::uint64_t t, const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> c;
    mcap::FieldWriter w(c);
    w.u16(channel);
    w.u32(0);
    w.u64(t);
    w.u64(t);
    w.raw(data.data(), data.size());
    mcap::appendRecord(out_, mcap::kMessage, c);
  }
  void record(std::uint8_t op, std::size_t size) {
    mcap::appendRecord(out_, op, std::vector<std::uint8_t>(size, 0x42));
  }
  std::vector<std::uint8_t> finish() {
    std::vector<std::uint8_t> c(4, 0);
    mcap::appendRecord(out_, mcap::kDataEnd, c);
    std::vector<std::uint8_t> f;
    mcap::FieldWriter w(f);
    w.u64(0), w.u64(0), w.u32(0);  // no summary
    mcap::appendRecord(out_, mcap::kFooter, f);
    out_.insert(out_.end(), mcap::kMagic, mcap::kMagic + 8);
    return out_;
  }

 private:
  std::vector<std::uint8_t> out_;
};

class McapContainer : public ::testing::TestWithParam<ChunkCompression> {
 protected:
  void SetUp() override { dir_ = strata::testing::makeTempFolder("strata-mcap"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

}  // namespace

TEST_P(McapContainer, ReadsWhatTheSinkWrote) {
  const std::string path = dir_ + "/t.mcap";
  const auto sent = writeMcap(path, GetParam(), 200);
  mcap::McapReader r(ByteInput::file(path));
  ASSERT_TRUE(r.indexed()) << r.summaryProblem();
  ASSERT_EQ(r.connections().size(), 2u);
  EXPECT_EQ(r.connections()[0].type, "sensor_msgs/msg/LaserScan");
  EXPECT_EQ(*r.connections()[0].encoding, Encoding::Cdr);
  EXPECT_EQ(*r.connections()[0].count, 200u);
  EXPECT_EQ(r.connections()[0].definitionProblem, "");
  std::vector<Sent> got;
  const auto [n, error] = drain(r, &got);
  EXPECT_EQ(error, "");
  ASSERT_EQ(n, sent.size());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(got[i].topic, sent[i].topic);
    ASSERT_EQ(got[i].bytes, sent[i].bytes) << i;
  }
  const InputSummary s = r.describeContainer();
  EXPECT_EQ(s.format, "MCAP");
  ASSERT_EQ(s.streams.size(), 2u);
  EXPECT_NEAR(*s.streams[0].first, 1700000000.0, 1e-9);
  EXPECT_NEAR(*s.streams[0].last, 1700000019.9, 1e-6);
  EXPECT_EQ(r.stats().profile, "ros2");
}

TEST_P(McapContainer, TruncatedAnywhereGivesEverythingBeforeThenADataError) {
  const std::string path = dir_ + "/t.mcap";
  const auto sent = writeMcap(path, GetParam(), 80);
  const auto bytes = bytesOf(path);
  std::size_t best = 0;
  for (std::size_t cut = 64; cut < bytes.size(); cut += 613) {  // after the header record
    auto r = std::make_unique<mcap::McapReader>(ByteInput::memory(bytes.data(), cut));
    EXPECT_FALSE(r->indexed());
    const auto [n, error] = drain(*r);
    EXPECT_FALSE(error.empty()) << "cut at " << cut;  // no footer: the recording was cut off
    EXPECT_LE(n, sent.size());
    best = std::max(best, n);
  }
  EXPECT_EQ(best, sent.size());  // a cut in the summary keeps every message
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapContainer,
                         ::testing::Values(ChunkCompression::None, ChunkCompression::Lz4,
                                           ChunkCompression::Zstd),
                         [](const auto& info) { return std::string(compressionName(info.param)); });

TEST(McapLayouts, NoSummaryMessagesOutsideChunksAndRecordsToSkip) {
  Builder b;
  b.schema(1, MessageType::LaserScan, mcap::ros2Schema(MessageType::LaserScan));
  b.record(mcap::kAttachment, 30);
  b.channel(7, 1, "/scan");
  b.record(0x80, 12);  // an extension's record
  for (int i = 0; i < 5; ++i) b.message(7, 1000 + i, encode(Encoding::Cdr, scanAt(i)));
  b.record(mcap::kMetadata, 8);
  const auto bytes = b.finish();
  auto r = reader(bytes);
  EXPECT_FALSE(r->indexed());
  EXPECT_EQ(r->summaryProblem(), "none");
  const auto [n, error] = drain(*r);
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(error, "");
  EXPECT_EQ(r->stats().skippedRecords, 3u);
}

TEST(McapLayouts, ForeignSchemaUnknownChannelAndNotMcap) {
  Builder b;
  b.schema(1, MessageType::LaserScan, "std_msgs/Header header\nfloat64 angle_min\n");
  b.channel(1, 1, "/scan");
  b.message(1, 5, encode(Encoding::Cdr, scanAt(0)));
  b.message(9, 6, encode(Encoding::Cdr, scanAt(1)));  // channel 9 was never defined
  const auto bytes = b.finish();
  auto r = reader(bytes);
  EXPECT_TRUE(r->connections().empty());  // no summary: channels are learnt while reading
  const auto [n, error] = drain(*r);
  EXPECT_EQ(n, 1u);
  ASSERT_EQ(r->connections().size(), 1u);
  EXPECT_NE(r->connections()[0].definitionProblem.find("not those of the sensor_msgs/LaserScan"),
            std::string::npos)
      << r->connections()[0].definitionProblem;
  EXPECT_NE(error.find("channel 9, which no channel record before it defines"), std::string::npos)
      << error;
  const std::string text = "not an mcap file at all";
  EXPECT_THROW(mcap::McapReader(ByteInput::memory(
                   reinterpret_cast<const std::uint8_t*>(text.data()), text.size())),
               DataError);
}

TEST(McapDamage, ChunkCrcAndSummaryCrc) {
  const std::string dir = strata::testing::makeTempFolder("strata-mcap");
  const std::string path = dir + "/c.mcap";
  const auto sent = writeMcap(path, ChunkCompression::None, 60);
  const auto clean = bytesOf(path);
  {  // a flipped byte inside the second chunk's records: its CRC fails, the first chunk stays
    auto bytes = clean;
    std::size_t chunks = 0, at = 0;
    for (std::size_t i = 8; i + 9 < bytes.size();) {
      std::uint64_t len;
      std::memcpy(&len, &bytes[i + 1], 8);
      if (bytes[i] == mcap::kChunk && ++chunks == 2) at = i + 200;
      i += 9 + static_cast<std::size_t>(len);
      if (bytes[i - 9 - len] == mcap::kDataEnd) break;
    }
    ASSERT_GT(at, 0u);
    bytes[at] ^= 0xFF;
    auto r = reader(bytes);
    const auto [n, error] = drain(*r);
    EXPECT_GT(n, 0u);
    EXPECT_LT(n, sent.size());
    EXPECT_NE(error.find("do not match their CRC"), std::string::npos) << error;
  }
  {  // a damaged summary is ignored: the data section is read as it is
    auto bytes = clean;
    bytes[bytes.size() - 8 - 29 - 40] ^= 0xFF;  // inside the summary offset section
    auto r = reader(bytes);
    EXPECT_FALSE(r->indexed());
    EXPECT_NE(r->summaryProblem().find("CRC"), std::string::npos) << r->summaryProblem();
    const auto [n, error] = drain(*r);
    EXPECT_EQ(n, sent.size());
    EXPECT_EQ(error, "");
  }
  fs::remove_all(dir);
}

TEST(McapSchemas, Ros2SchemasListTheirDependencies) {
  const std::string& s = mcap::ros2Schema(MessageType::PointCloud2);
  EXPECT_NE(s.find("\nMSG: sensor_msgs/PointField\n"), std::string::npos);
  EXPECT_NE(s.find("\nMSG: std_msgs/Header\n"), std::string::npos);
  EXPECT_NE(s.find("\nMSG: builtin_interfaces/Time\n"), std::string::npos);
  for (MessageType t : allMessageTypes())
    EXPECT_EQ(mcap::ros2SchemaProblem(t, mcap::ros2Schema(t)), "") << ros1Name(t);
  // rosbag2's style: "pkg/msg/Type" names, comments, constants.
  EXPECT_EQ(
      mcap::ros2SchemaProblem(MessageType::Path,
                              "# a path\nstd_msgs/msg/Header header  # where\n"
                              "uint8 SOME_CONSTANT=3\ngeometry_msgs/msg/PoseStamped[] poses\n"),
      "");
}

TEST(McapDamage, RandomDamageIsAlwaysADataError) {
  const std::string dir = strata::testing::makeTempFolder("strata-mcap");
  for (ChunkCompression c : {ChunkCompression::None, ChunkCompression::Zstd}) {
    const std::string path = dir + "/r.mcap";
    writeMcap(path, c, 40);
    strata::test::expectDamageIsDataError(
        bytesOf(path),
        [](const std::uint8_t* p, std::size_t n) {
          return std::make_unique<mcap::McapReader>(ByteInput::memory(p, n));
        },
        400, 23u + static_cast<unsigned>(c));
  }
  fs::remove_all(dir);
}
