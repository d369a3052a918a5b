/// @file container_io.h
/// What the recording containers (ROS 1 bags, MCAP files) share below their record formats:
/// random-access input from a file or a memory buffer (the fuzz targets use the latter), and the
/// chunk decompressors (bzip2, LZ4 frames, Zstandard).
///
/// Decompression is bounded and keeps what it produced: the output never grows past the size
/// the container declared, and corrupt or truncated input stops with a message while the bytes
/// decoded before it stay in the output, so a reader can hand out every record before damage.
#pragma once

#include <strata/rosmsg/codec.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace strata::rosmsg {

/// Bytes by offset, from a file or from memory.
class ByteInput {
 public:
  virtual ~ByteInput();
  virtual std::uint64_t size() const = 0;
  /// Copies up to `n` bytes at `offset` into `out`; returns how many (fewer only at the end).
  /// Throws DataError (no record) on an I/O error.
  virtual std::size_t read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const = 0;
  /// Name for messages (the file's path, or "<memory>").
  virtual const std::string& name() const = 0;

  /// Opens a file; throws DataError when it cannot be read.
  static std::unique_ptr<ByteInput> file(const std::string& path);
  /// Views `size` bytes at `data` (not copied: they must outlive the input).
  static std::unique_ptr<ByteInput> memory(const std::uint8_t* data, std::size_t size,
                                           std::string name = "<memory>");
};

enum class ChunkCompression { None, Bz2, Lz4, Zstd };
const char* compressionName(ChunkCompression c);

/// Decompresses `in` into `out`, which is resized to exactly `expectedSize` bytes on success
/// (the caller bounds `expectedSize` first: it is allocated).
/// On corrupt data, data that ends early or output beyond `expectedSize`, returns a message
/// and leaves in `out` the bytes decoded before the problem. "" on success.
std::string decompress(ChunkCompression c, const std::uint8_t* in, std::size_t inSize,
                       std::size_t expectedSize, std::vector<std::uint8_t>& out);

/// A chunk's records, read where they are when the chunk is stored uncompressed (`in` itself,
/// not copied), else decompressed into `buffer`; `records` views them either way. Errors as
/// decompress(); what decoded before an error stays in `records`.
std::string chunkRecords(ChunkCompression c, const std::uint8_t* in, std::size_t inSize,
                         std::size_t expectedSize, std::vector<std::uint8_t>& buffer,
                         BytesView& records);

}  // namespace strata::rosmsg
