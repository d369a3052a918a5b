#include <strata/rosmsg/container_io.h>

#include <strata/errors.h>

#include <bzlib.h>
#include <fcntl.h>
#include <lz4frame.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace strata::rosmsg {

ByteInput::~ByteInput() = default;

namespace {

class FileInput : public ByteInput {
 public:
  explicit FileInput(std::string path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0)
      throw DataError(path_, DataError::kNoRecord,
                      std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw DataError(path_, DataError::kNoRecord, "not a regular file");
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  ~FileInput() override { ::close(fd_); }
  std::uint64_t size() const override { return size_; }
  std::size_t read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const override {
    std::size_t done = 0;
    while (done < n) {
      const ssize_t got = ::pread(fd_, out + done, n - done, static_cast<off_t>(offset + done));
      if (got < 0) {
        if (errno == EINTR) continue;
        throw DataError(
            path_, DataError::kNoRecord,
            "read error at byte " + std::to_string(offset + done) + ": " + std::strerror(errno));
      }
      if (got == 0) break;
      done += static_cast<std::size_t>(got);
    }
    return done;
  }
  const std::string& name() const override { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

class MemoryInput : public ByteInput {
 public:
  MemoryInput(const std::uint8_t* data, std::size_t size, std::string name)
      : data_(data), size_(size), name_(std::move(name)) {}
  std::uint64_t size() const override { return size_; }
  std::size_t read(std::uint64_t offset, std::size_t n, std::uint8_t* out) const override {
    if (offset >= size_ || n == 0) return 0;  // n == 0: `out` may be an empty vector's null
    const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(n, size_ - offset));
    std::memcpy(out, data_ + offset, k);
    return k;
  }
  const std::string& name() const override { return name_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::string name_;
};

// The decoders below write into `out`, sized one byte beyond the declared size so that data
// decompressing to more than declared is noticed, and return how many bytes they produced.

std::size_t bz2(const std::uint8_t* in, std::size_t inSize, std::vector<std::uint8_t>& out,
                std::string& error) {
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) {
    error = "cannot start the bzip2 decoder";
    return 0;
  }
  s.next_in = const_cast<char*>(reinterpret_cast<const char*>(in));
  s.avail_in = static_cast<unsigned>(std::min<std::size_t>(inSize, 0xFFFFFFFFu));
  s.next_out = reinterpret_cast<char*>(out.data());
  s.avail_out = static_cast<unsigned>(std::min<std::size_t>(out.size(), 0xFFFFFFFFu));
  for (;;) {
    const unsigned inBefore = s.avail_in, outBefore = s.avail_out;
    const int rc = BZ2_bzDecompress(&s);
    if (rc == BZ_STREAM_END) break;
    if (rc != BZ_OK) {
      error = "corrupt bzip2 data (bzip2 error " + std::to_string(rc) + ")";
      break;
    }
    if (s.avail_in == 0) {
      error = "the bzip2 data ends early";
      break;
    }
    if (s.avail_out == 0 || (s.avail_in == inBefore && s.avail_out == outBefore)) break;
  }
  const auto produced =
      static_cast<std::size_t>(reinterpret_cast<std::uint8_t*>(s.next_out) - out.data());
  BZ2_bzDecompressEnd(&s);
  return produced;
}

std::size_t lz4(const std::uint8_t* in, std::size_t inSize, std::vector<std::uint8_t>& out,
                std::string& error) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    error = "cannot start the LZ4 decoder";
    return 0;
  }
  std::size_t inPos = 0, produced = 0;
  while (produced < out.size()) {
    std::size_t outAvail = out.size() - produced, inAvail = inSize - inPos;
    const std::size_t hint =
        LZ4F_decompress(ctx, out.data() + produced, &outAvail, in + inPos, &inAvail, nullptr);
    produced += outAvail;
    inPos += inAvail;
    if (LZ4F_isError(hint)) {
      error = std::string("corrupt LZ4 data (") + LZ4F_getErrorName(hint) + ")";
      break;
    }
    if (hint == 0 && inPos == inSize) break;  // the last frame ended (frames may be concatenated)
    if (inPos == inSize) {
      error = "the LZ4 data ends early";
      break;
    }
    if (outAvail == 0 && inAvail == 0) break;
  }
  LZ4F_freeDecompressionContext(ctx);
  return produced;
}

std::size_t zstd(const std::uint8_t* in, std::size_t inSize, std::vector<std::uint8_t>& out,
                 std::string& error) {
  ZSTD_DStream* s = ZSTD_createDStream();
  if (!s) {
    error = "cannot start the Zstandard decoder";
    return 0;
  }
  ZSTD_inBuffer src{in, inSize, 0};
  ZSTD_outBuffer dst{out.data(), out.size(), 0};
  std::size_t rc = 1;
  while (src.pos < src.size && dst.pos < dst.size) {
    const std::size_t before = dst.pos + src.pos;
    rc = ZSTD_decompressStream(s, &dst, &src);
    if (ZSTD_isError(rc)) {
      error = std::string("corrupt Zstandard data (") + ZSTD_getErrorName(rc) + ")";
      break;
    }
    if (dst.pos + src.pos == before) break;
  }
  if (error.empty() && rc != 0 && dst.pos < dst.size) error = "the Zstandard data ends early";
  ZSTD_freeDStream(s);
  return dst.pos;
}

}  // namespace

