#include "bag_reader.h"

#include <strata/errors.h>
#include <strata/rosmsg/conversions.h>

#include <algorithm>
#include <cstring>

namespace strata::ros1 {

namespace {

constexpr std::uint64_t kMaxHeaderBytes = 64u << 20;  // connection headers hold definitions
constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;  // uncompressed
constexpr std::uint64_t kMaxCompressionRatio = 1024;  // bzip2 of zeros reaches several hundred

std::string at(std::uint64_t offset) { return "byte " + std::to_string(offset); }

std::optional<rosmsg::ChunkCompression> compressionOf(const std::string& name) {
  if (name == "none") return rosmsg::ChunkCompression::None;
  if (name == "bz2") return rosmsg::ChunkCompression::Bz2;
  if (name == "lz4") return rosmsg::ChunkCompression::Lz4;
  return std::nullopt;
}

/// A record inside a chunk buffer; "" or what is wrong.
struct InnerRecord {
  RecordHeader header;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0, end = 0;
};
std::string parseInner(const rosmsg::BytesView& buf, std::size_t pos, InnerRecord& r) {
  const std::size_t left = buf.size - pos;
  std::uint32_t hl, dl;
  if (left < 4) return "a record is cut off at chunk byte " + std::to_string(pos);
  std::memcpy(&hl, buf.data + pos, 4);
  if (hl > left - 4 || left - 4 - hl < 4)
    return "a record header of " + std::to_string(hl) + " bytes at chunk byte " +
           std::to_string(pos) + " overruns the chunk";
  if (std::string e = r.header.parse(buf.data + pos + 4, hl); !e.empty())
    return e + " (record at chunk byte " + std::to_string(pos) + ")";
  std::memcpy(&dl, buf.data + pos + 4 + hl, 4);
  const std::size_t dataAt = pos + 8 + hl;
  if (dl > buf.size - dataAt)
    return "a record of " + std::to_string(dl) + " data bytes at chunk byte " +
           std::to_string(pos) + " overruns the chunk";
  r.data = buf.data + dataAt;
  r.size = dl;
  r.end = dataAt + dl;
  return "";
}

}  // namespace

BagReader::BagReader(std::unique_ptr<rosmsg::ByteInput> input, Md5Lookup md5)
    : input_(std::move(input)), md5_(std::move(md5)) {
  size_ = input_->size();
  std::uint8_t magic[kBagMagicSize];
  const std::size_t got = input_->read(0, kBagMagicSize, magic);
  if (got < kBagMagicSize || std::memcmp(magic, kBagMagic, kBagMagicSize) != 0) {
    const std::string head(reinterpret_cast<const char*>(magic), got);
    if (head.rfind("#ROSBAG V", 0) == 0)
      throw DataError(name(), DataError::kNoRecord,
                      "ROS bag format " + head.substr(9, head.find('\n') - 9) +
                          " is not read (format 2.0 only): rewrite it with a ROS 1 tool, e.g. "
                          "`rosbag filter in.bag out.bag True`");
    throw DataError(name(), DataError::kNoRecord,
                    "not a ROS bag: it does not start with \"#ROSBAG V2.0\"");
  }
  Record header;
  if (std::string e = readRecord(kBagMagicSize, header); !e.empty())
    throw DataError(name(), DataError::kNoRecord, "the bag header record: " + e);
  if (header.op != kOpBagHeader)
    throw DataError(name(), DataError::kNoRecord,
                    "the first record is not a bag header (op " + std::to_string(header.op) + ")");
  dataStart_ = header.end;
  indexPos_ = header.header.u64("index_pos").value_or(0);
  pos_ = dataStart_;
  readIndex();
  dataEnd_ = indexed_ ? indexPos_ : size_;
}

std::string BagReader::readRecord(std::uint64_t offset, Record& r) const {
  std::uint8_t len[4];
  if (offset > size_ || size_ - offset < 4 || input_->read(offset, 4, len) < 4)
    return "the file ends at " + at(size_) + " inside the record at " + at(offset);
  std::uint32_t hl;
  std::memcpy(&hl, len, 4);
  const std::uint64_t left = size_ - offset - 4;
  if (hl > left || left - hl < 4)
    return "the record at " + at(offset) + " declares a " + std::to_string(hl) +
           "-byte header; the file ends at " + at(size_);
  if (hl > kMaxHeaderBytes)
    return "the record at " + at(offset) + " declares a " + std::to_string(hl) +
           "-byte header (more than 64 MiB)";
  std::vector<std::uint8_t> h(hl);
  input_->read(offset + 4, hl, h.data());
  if (std::string e = r.header.parse(h.data(), hl); !e.empty())
    return e + " (record at " + at(offset) + ")";
  const auto op = r.header.u8("op");
  if (!op) return "the record at " + at(offset) + " has no op field";
  r.op = *op;
  std::uint32_t dl;
  input_->read(offset + 4 + hl, 4, len);
  std::memcpy(&dl, len, 4);
  r.dataOffset = offset + 8 + hl;
  r.dataSize = dl;
  r.end = r.dataOffset + dl;
  // A chunk's data may be cut off: its complete records are still read (loadChunk).
  if (r.end > size_ && r.op != kOpChunk)
    return "the record at " + at(offset) + " needs " + std::to_string(dl) +
           " data bytes; the file ends at " + at(size_);
  return "";
}

std::string BagReader::addConnection(const RecordHeader& header, const std::uint8_t* data,
                                     std::size_t size) {
  const auto id = header.u32("conn");
  if (!id) return "a connection record without a conn field";
  ConnectionHeader ch;
  if (std::string e = parseConnectionHeader(data, size, ch); !e.empty())
    return e + " (connection " + std::to_string(*id) + ")";
  const std::string topic = header.text("topic").value_or(ch.topic);
  if (auto it = byId_.find(*id); it != byId_.end()) {
    if (connections_[it->second].topic != topic)
      return "connection " + std::to_string(*id) + " is '" + connections_[it->second].topic +
             "' in the index and '" + topic + "' in a chunk";
    return "";
  }
  rosmsg::Connection c;
  c.topic = topic;
  c.type = ch.type;
  c.encodingName = "ros1";
  c.encoding = rosmsg::Encoding::Ros1;
  if (const auto expected = md5_ ? md5_(ch.type) : std::nullopt;
      expected && ch.md5sum != *expected && ch.md5sum != "*")
    c.definitionProblem = "its MD5 sum " + ch.md5sum + " is not that of the " + ch.type +
                          " Strata decodes (" + *expected + ")";
  byId_[*id] = connections_.size();
  connections_.push_back(std::move(c));
  return "";
}

void BagReader::readIndex() {
  if (indexPos_ == 0) {
    indexProblem_ = "the bag header's index_pos is 0 (the recording was not closed)";
    return;
  }
  if (indexPos_ < dataStart_ || indexPos_ >= size_) {
    indexProblem_ = "the bag header's index_pos " + std::to_string(indexPos_) +
                    " lies outside the file of " + std::to_string(size_) +
                    " bytes (a truncated copy)";
    return;
  }
  std::map<std::uint32_t, std::size_t> counts;
  std::map<std::uint32_t, std::pair<double, double>> times;
  std::string problem;
  std::uint64_t offset = indexPos_;
  std::vector<std::uint8_t> data;
  while (offset < size_ && problem.empty()) {
    Record r;
    if (std::string e = readRecord(offset, r); !e.empty()) {
      problem = e;
      break;
    }
    if (r.dataSize > kMaxHeaderBytes) {
      problem = "an index record of " + std::to_string(r.dataSize) + " bytes at " + at(offset);
      break;
    }
    data.resize(r.dataSize);
    input_->read(r.dataOffset, data.size(), data.data());
    if (r.op == kOpConnection) {
      problem = addConnection(r.header, data.data(), data.size());
    } else if (r.op == kOpChunkInfo) {
      const auto pos = r.header.u64("chunk_pos");
      const auto start = r.header.time("start_time"), end = r.header.time("end_time");
      const auto n = r.header.u32("count");
      if (!pos || !start || !end || !n || static_cast<std::uint64_t>(*n) * 8 != data.size()) {
        problem = "a chunk info record at " + at(offset) + " is incomplete";
        break;
      }
      chunkPositions_.push_back(*pos);
      for (std::uint32_t i = 0; i < *n; ++i) {
        std::uint32_t conn, count;
        std::memcpy(&conn, data.data() + 8 * i, 4);
        std::memcpy(&count, data.data() + 8 * i + 4, 4);
        counts[conn] += count;
        auto& span = times.try_emplace(conn, rosmsg::toSeconds(*start), rosmsg::toSeconds(*end))
                         .first->second;
        span.first = std::min(span.first, rosmsg::toSeconds(*start));
        span.second = std::max(span.second, rosmsg::toSeconds(*end));
      }
    }
    offset = r.end;
  }
  if (problem.empty())
    for (const auto& entry : counts)
      if (!byId_.count(entry.first)) {
        problem = "a chunk info names connection " + std::to_string(entry.first) +
                  ", which the index does not define";
        break;
      }
  if (!problem.empty()) {
    indexProblem_ = "the index section is damaged: " + problem;
    connections_.clear();
    byId_.clear();
    chunkPositions_.clear();
    return;
  }
  for (const auto& [conn, i] : byId_) {
    connections_[i].count = counts.count(conn) ? counts[conn] : 0;
    if (times.count(conn)) {
      connections_[i].first = times[conn].first;
      connections_[i].last = times[conn].second;
    }
  }
  indexed_ = true;
}

void BagReader::loadChunk(const Record& r) {
  ++stats_.chunks;
  chunkOffset_ = r.dataOffset;
  chunkPos_ = 0;
  chunkError_.clear();
  const std::string name = r.header.text("compression").value_or("");
  const auto size = r.header.u32("size");
  const auto compression = compressionOf(name);
  if (!compression)
    fail("the chunk at " + at(r.dataOffset) + " uses the compression '" + name +
         "' (none, bz2 or lz4 expected)");
  if (!size) fail("the chunk at " + at(r.dataOffset) + " has no size field");
  ++stats_.chunksByCompression[name];
  const std::uint64_t available = std::min<std::uint64_t>(r.dataSize, size_ - r.dataOffset);
  // Bounded by the bytes present, not the declared data size: a truncated or corrupt record may
  // declare more than the file holds (a fuzz_bag finding: 512 MiB asked for a 48 KB file).
  if (*size > kMaxChunkBytes || (*compression != rosmsg::ChunkCompression::None &&
                                 *size > kMaxCompressionRatio * available + (16u << 20)))
    fail("the chunk at " + at(r.dataOffset) + " declares " + std::to_string(*size) +
         " uncompressed bytes for " + std::to_string(available) + " stored ones");
  compressed_.resize(available);
  input_->read(r.dataOffset, compressed_.size(), compressed_.data());
  // An uncompressed chunk's records are read where they are, in compressed_.
  chunkError_ = rosmsg::chunkRecords(*compression, compressed_.data(), compressed_.size(), *size,
                                     chunk_, records_);
  if (available < r.dataSize)
    chunkError_ = "the file ends at " + at(size_) + ", " + std::to_string(r.dataSize - available) +
                  " bytes into the chunk's " + std::to_string(r.dataSize) + " bytes" +
                  (chunkError_.empty() ? "" : " (" + chunkError_ + ")");
  inChunk_ = true;
}

bool BagReader::next(rosmsg::RawMessage& m) {
  for (;;) {
    if (inChunk_) {
      if (chunkPos_ < records_.size) {
        InnerRecord r;
        if (std::string e = parseInner(records_, chunkPos_, r); !e.empty())
          fail("the chunk at " + at(chunkOffset_) + ": " + (chunkError_.empty() ? e : chunkError_));
        chunkPos_ = r.end;
        const auto op = r.header.u8("op");
        if (op == kOpMessage) {
          const auto conn = r.header.u32("conn");
          const auto time = r.header.time("time");
          if (!conn || !time)
            fail("a message record in the chunk at " + at(chunkOffset_) +
                 " lacks its conn or time field");
          const auto it = byId_.find(*conn);
          if (it == byId_.end())
            fail("a message in the chunk at " + at(chunkOffset_) + " is on connection " +
                 std::to_string(*conn) + ", which no connection record before it defines");
          m.connection = lastConnection_ = it->second;
          m.index = stats_.messages++;
          m.recordTime = *time;
          m.data = r.data;
          m.size = r.size;
          return true;
        }
        if (op == kOpConnection) {
          if (std::string e = addConnection(r.header, r.data, r.size); !e.empty())
            fail("the chunk at " + at(chunkOffset_) + ": " + e);
        } else {
          ++stats_.unknownRecords;
        }
        continue;
      }
      inChunk_ = false;
      if (!chunkError_.empty()) fail("the chunk at " + at(chunkOffset_) + ": " + chunkError_);
    }
    if (done_) return false;
    if (pos_ >= dataEnd_) {
      done_ = true;
      if (!indexed_)
        fail("the bag has no usable index (" + indexProblem_ +
             "): it was not closed or was cut off; every message before its end was read "
             "(`rosbag reindex` repairs it)");
      return false;
    }
    Record r;
    if (std::string e = readRecord(pos_, r); !e.empty()) fail(e);
    const std::uint64_t offset = pos_;
    pos_ = r.end;
    switch (r.op) {
      case kOpChunk:
        loadChunk(r);
        continue;
      case kOpConnection:
      case kOpMessage: {
        if (r.dataSize > kMaxChunkBytes)
          fail("a record of " + std::to_string(r.dataSize) + " bytes");
        single_.resize(r.dataSize);
        input_->read(r.dataOffset, single_.size(), single_.data());
        if (r.op == kOpConnection) {
          if (std::string e = addConnection(r.header, single_.data(), single_.size()); !e.empty())
            fail(e + " (record at " + at(offset) + ")");
          continue;
        }
        const auto conn = r.header.u32("conn");
        const auto time = r.header.time("time");
        const auto it = conn ? byId_.find(*conn) : byId_.end();
        if (!time || it == byId_.end())
          fail("the message record at " + at(offset) + " names no known connection or time");
        ++stats_.messagesOutsideChunks;
        m.connection = lastConnection_ = it->second;
        m.index = stats_.messages++;
        m.recordTime = *time;
        m.data = single_.data();
        m.size = single_.size();
        return true;
      }
      case kOpIndexData:
        continue;
      case kOpChunkInfo:
      case kOpBagHeader:
        // The index section, reached without the header pointing at it: the end of the data.
        pos_ = dataEnd_;
        continue;
      default:
        ++stats_.unknownRecords;
        continue;
    }
  }
}

double BagReader::progress() const {
  if (size_ == 0) return 1.0;
  const double at =
      inChunk_ ? static_cast<double>(chunkOffset_) + static_cast<double>(chunkPos_) /
                                                         std::max<double>(1, records_.size) *
                                                         static_cast<double>(pos_ - chunkOffset_)
               : static_cast<double>(pos_);
  return std::clamp(at / static_cast<double>(dataEnd_ > 0 ? dataEnd_ : size_), 0.0, 1.0);
}

void BagReader::fail(const std::string& what) const {
  // Damage is found between messages: name the last one read, so a user can place it.
  std::string after;
  if (lastConnection_ < connections_.size())
    after = " (after message " + std::to_string(stats_.messages - 1) + ", on " +
            connections_[lastConnection_].topic + ")";
  throw DataError(name(), stats_.messages, what + after);
}

InputSummary BagReader::describeContainer() const {
  InputSummary s;
  s.path = name();
  s.format = "ROS 1 bag 2.0";
  s.properties.emplace_back("size", std::to_string(size_) + " bytes");
  // Walk the data section's record headers: chunks by compression and, in an indexed bag,
  // the exact record times of every message from the index data records.
  std::map<std::string, std::size_t> compressions;
  std::map<std::uint32_t, std::pair<double, double>> exact;
  std::size_t chunks = 0;
  std::uint64_t offset = dataStart_;
  std::vector<std::uint8_t> data;
  while (offset < dataEnd_) {
    Record r;
    if (!readRecord(offset, r).empty()) break;
    if (r.op == kOpChunk) {
      ++chunks;
      ++compressions[r.header.text("compression").value_or("?")];
    } else if (r.op == kOpIndexData && indexed_ && r.dataSize <= kMaxHeaderBytes) {
      const auto conn = r.header.u32("conn");
      const auto n = r.header.u32("count");
      data.resize(r.dataSize);
      input_->read(r.dataOffset, data.size(), data.data());
      if (conn && n && static_cast<std::uint64_t>(*n) * 12 == data.size())
        for (std::uint32_t i = 0; i < *n; ++i) {
          std::uint32_t sec, nsec;
          std::memcpy(&sec, data.data() + 12 * i, 4);
          std::memcpy(&nsec, data.data() + 12 * i + 4, 4);
          const double t = rosmsg::toSeconds(rosmsg::Time{sec, nsec});
          auto& span = exact.try_emplace(*conn, t, t).first->second;
          span.first = std::min(span.first, t), span.second = std::max(span.second, t);
        }
    }
    if (r.end > size_) break;
    offset = r.end;
  }
  std::string list;
  for (const auto& [c, n] : compressions)
    list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + c;
  s.properties.emplace_back("chunks",
                            std::to_string(chunks) + (list.empty() ? "" : " (" + list + ")"));
  s.properties.emplace_back("index", indexed_ ? "yes" : "not used: " + indexProblem_);
  for (const auto& [id, i] : byId_) {
    const rosmsg::Connection& c = connections_[i];
    StreamSummary st;
    st.name = c.topic;
    st.type = c.type;
    st.count = c.count.value_or(0);
    st.first = c.first;
    st.last = c.last;
    if (exact.count(id)) st.first = exact[id].first, st.last = exact[id].second;
    s.streams.push_back(st);
  }
  for (const auto& st : s.streams) {
    if (st.first) s.start = s.start ? std::min(*s.start, *st.first) : *st.first;
    if (st.last) s.end = s.end ? std::max(*s.end, *st.last) : *st.last;
  }
  return s;
}

}  // namespace strata::ros1
