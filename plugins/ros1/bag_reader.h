/// @file bag_reader.h
/// A streaming reader of ROS bag format 2.0 files (see bag_format.h), written to the format's
/// specification, for a file or a memory buffer.
///
/// Messages are handed out in file order, one chunk decompressed at a time (none, bz2, lz4), so
/// memory stays at about one chunk. The index section (connection records and chunk infos at
/// `index_pos`) is read first when it is there: it lists every connection with its message
/// count before the first message. A bag without a usable index (recording interrupted,
/// truncated copy: `rosbag` itself refuses these until `rosbag reindex`) is read from the start
/// all the same, its connections taken from the records inside the chunks.
///
/// A bag without a usable index is damage too (an interrupted recording or a truncated copy):
/// it is raised once every message in its chunks was read.
///
/// Damage stops reading with strata::DataError naming the file, the index of the message
/// that could not be read and what is wrong (byte offsets included), after every message before
/// it was handed out: a truncated or corrupt chunk still yields the records decoded before the
/// damage. Every length read from the file is checked against the bytes that hold it, and a
/// chunk's declared size against its compressed size, so no input can make the reader read out
/// of bounds, loop, or allocate more than a bounded multiple of the file's size.
///
/// A connection whose MD5 sum differs from the one Strata decodes for its type gets
/// Connection::definitionProblem (the type's layout is not the one the decoder knows).
#pragma once

#include "bag_format.h"

#include <strata/rosmsg/container_io.h>
#include <strata/rosmsg/message_source.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace strata::ros1 {

/// The MD5 sum of the definition Strata decodes for a ROS 1 type name, if it decodes it.
using Md5Lookup = std::function<std::optional<std::string>(const std::string& type)>;

struct BagStats {
  std::size_t chunks = 0;
  std::map<std::string, std::size_t> chunksByCompression;
  std::size_t messages = 0;  ///< message records handed out
  std::size_t messagesOutsideChunks = 0;
  std::size_t unknownRecords = 0;  ///< records of an op this reader does not know (skipped)
};

class BagReader : public rosmsg::MessageSource {
 public:
  /// Reads the magic, the bag header and the index section. Throws DataError when the input is
  /// not a ROS bag 2.0.
  BagReader(std::unique_ptr<rosmsg::ByteInput> input, Md5Lookup md5);

  const std::vector<rosmsg::Connection>& connections() const override { return connections_; }
  bool next(rosmsg::RawMessage& message) override;
  double progress() const override;
  const std::string& name() const override { return input_->name(); }
  bool indexed() const override { return indexed_; }
  /// Format, index state, chunks by compression; streams with exact first/last record times
  /// from the index data records when the bag is indexed.
  InputSummary describeContainer() const override;

  const BagStats& stats() const { return stats_; }
  /// Why the index was not used ("" when it was).
  const std::string& indexProblem() const { return indexProblem_; }

 private:
  struct Record {
    std::uint8_t op = 0;
    RecordHeader header;
    std::uint64_t dataOffset = 0, dataSize = 0, end = 0;
  };
  /// Reads the record at `offset` (header parsed, data located); "" or what is wrong.
  std::string readRecord(std::uint64_t offset, Record& r) const;
  void readIndex();
  void loadChunk(const Record& r);
  /// Adds or checks the connection of a connection record; "" or what is wrong.
  std::string addConnection(const RecordHeader& header, const std::uint8_t* data, std::size_t size);
  [[noreturn]] void fail(const std::string& what) const;

  std::unique_ptr<rosmsg::ByteInput> input_;
  Md5Lookup md5_;
  std::uint64_t size_ = 0, dataStart_ = 0, dataEnd_ = 0, indexPos_ = 0;
  std::vector<rosmsg::Connection> connections_;
  std::map<std::uint32_t, std::size_t> byId_;
  std::vector<std::uint64_t> chunkPositions_;  // from the index
  bool indexed_ = false;
  std::string indexProblem_;
  std::uint64_t pos_ = 0;  // next top-level record
  // The chunk being handed out.
  std::vector<std::uint8_t> compressed_, chunk_, single_;  // chunk_: decompressed chunks
  rosmsg::BytesView records_;  // the chunk's records (in compressed_ or chunk_)
  std::size_t chunkPos_ = 0;
  std::uint64_t chunkOffset_ = 0;
  std::string chunkError_;  // damage found while decompressing, raised after its records
  bool inChunk_ = false;
  std::string pendingError_;  // raised by the next next()
  bool done_ = false;
  std::size_t lastConnection_ = static_cast<std::size_t>(-1);  // of the last message read
  BagStats stats_;
};

}  // namespace strata::ros1
