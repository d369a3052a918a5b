// How a conversion reads a cloud's points: through per-field readers (any datatype, byte order
// and offset) or, for the layout drivers write (x, y, z as float32 in the host's byte order, the
// ring as uint8 or uint16, the time as float32 or uint32, intensity as float32), at fixed offsets
// as those types. Both hand out the same doubles (float32 and integers convert exactly), so the
// conversion code above them, written once as a template, gives the same observation either way.
#pragma once

#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/pointcloud.h>

#include <cstdint>
#include <cstring>
#include <optional>

namespace strata::rosmsg::cloud_points {

/// The fields a conversion reads (ring, time, intensity absent: not read).
struct Fields {
  FieldRef x, y, z;
  std::optional<FieldRef> ring, time, intensity;
};

/// The x, y, z fields, or a ConversionError naming what is missing.
inline Fields xyzFields(const CloudLayout& layout) {
  auto x = layout.field("x"), y = layout.field("y"), z = layout.field("z");
  if (!x || !y || !z) throw ConversionError("a point cloud without x, y and z fields");
  return {*x, *y, *z, std::nullopt, std::nullopt, std::nullopt};
}

/// Any layout: each field through a FieldReader (datatype and byte order chosen once).
class AnyLayout {
 public:
  AnyLayout(const CloudLayout& layout, const Fields& f)
      : x_(layout.reader(f.x)),
        y_(layout.reader(f.y)),
        z_(layout.reader(f.z)),
        ring_(f.ring ? layout.reader(*f.ring) : FieldReader{}),
        time_(f.time ? layout.reader(*f.time) : FieldReader{}),
        intensity_(f.intensity ? layout.reader(*f.intensity) : FieldReader{}) {}
  double x(const std::uint8_t* p) const { return x_(p); }
  double y(const std::uint8_t* p) const { return y_(p); }
  double z(const std::uint8_t* p) const { return z_(p); }
  double ring(const std::uint8_t* p) const { return ring_(p); }
  double time(const std::uint8_t* p) const { return time_(p); }
  double intensity(const std::uint8_t* p) const { return intensity_(p); }

 private:
  FieldReader x_, y_, z_, ring_, time_, intensity_;
};

/// The drivers' layout: fields read as `Ring` and `Time` (x, y, z, intensity as float) at their
/// offsets, in the host's byte order.
template <class Ring, class Time>
class FixedLayout {
 public:
  explicit FixedLayout(const Fields& f)
      : x_(f.x.offset),
        y_(f.y.offset),
        z_(f.z.offset),
        ring_(f.ring ? f.ring->offset : 0),
        time_(f.time ? f.time->offset : 0),
        intensity_(f.intensity ? f.intensity->offset : 0) {}
  double x(const std::uint8_t* p) const { return load<float>(p + x_); }
  double y(const std::uint8_t* p) const { return load<float>(p + y_); }
  double z(const std::uint8_t* p) const { return load<float>(p + z_); }
  double ring(const std::uint8_t* p) const { return load<Ring>(p + ring_); }
  double time(const std::uint8_t* p) const { return load<Time>(p + time_); }
  double intensity(const std::uint8_t* p) const { return load<float>(p + intensity_); }

 private:
  template <class T>
  static double load(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  }
  std::uint32_t x_, y_, z_, ring_, time_, intensity_;
};

/// Calls `fn(points)` with the fixed-offset reader when the layout and `fields` allow it and
/// `fast` is set, else with the per-field one; returns whether the fixed one was used.
template <class Fn>
bool withPointReader(const CloudLayout& layout, const Fields& f, bool fast, Fn&& fn) {
  auto is = [](const std::optional<FieldRef>& r, std::uint8_t type) {
    return !r || r->datatype == type;
  };
  const bool fixed = fast && !layout.swapped() && f.x.datatype == PointField::Float32 &&
                     f.y.datatype == PointField::Float32 && f.z.datatype == PointField::Float32 &&
                     is(f.intensity, PointField::Float32) &&
                     (is(f.ring, PointField::Uint16) || is(f.ring, PointField::Uint8)) &&
                     (is(f.time, PointField::Float32) || is(f.time, PointField::Uint32));
  if (!fixed) {
    fn(AnyLayout(layout, f));
    return false;
  }
  const bool ring8 = f.ring && f.ring->datatype == PointField::Uint8;
  const bool time32 = f.time && f.time->datatype == PointField::Uint32;
  if (ring8 && time32)
    fn(FixedLayout<std::uint8_t, std::uint32_t>(f));
  else if (ring8)
    fn(FixedLayout<std::uint8_t, float>(f));
  else if (time32)
    fn(FixedLayout<std::uint16_t, std::uint32_t>(f));
  else
    fn(FixedLayout<std::uint16_t, float>(f));
  return true;
}

}  // namespace strata::rosmsg::cloud_points