std::unique_ptr<ByteInput> ByteInput::file(const std::string& path) {
  return std::make_unique<FileInput>(path);
}

std::unique_ptr<ByteInput> ByteInput::memory(const std::uint8_t* data, std::size_t size,
                                             std::string name) {
  return std::make_unique<MemoryInput>(data, size, std::move(name));
}

const char* compressionName(ChunkCompression c) {
  switch (c) {
    case ChunkCompression::None:
      return "none";
    case ChunkCompression::Bz2:
      return "bz2";
    case ChunkCompression::Lz4:
      return "lz4";
    case ChunkCompression::Zstd:
      return "zstd";
  }
  return "";
}

namespace {
/// Of a stored (uncompressed) chunk: the bytes that are records, and "" or what is wrong.
std::string storedSize(std::size_t inSize, std::size_t expectedSize, std::size_t& usable) {
  usable = std::min(inSize, expectedSize);
  if (inSize == expectedSize) return "";
  return "holds " + std::to_string(inSize) + " bytes instead of the " +
         std::to_string(expectedSize) + " the container declares";
}
}  // namespace

std::string chunkRecords(ChunkCompression c, const std::uint8_t* in, std::size_t inSize,
                         std::size_t expectedSize, std::vector<std::uint8_t>& buffer,
                         BytesView& records) {
  if (c == ChunkCompression::None) {
    std::string error = storedSize(inSize, expectedSize, records.size);
    records.data = in;
    return error;
  }
  std::string error = decompress(c, in, inSize, expectedSize, buffer);
  records = {buffer.data(), buffer.size()};
  return error;
}

std::string decompress(ChunkCompression c, const std::uint8_t* in, std::size_t inSize,
                       std::size_t expectedSize, std::vector<std::uint8_t>& out) {
  std::string error;
  std::size_t produced = 0;
  if (c == ChunkCompression::None) {
    error = storedSize(inSize, expectedSize, produced);
    out.resize(produced);
    if (produced) std::memcpy(out.data(), in, produced);
    return error;
  }
  out.resize(expectedSize + 1);
  if (c == ChunkCompression::Bz2)
    produced = bz2(in, inSize, out, error);
  else if (c == ChunkCompression::Lz4)
    produced = lz4(in, inSize, out, error);
  else
    produced = zstd(in, inSize, out, error);
  if (produced > expectedSize) {
    error = "decompresses to more than the " + std::to_string(expectedSize) +
            " bytes the container declares";
    produced = expectedSize;
  } else if (error.empty() && produced < expectedSize) {
    error = "decompresses to " + std::to_string(produced) + " bytes instead of the " +
            std::to_string(expectedSize) + " the container declares";
  }
  out.resize(produced);
  return error;
}

}  // namespace strata::rosmsg
