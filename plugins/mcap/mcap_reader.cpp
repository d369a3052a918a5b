#include "mcap_reader.h"

#include "ros2_definitions.h"

#include <strata/errors.h>
#include <strata/rosmsg/conversions.h>

#include <zlib.h>

#include <algorithm>
#include <cstring>

namespace strata::mcap {

namespace {

constexpr std::uint64_t kMaxRecordBytes = 1ull << 31;  // a record held in memory
constexpr std::uint64_t kMaxChunkBytes = 1ull << 31;   // uncompressed
constexpr std::uint64_t kMaxCompressionRatio = 1024;
constexpr std::uint64_t kFooterBytes = 9 + 20;  // opcode, length, 8 + 8 + 4

std::string at(std::uint64_t offset) { return "byte " + std::to_string(offset); }

rosmsg::Time fromNanoseconds(std::uint64_t ns) {
  return {static_cast<std::int64_t>(ns / 1'000'000'000u),
          static_cast<std::uint32_t>(ns % 1'000'000'000u)};
}

std::uint32_t crcOf(const std::uint8_t* p, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {
    const uInt step = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, p, step);
    p += step, n -= step;
  }
  return static_cast<std::uint32_t>(crc);
}

std::optional<rosmsg::ChunkCompression> compressionOf(const std::string& name) {
  if (name.empty()) return rosmsg::ChunkCompression::None;
  if (name == "lz4") return rosmsg::ChunkCompression::Lz4;
  if (name == "zstd") return rosmsg::ChunkCompression::Zstd;
  return std::nullopt;
}

}  // namespace

McapReader::McapReader(std::unique_ptr<rosmsg::ByteInput> input) : input_(std::move(input)) {
  size_ = input_->size();
  std::uint8_t magic[8] = {};
  if (input_->read(0, 8, magic) < 8 || std::memcmp(magic, kMagic, 8) != 0)
    throw DataError(name(), DataError::kNoRecord,
                    "not an MCAP file: it does not start with the MCAP magic (0x89 MCAP0)");
  Record h;
  if (std::string e = header(8, h); !e.empty())
    throw DataError(name(), DataError::kNoRecord, "the header record: " + e);
  if (h.op != kHeader)
    throw DataError(name(), DataError::kNoRecord,
                    "the first record is not a header (opcode " + std::to_string(h.op) + ")");
  try {
    const auto c = content(h);
    Fields f(c.data(), c.size());
    stats_.profile = f.string();
    stats_.library = f.string();
  } catch (const rosmsg::WireError& e) {
    throw DataError(name(), DataError::kNoRecord, std::string("the header record: ") + e.what());
  }
  dataStart_ = h.end();
  dataEnd_ = size_;
  pos_ = dataStart_;
  readSummary();
}

std::string McapReader::header(std::uint64_t offset, Record& r) const {
  std::uint8_t b[9];
  if (offset > size_ || size_ - offset < 9 || input_->read(offset, 9, b) < 9)
    return "the file ends at " + at(size_) + " inside the record at " + at(offset);
  r.op = b[0];
  std::memcpy(&r.length, b + 1, 8);
  r.offset = offset;
  if (r.length > size_ - offset - 9)
    return "the record at " + at(offset) + " (opcode " + std::to_string(r.op) + ") declares " +
           std::to_string(r.length) + " bytes; the file ends at " + at(size_);
  return "";
}

std::vector<std::uint8_t> McapReader::content(const Record& r) const {
  std::vector<std::uint8_t> out;
  readContent(r, out);
  return out;
}

void McapReader::readContent(const Record& r, std::vector<std::uint8_t>& out) const {
  if (r.length > kMaxRecordBytes)
    fail("the record at " + at(r.offset) + " holds " + std::to_string(r.length) +
         " bytes (more than 2 GiB)");
  out.resize(static_cast<std::size_t>(r.length));
  input_->read(r.offset + 9, out.size(), out.data());
}

std::string McapReader::onSchema(Fields& f) {
  const std::uint16_t id = f.u16();
  Schema s;
  s.name = f.string();
  s.encoding = f.string();
  const auto [p, n] = f.bytes32();
  s.data.assign(reinterpret_cast<const char*>(p), n);
  if (id != 0) schemas_.try_emplace(id, std::move(s));  // id 0 is invalid: ignored
  return "";
}

std::string McapReader::onChannel(Fields& f) {
  const std::uint16_t id = f.u16();
  const std::uint16_t schemaId = f.u16();
  rosmsg::Connection c;
  c.topic = f.string();
  c.encodingName = f.string();
  f.stringMap();                   // metadata (QoS profiles): not needed
  if (byId_.count(id)) return "";  // the summary's copy of a known channel
  if (c.encodingName == "cdr") c.encoding = rosmsg::Encoding::Cdr;
  if (c.encodingName == "ros1") c.encoding = rosmsg::Encoding::Ros1;
  if (schemaId != 0) {
    const auto s = schemas_.find(schemaId);
    if (s == schemas_.end()) {
      c.definitionProblem =
          "its schema " + std::to_string(schemaId) + " is not defined before the channel";
    } else {
      c.type = s->second.name;
      const auto type = rosmsg::messageTypeFromName(c.type);
      if (type && s->second.encoding == "ros2msg")
        c.definitionProblem = ros2SchemaProblem(*type, s->second.data);
    }
  }
  byId_[id] = connections_.size();
  connections_.push_back(std::move(c));
  return "";
}

void McapReader::readSummary() {
  // Footer: the last record before the trailing magic.
  std::uint8_t tail[kFooterBytes + 8];
  if (size_ < dataStart_ + kFooterBytes + 8 ||
      input_->read(size_ - sizeof tail, sizeof tail, tail) < sizeof tail ||
      std::memcmp(tail + kFooterBytes, kMagic, 8) != 0 || tail[0] != kFooter) {
    summaryProblem_ = "the file ends without a footer and magic (cut off)";
    return;
  }
  std::uint64_t length, summaryStart, summaryOffsetStart;
  std::uint32_t crc;
  std::memcpy(&length, tail + 1, 8);
  std::memcpy(&summaryStart, tail + 9, 8);
  std::memcpy(&summaryOffsetStart, tail + 17, 8);
  std::memcpy(&crc, tail + 25, 4);
  const std::uint64_t footer = size_ - sizeof tail;
  if (length != 20) {
    summaryProblem_ = "the footer record is " + std::to_string(length) + " bytes, not 20";
    return;
  }
  footerFound_ = true;
  dataEnd_ = footer;
  if (summaryStart == 0) return;  // no summary section: "none"
  if (summaryStart < dataStart_ || summaryStart > footer ||
      (summaryOffsetStart != 0 &&
       (summaryOffsetStart < summaryStart || summaryOffsetStart > footer))) {
    summaryProblem_ =
        "the footer points outside the file (summary at " + std::to_string(summaryStart) + ")";
    return;
  }
  dataEnd_ = summaryStart;
  const std::uint64_t end = summaryOffsetStart ? summaryOffsetStart : footer;
  if (footer - summaryStart + 25 > kMaxRecordBytes) {
    summaryProblem_ = "the summary section is larger than 2 GiB";
    return;
  }
  std::vector<std::uint8_t> summary(static_cast<std::size_t>(footer + 25 - summaryStart));
  input_->read(summaryStart, summary.size(), summary.data());
  if (crc != 0 && crcOf(summary.data(), summary.size()) != crc) {
    summaryProblem_ =
        "the summary section's CRC does not match (ignored; the file is read from "
        "its data section)";
    return;
  }
  std::map<std::uint16_t, std::uint64_t> counts;
  bool haveCounts = false;
  try {
    std::size_t pos = 0;
    const std::size_t limit = static_cast<std::size_t>(end - summaryStart);
    while (pos < limit) {
      if (limit - pos < 9) throw rosmsg::WireError("a record header is cut off");
      const std::uint8_t op = summary[pos];
      std::uint64_t len;
      std::memcpy(&len, summary.data() + pos + 1, 8);
      if (len > limit - pos - 9) throw rosmsg::WireError("a record overruns the summary");
      Fields f(summary.data() + pos + 9, static_cast<std::size_t>(len));
      if (op == kSchema) {
        onSchema(f);
      } else if (op == kChannel) {
        onChannel(f);
      } else if (op == kStatistics) {
        f.u64(), f.u16(), f.u32(), f.u32(), f.u32(), f.u32();
        const std::uint64_t start = f.u64(), stop = f.u64();
        span_ = std::make_pair(rosmsg::toSeconds(fromNanoseconds(start)),
                               rosmsg::toSeconds(fromNanoseconds(stop)));
        for (const auto& [ch, n] : f.u16u64Map()) counts[ch] = n;
        haveCounts = !counts.empty();
      } else if (op == kChunkIndex) {
        ChunkIndex c;
        f.u64(), f.u64();
        c.offset = f.u64();
        c.length = f.u64();
        c.messageIndexes = f.u16u64Map();
        f.u64();
        c.compression = f.string();
        chunkIndexes_.push_back(std::move(c));
      }
      pos += 9 + static_cast<std::size_t>(len);
    }
  } catch (const rosmsg::WireError& e) {
    summaryProblem_ = std::string("the summary section is damaged (") + e.what() + ")";
    connections_.clear(), byId_.clear(), schemas_.clear(), chunkIndexes_.clear();
    span_.reset();
    return;
  }
  summaryProblem_.clear();
  if (!haveCounts) return;  // channels known, but not their counts
  for (auto& [id, i] : byId_) connections_[i].count = counts.count(id) ? counts[id] : 0;
  indexed_ = true;
}

void McapReader::loadChunk(const Record& r) {
  ++stats_.chunks;
  chunkOffset_ = r.offset;
  chunkPos_ = 0;
  readContent(r, chunkRecord_);
  Fields f(chunkRecord_.data(), chunkRecord_.size());
  std::uint64_t uncompressed;
  std::uint32_t crc;
  std::string compression;
  std::pair<const std::uint8_t*, std::size_t> records;
  try {
    f.u64(), f.u64();
    uncompressed = f.u64();
    crc = f.u32();
    compression = f.string();
    records = f.bytes64();
  } catch (const rosmsg::WireError& e) {
    fail("the chunk at " + at(r.offset) + ": " + e.what());
  }
  const auto codec = compressionOf(compression);
  if (!codec)
    fail("the chunk at " + at(r.offset) + " uses the compression '" + compression +
         "' (lz4, zstd or none expected)");
  ++stats_.chunksByCompression[compression.empty() ? "none" : compression];
  if (uncompressed > kMaxChunkBytes ||
      (*codec != rosmsg::ChunkCompression::None &&
       uncompressed > kMaxCompressionRatio * records.second + (16u << 20)))
    fail("the chunk at " + at(r.offset) + " declares " + std::to_string(uncompressed) +
         " uncompressed bytes for " + std::to_string(records.second) + " stored ones");
  // An uncompressed chunk's records are read where they are, in chunkRecord_.
  const std::string error =
      rosmsg::chunkRecords(*codec, records.first, records.second,
                           static_cast<std::size_t>(uncompressed), chunk_, records_);
  if (!error.empty()) fail("the chunk at " + at(r.offset) + " (" + compression + "): " + error);
  if (crc != 0 && crcOf(records_.data, records_.size) != crc)
    fail("the chunk at " + at(r.offset) + ": its records do not match their CRC");
  inChunk_ = true;
}

bool McapReader::next(rosmsg::RawMessage& m) {
  for (;;) {
    const std::uint8_t* buf = nullptr;
    std::size_t pos = 0, limit = 0;
    Record r;
    if (inChunk_) {
      if (chunkPos_ >= records_.size) {
        inChunk_ = false;
        continue;
      }
      buf = records_.data;
      pos = chunkPos_;
      limit = records_.size;
      if (limit - pos < 9) fail("the chunk at " + at(chunkOffset_) + ": a record is cut off");
      r.op = buf[pos];
      std::memcpy(&r.length, buf + pos + 1, 8);
      if (r.length > limit - pos - 9)
        fail("the chunk at " + at(chunkOffset_) + ": a record of " + std::to_string(r.length) +
             " bytes at chunk byte " + std::to_string(pos) + " overruns it");
      chunkPos_ = pos + 9 + static_cast<std::size_t>(r.length);
    } else {
      if (done_) return false;
      if (pos_ >= dataEnd_) {
        done_ = true;
        if (!footerFound_)
          fail("the file ends at " + at(size_) +
               " without its footer: the recording was cut "
               "off (every message before was read)");
        return false;
      }
      if (std::string e = header(pos_, r); !e.empty()) fail(e);
      pos_ = r.end();
      if (r.op == kChunk) {
        loadChunk(r);
        continue;
      }
      if (r.op == kDataEnd || r.op == kFooter) {
        done_ = true;
        if (!footerFound_)
          fail("the file ends at " + at(size_) +
               " without its footer: the recording was cut "
               "off after its data section (every message was read)");
        return false;
      }
      if (r.op != kSchema && r.op != kChannel && r.op != kMessage) {
        ++stats_.skippedRecords;
        continue;
      }
      readContent(r, single_);
      buf = single_.data();
      pos = 0;
    }
    const std::uint8_t* body = buf + pos + (inChunk_ ? 9 : 0);
    const auto size = static_cast<std::size_t>(r.length);
    Fields f(body, size);
    const std::string where =
        inChunk_ ? "in the chunk at " + at(chunkOffset_) : "at " + at(r.offset);
    try {
      if (r.op == kSchema) {
        onSchema(f);
      } else if (r.op == kChannel) {
        onChannel(f);
      } else if (r.op == kMessage) {
        const std::uint16_t channel = f.u16();
        f.u32();  // sequence
        const std::uint64_t logTime = f.u64();
        f.u64();  // publish time
        const auto [p, n] = f.rest();
        const auto it = byId_.find(channel);
        if (it == byId_.end())
          fail("a message " + where + " is on channel " + std::to_string(channel) +
               ", which no channel record before it defines");
        m.connection = lastConnection_ = it->second;
        m.index = stats_.messages++;
        m.recordTime = fromNanoseconds(logTime);
        m.data = p;
        m.size = n;
        return true;
      } else {
        ++stats_.skippedRecords;
      }
    } catch (const rosmsg::WireError& e) {
      fail("the record " + where + " (opcode " + std::to_string(r.op) + "): " + e.what());
    }
  }
}

double McapReader::progress() const {
  if (size_ == 0) return 1.0;
  return std::clamp(static_cast<double>(pos_) / static_cast<double>(dataEnd_ ? dataEnd_ : size_),
                    0.0, 1.0);
}

void McapReader::fail(const std::string& what) const {
  // Damage is found between messages: name the last one read, so a user can place it.
  std::string after;
  if (lastConnection_ < connections_.size())
    after = " (after message " + std::to_string(stats_.messages - 1) + ", on " +
            connections_[lastConnection_].topic + ")";
  throw DataError(name(), stats_.messages, what + after);
}

InputSummary McapReader::describeContainer() const {
  InputSummary s;
  s.path = name();
  s.format = "MCAP";
  s.properties.emplace_back("profile", stats_.profile.empty() ? "(none)" : stats_.profile);
  s.properties.emplace_back("library", stats_.library);
  s.properties.emplace_back("size", std::to_string(size_) + " bytes");
  s.properties.emplace_back("summary", summaryProblem_.empty() ? "yes" : summaryProblem_);
  // Per-channel log times from the message indexes the chunk indexes point at.
  std::map<std::uint16_t, std::pair<double, double>> times;
  std::map<std::string, std::size_t> compressions;
  for (const ChunkIndex& c : chunkIndexes_) {
    ++compressions[c.compression.empty() ? "none" : c.compression];
    for (const auto& [channel, offset] : c.messageIndexes) {
      Record r;
      if (!header(offset, r).empty() || r.op != kMessageIndex || r.length > (64u << 20)) continue;
      std::vector<std::uint8_t> body(static_cast<std::size_t>(r.length));
      input_->read(offset + 9, body.size(), body.data());
      try {
        Fields f(body.data(), body.size());
        f.u16();
        const auto [p, n] = f.bytes32();
        for (std::size_t k = 0; k + 16 <= n; k += 16) {
          std::uint64_t t;
          std::memcpy(&t, p + k, 8);
          const double v = rosmsg::toSeconds(fromNanoseconds(t));
          auto& span = times.try_emplace(channel, v, v).first->second;
          span.first = std::min(span.first, v), span.second = std::max(span.second, v);
        }
      } catch (const rosmsg::WireError&) {
      }
    }
  }
  if (!chunkIndexes_.empty()) {
    std::string list;
    for (const auto& [c, n] : compressions)
      list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + c;
    s.properties.emplace_back("chunks", std::to_string(chunkIndexes_.size()) + " (" + list + ")");
  }
  for (const auto& [id, i] : byId_) {
    const rosmsg::Connection& c = connections_[i];
    StreamSummary st;
    st.name = c.topic;
    st.type = c.type.empty() ? "(no schema)" : c.type;
    st.count = c.count.value_or(0);
    if (times.count(id)) st.first = times[id].first, st.last = times[id].second;
    s.streams.push_back(st);
  }
  if (span_) s.start = span_->first, s.end = span_->second;
  return s;
}

}  // namespace strata::mcap
