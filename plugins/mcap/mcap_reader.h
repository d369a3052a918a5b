/// @file mcap_reader.h
/// A streaming reader of MCAP files (mcap_records.h), written to the MCAP specification, for a
/// file or a memory buffer; messages in CDR (ROS 2) or ROS 1 encoding.
///
/// Messages are handed out in file order: top-level Message records and the records of each
/// Chunk (uncompressed, "lz4" frames or "zstd"), one chunk in memory at a time; a chunk whose
/// uncompressed_crc is set is checked before any of its records is used. Schema and Channel
/// records are taken wherever they appear. The summary section, when the footer points at one
/// and its CRC (when set) holds, gives every channel and, with a Statistics record, each
/// channel's message count before the first message; without it (it is optional) channels are
/// learnt while reading. Attachments, metadata and indexes in the data section are skipped, as
/// are records of unknown opcodes (the spec reserves them for extensions).
///
/// A ros2msg schema whose top-level fields are not those of the type Strata decodes gives the
/// channel's Connection::definitionProblem; an encoding other than cdr or ros1 leaves
/// Connection::encoding empty.
///
/// Damage stops reading with strata::DataError naming the file, the index of the message that
/// could not be read and what is wrong (byte offsets included), after every message before it;
/// a file that ends without its footer (a recording cut off) is such damage, raised once
/// everything before the cut was read. Every length is checked against the bytes that hold
/// it and a chunk's declared size against its compressed size, so no input can make the reader
/// read out of bounds, loop or allocate more than a bounded multiple of the file's size.
#pragma once

#include "mcap_records.h"

#include <strata/rosmsg/container_io.h>
#include <strata/rosmsg/message_source.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace strata::mcap {

struct McapStats {
  std::string profile, library;
  std::size_t chunks = 0;
  std::map<std::string, std::size_t> chunksByCompression;
  std::size_t messages = 0;
  std::size_t skippedRecords = 0;  ///< attachments, metadata, indexes, unknown opcodes
};

class McapReader : public rosmsg::MessageSource {
 public:
  /// Reads the magic, the header and (when the footer points at one) the summary. Throws
  /// DataError when the input is not an MCAP file.
  explicit McapReader(std::unique_ptr<rosmsg::ByteInput> input);

  const std::vector<rosmsg::Connection>& connections() const override { return connections_; }
  bool next(rosmsg::RawMessage& message) override;
  double progress() const override;
  const std::string& name() const override { return input_->name(); }
  bool indexed() const override { return indexed_; }
  /// Format, profile, summary state, chunks by compression; per-channel first and last log
  /// times from the message indexes when the summary lists the chunks.
  InputSummary describeContainer() const override;

  const McapStats& stats() const { return stats_; }
  /// Why the summary was not used ("" when it was, "none" when there is none).
  const std::string& summaryProblem() const { return summaryProblem_; }

 private:
  struct Record {
    std::uint8_t op = 0;
    std::uint64_t offset = 0;  // of the opcode
    std::uint64_t length = 0;  // of the content
    std::uint64_t end() const { return offset + 9 + length; }
  };
  struct Schema {
    std::string name, encoding, data;
  };
  struct ChunkIndex {
    std::uint64_t offset = 0, length = 0;
    std::string compression;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> messageIndexes;
  };
  /// Reads the record header at `offset`; "" or what is wrong.
  std::string header(std::uint64_t offset, Record& r) const;
  std::vector<std::uint8_t> content(const Record& r) const;
  /// The record's content into `out` (a buffer kept from record to record).
  void readContent(const Record& r, std::vector<std::uint8_t>& out) const;
  void readSummary();
  /// Registers a schema or channel record; "" or what is wrong.
  std::string onSchema(Fields& f);
  std::string onChannel(Fields& f);
  void loadChunk(const Record& r);
  [[noreturn]] void fail(const std::string& what) const;

  std::unique_ptr<rosmsg::ByteInput> input_;
  std::uint64_t size_ = 0, dataStart_ = 0, dataEnd_ = 0;
  bool footerFound_ = false;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, std::size_t> byId_;  // channel id -> connection
  std::vector<rosmsg::Connection> connections_;
  std::vector<ChunkIndex> chunkIndexes_;
  bool indexed_ = false;
  std::string summaryProblem_ = "none";
  std::optional<std::pair<double, double>> span_;  // statistics' message start and end
  std::uint64_t pos_ = 0;
  // The chunk record being read; its records decompressed (chunk_) or in it (records_ views them).
  std::vector<std::uint8_t> chunkRecord_, chunk_, single_;
  rosmsg::BytesView records_;
  std::size_t chunkPos_ = 0;
  std::uint64_t chunkOffset_ = 0;
  bool inChunk_ = false, done_ = false;
  std::size_t lastConnection_ = static_cast<std::size_t>(-1);  // of the last message read
  McapStats stats_;
};

}  // namespace strata::mcap
