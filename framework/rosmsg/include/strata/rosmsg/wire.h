/// @file wire.h
/// The two wire formats of ROS messages, as readers and writers of the primitive fields:
///
/// - **ROS 1** (bags, roscpp): little-endian, packed (no alignment); strings and variable-length
///   arrays are preceded by a uint32 count (strings without a terminating NUL); `time` is uint32
///   seconds + uint32 nanoseconds; std_msgs/Header starts with a uint32 `seq`.
/// - **CDR** (ROS 2, MCAP's `cdr` message encoding; OMG XCDR version 1 and 2, plain
///   encapsulation): a 4-byte encapsulation header (0x00, kind, options) selects the byte order
///   (kind 0/6 big-endian, 1/7 little-endian) and the version (kinds 6, 7: XCDR2, whose 8-byte
///   primitives align to 4 instead of 8). Every primitive is aligned to its size, counted from
///   the end of the encapsulation header; strings are a uint32 length *including* the
///   terminating NUL, then the bytes; sequences a uint32 count; `builtin_interfaces/Time` is
///   int32 seconds + uint32 nanoseconds; std_msgs/Header has no `seq`.
///
/// Readers never read past their buffer and never allocate more than the bytes left can hold
/// (every count is checked against the remaining size times the element's smallest encoding),
/// so any input, however corrupt, ends in a WireError. The message layouts (field order) are
/// written once, in the codec, over these four classes.
#pragma once

#include <strata/rosmsg/messages.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace strata::rosmsg {

/// A message that does not decode: truncated, a count larger than the bytes left, a bad
/// encapsulation header. The message says what and at which byte offset.
class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
template <class T>
T byteSwapped(T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  std::memcpy(&v, b, sizeof(T));
  return v;
}
}  // namespace detail

/// Bounds-checked reading of a byte buffer, shared by both readers.
class ByteCursor {
 public:
  ByteCursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  /// Pointer to the next `n` bytes, consumed; WireError when fewer are left.
  const std::uint8_t* take(std::size_t n, const char* what);
  /// `n`, the count just read, when `n` elements of `minElementBytes` fit the bytes left;
  /// WireError otherwise (bounds every allocation by the input's size).
  std::size_t checkCount(std::uint32_t n, std::size_t minElementBytes) const;
  /// Skip to the next multiple of `alignment` counted from `origin` (CDR padding).
  void alignTo(std::size_t alignment, std::size_t origin);

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Reads ROS 1 serialized fields.
class Ros1Reader {
 public:
  static constexpr bool kReading = true;
  static constexpr bool kHeaderHasSeq = true;
  Ros1Reader(const std::uint8_t* data, std::size_t size) : in_(data, size) {}

  template <class T>
  void value(T& v) {
    static_assert(std::is_arithmetic_v<T>);
    if constexpr (std::is_same_v<T, bool>) {
      v = *in_.take(1, "bool") != 0;
    } else {
      std::memcpy(&v, in_.take(sizeof(T), "number"), sizeof(T));
    }
  }
  void text(std::string& s);
  void time(Time& t);
  /// A sequence's element count, checked against the bytes left (`minElementBytes` each).
  std::size_t count(std::size_t minElementBytes);
  template <class T>
  void numbers(std::vector<T>& v) {
    const std::size_t n = count(sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), in_.take(n * sizeof(T), "array"), n * sizeof(T));
  }
  /// A uint8 sequence left in the buffer: `data` points at its `size` bytes.
  void bytesInPlace(const std::uint8_t*& data, std::size_t& size) {
    size = count(1);
    data = in_.take(size, "array");
  }
  template <class T, std::size_t N>
  void fixed(std::array<T, N>& a) {
    std::memcpy(a.data(), in_.take(N * sizeof(T), "fixed array"), N * sizeof(T));
  }
  std::size_t remaining() const { return in_.remaining(); }

 private:
  ByteCursor in_;
};

/// Writes ROS 1 serialized fields (appending to `out`).
class Ros1Writer {
 public:
  static constexpr bool kReading = false;
  static constexpr bool kHeaderHasSeq = true;
  explicit Ros1Writer(std::vector<std::uint8_t>& out) : out_(out) {}

