/// @file codec.h
/// Encoding and decoding of the messages of messages.h in either wire format (wire.h).
///
/// The field order of each message is written once (src/message_layouts.h) and used by the
/// ROS 1 and CDR readers and writers alike. Decoding is bounded by the input: any malformed
/// buffer raises WireError, never reads outside it, and never allocates more than a small
/// multiple of its size.
#pragma once

#include <strata/rosmsg/messages.h>
#include <strata/rosmsg/wire.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace strata::rosmsg {

enum class Encoding {
  Ros1,  ///< ROS 1 serialization (bags, roscpp)
  Cdr,   ///< CDR (ROS 2, MCAP `cdr`)
};
/// "ros1", "cdr" (the MCAP message_encoding names).
const char* encodingName(Encoding encoding);

/// What decoding left over: bytes after the last field (some writers pad CDR to 4 or 8 bytes).
struct DecodeInfo {
  std::size_t trailingBytes = 0;
};

/// Decode one message of type T (one of messages.h's topic types, or TransformStamped).
/// Throws WireError.
template <class T>
DecodeInfo decode(Encoding encoding, const std::uint8_t* data, std::size_t size, T& out);

/// Bytes viewed in a buffer (not copied): valid while that buffer is.
struct BytesView {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// Decode a sensor_msgs/PointCloud2 but its point bytes: `out.data` is left empty and `points`
/// views them in `data` (a cloud's points are most of its message: this saves copying them).
/// Throws WireError as decode() does.
DecodeInfo decodeInPlace(Encoding encoding, const std::uint8_t* data, std::size_t size,
                         PointCloud2& out, BytesView& points);

/// Encode one message of type T.
template <class T>
std::vector<std::uint8_t> encode(Encoding encoding, const T& message);

}  // namespace strata::rosmsg
