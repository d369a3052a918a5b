#include <strata/rosmsg/codec.h>

#include "message_layouts.h"

namespace strata::rosmsg {

const char* encodingName(Encoding encoding) { return encoding == Encoding::Ros1 ? "ros1" : "cdr"; }

namespace {
/// Reads `m` (a message, or a layout's view of one) in `encoding`.
template <class M>
DecodeInfo read(Encoding encoding, const std::uint8_t* data, std::size_t size, M& m) {
  DecodeInfo info;
  if (encoding == Encoding::Ros1) {
    Ros1Reader r(data, size);
    layout::message(r, m);
    info.trailingBytes = r.remaining();
  } else {
    CdrReader r(data, size);
    layout::message(r, m);
    info.trailingBytes = r.remaining();
  }
  return info;
}
}  // namespace

template <class T>
DecodeInfo decode(Encoding encoding, const std::uint8_t* data, std::size_t size, T& out) {
  out = T{};
  return read(encoding, data, size, out);
}

DecodeInfo decodeInPlace(Encoding encoding, const std::uint8_t* data, std::size_t size,
                         PointCloud2& out, BytesView& points) {
  out = PointCloud2{};
  points = BytesView{};
  layout::PointCloud2InPlace m{out, points};
  return read(encoding, data, size, m);
}

template <class T>
std::vector<std::uint8_t> encode(Encoding encoding, const T& message) {
  std::vector<std::uint8_t> out;
  if (encoding == Encoding::Ros1) {
    Ros1Writer w(out);
    layout::message(w, message);
  } else {
    CdrWriter w(out);
    layout::message(w, message);
  }
  return out;
}

#define STRATA_ROSMSG_CODEC(T)                                                   \
  template DecodeInfo decode<T>(Encoding, const std::uint8_t*, std::size_t, T&); \
  template std::vector<std::uint8_t> encode<T>(Encoding, const T&);
STRATA_ROSMSG_CODEC(LaserScan)
STRATA_ROSMSG_CODEC(PointCloud2)
STRATA_ROSMSG_CODEC(Imu)
STRATA_ROSMSG_CODEC(Odometry)
STRATA_ROSMSG_CODEC(TransformStamped)
STRATA_ROSMSG_CODEC(TFMessage)
STRATA_ROSMSG_CODEC(PoseStamped)
STRATA_ROSMSG_CODEC(PoseWithCovarianceStamped)
STRATA_ROSMSG_CODEC(Path)
STRATA_ROSMSG_CODEC(OccupancyGrid)
STRATA_ROSMSG_CODEC(String)
#undef STRATA_ROSMSG_CODEC

}  // namespace strata::rosmsg