  template <class T>
  void value(const T& v) {
    static_assert(std::is_arithmetic_v<T>);
    if constexpr (std::is_same_v<T, bool>) {
      out_.push_back(v ? 1 : 0);
    } else {
      append(&v, sizeof(T));
    }
  }
  void text(const std::string& s);
  void time(const Time& t);
  void count(std::size_t n);
  template <class T>
  void numbers(const std::vector<T>& v) {
    count(v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  template <class T, std::size_t N>
  void fixed(const std::array<T, N>& a) {
    append(a.data(), N * sizeof(T));
  }

 private:
  void append(const void* p, std::size_t n);
  std::vector<std::uint8_t>& out_;
};

/// Reads CDR (XCDR1 or XCDR2, either byte order) after its encapsulation header.
class CdrReader {
 public:
  static constexpr bool kReading = true;
  static constexpr bool kHeaderHasSeq = false;
  /// Reads the encapsulation header; WireError for a kind this reader does not decode.
  CdrReader(const std::uint8_t* data, std::size_t size);

  template <class T>
  void value(T& v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    if constexpr (std::is_same_v<T, bool>) {
      v = *in_.take(1, "bool") != 0;
    } else {
      std::memcpy(&v, in_.take(sizeof(T), "number"), sizeof(T));
      if (bigEndian_) v = detail::byteSwapped(v);
    }
  }
  void text(std::string& s);
  void time(Time& t);
  std::size_t count(std::size_t minElementBytes);
  template <class T>
  void numbers(std::vector<T>& v) {
    const std::size_t n = count(sizeof(T));
    v.resize(n);
    if (n) bulk(v.data(), n);
  }
  /// A uint8 sequence left in the buffer (bytes need no swapping nor alignment).
  void bytesInPlace(const std::uint8_t*& data, std::size_t& size) {
    size = count(1);
    data = in_.take(size, "array");
  }
  template <class T, std::size_t N>
  void fixed(std::array<T, N>& a) {
    bulk(a.data(), N);
  }
  std::size_t remaining() const { return in_.remaining(); }
  bool bigEndian() const { return bigEndian_; }
  bool xcdr2() const { return maxAlign_ == 4; }

 private:
  void align(std::size_t n) { in_.alignTo(n < maxAlign_ ? n : maxAlign_, 4); }
  template <class T>
  void bulk(T* dst, std::size_t n) {
    align(sizeof(T));
    std::memcpy(dst, in_.take(n * sizeof(T), "array"), n * sizeof(T));
    if (bigEndian_ && sizeof(T) > 1)
      for (std::size_t i = 0; i < n; ++i) dst[i] = detail::byteSwapped(dst[i]);
  }
  ByteCursor in_;
  bool bigEndian_ = false;
  std::size_t maxAlign_ = 8;
};

/// Writes little-endian XCDR1 (encapsulation 0x00 0x01 0x00 0x00, what ROS 2's rmw writes).
class CdrWriter {
 public:
  static constexpr bool kReading = false;
  static constexpr bool kHeaderHasSeq = false;
  /// Appends the encapsulation header to `out` (which should be empty).
  explicit CdrWriter(std::vector<std::uint8_t>& out);

  template <class T>
  void value(const T& v) {
    static_assert(std::is_arithmetic_v<T>);
    align(sizeof(T));
    if constexpr (std::is_same_v<T, bool>) {
      out_.push_back(v ? 1 : 0);
    } else {
      append(&v, sizeof(T));
    }
  }
  void text(const std::string& s);
  void time(const Time& t);
  void count(std::size_t n);
  template <class T>
  void numbers(const std::vector<T>& v) {
    count(v.size());
    align(sizeof(T));
    append(v.data(), v.size() * sizeof(T));
  }
  template <class T, std::size_t N>
  void fixed(const std::array<T, N>& a) {
    align(sizeof(T));
    append(a.data(), N * sizeof(T));
  }

 private:
  void align(std::size_t n);
  void append(const void* p, std::size_t n);
  std::vector<std::uint8_t>& out_;
  std::size_t origin_ = 0;  // index in out_ where alignment counts from
};

}  // namespace strata::rosmsg
