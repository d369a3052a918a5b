#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/pointcloud.h>

#include "cloud_points.h"

#include <mrpt/maps/CColouredPointsMap.h>
#include <mrpt/maps/CPointsMapXYZI.h>
#include <mrpt/maps/CSimplePointsMap.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace strata::rosmsg {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool hostIsBigEndian() {
  const std::uint16_t one = 1;
  std::uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

template <class T>
T loadAs(const std::uint8_t* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (swap && sizeof(T) > 1) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
  }
  return v;
}

void appendField(PointCloud2& c, const char* name, std::uint8_t type) {
  c.fields.push_back({name, c.pointStep, type, 1});
  c.pointStep += static_cast<std::uint32_t>(pointFieldSize(type));
}

void put(std::uint8_t* p, const PointField& f, float v) { std::memcpy(p + f.offset, &v, 4); }

}  // namespace

// Layout ------------------------------------------------------------------------------------

CloudLayout::CloudLayout(const PointCloud2& cloud)
    : CloudLayout(cloud, cloud.data.data(), cloud.data.size()) {}

CloudLayout::CloudLayout(const PointCloud2& cloud, const std::uint8_t* data, std::size_t dataSize)
    : cloud_(cloud), data_(data), rows_(cloud.height), cols_(cloud.width) {
  swap_ = cloud.isBigendian != hostIsBigEndian();
  for (const auto& f : cloud.fields) {
    const std::size_t size = pointFieldSize(f.datatype);
    if (size == 0)
      throw ConversionError("point field '" + f.name + "' has the unknown datatype " +
                            std::to_string(f.datatype));
    if (static_cast<std::uint64_t>(f.offset) + size * std::max<std::uint32_t>(f.count, 1) >
        cloud.pointStep)
      throw ConversionError("point field '" + f.name + "' at byte " + std::to_string(f.offset) +
                            " does not fit the point step of " + std::to_string(cloud.pointStep));
  }
  if (size() == 0) return;
  const std::uint64_t rowBytes = static_cast<std::uint64_t>(cols_) * cloud.pointStep;
  if (rows_ > 1 && cloud.rowStep < rowBytes)
    throw ConversionError("a row step of " + std::to_string(cloud.rowStep) + " bytes for " +
                          std::to_string(cols_) + " points of " + std::to_string(cloud.pointStep) +
                          " bytes");
  const std::uint64_t needed = static_cast<std::uint64_t>(rows_ - 1) * cloud.rowStep + rowBytes;
  if (needed > dataSize)
    throw ConversionError("a cloud of " + std::to_string(rows_) + " x " + std::to_string(cols_) +
                          " points needs " + std::to_string(needed) + " bytes of data, it has " +
                          std::to_string(dataSize));
}

std::optional<FieldRef> CloudLayout::field(const std::string& name) const {
  for (const auto& f : cloud_.fields)
    if (f.name == name) return FieldRef{f.offset, f.datatype};
  return std::nullopt;
}

std::optional<std::pair<std::string, FieldRef>> CloudLayout::firstField(
    const std::vector<std::string>& names) const {
  for (const auto& n : names)
    if (auto f = field(n)) return std::make_pair(n, *f);
  return std::nullopt;
}

namespace {
template <class T, bool Swap>
double loadField(const std::uint8_t* p) {
  return static_cast<double>(loadAs<T>(p, Swap));
}
template <bool Swap>
double (*loaderFor(std::uint8_t datatype))(const std::uint8_t*) {
  switch (datatype) {
    case PointField::Int8:
      return &loadField<std::int8_t, false>;
    case PointField::Uint8:
      return &loadField<std::uint8_t, false>;
    case PointField::Int16:
      return &loadField<std::int16_t, Swap>;
    case PointField::Uint16:
      return &loadField<std::uint16_t, Swap>;
    case PointField::Int32:
      return &loadField<std::int32_t, Swap>;
    case PointField::Uint32:
      return &loadField<std::uint32_t, Swap>;
    case PointField::Float32:
      return &loadField<float, Swap>;
    default:
      return &loadField<double, Swap>;
  }
}
}  // namespace

FieldReader CloudLayout::reader(const FieldRef& f) const {
  return {f.offset, swap_ ? loaderFor<true>(f.datatype) : loaderFor<false>(f.datatype)};
}

const std::uint8_t* CloudLayout::point(std::size_t row, std::size_t col) const {
  return data_ + row * static_cast<std::size_t>(cloud_.rowStep) +
         col * static_cast<std::size_t>(cloud_.pointStep);
}

double CloudLayout::read(const FieldRef& f, std::size_t row, std::size_t col) const {
  const std::uint8_t* p = point(row, col) + f.offset;
  switch (f.datatype) {
    case PointField::Int8:
      return loadAs<std::int8_t>(p, false);
    case PointField::Uint8:
      return loadAs<std::uint8_t>(p, false);
    case PointField::Int16:
      return loadAs<std::int16_t>(p, swap_);
    case PointField::Uint16:
      return loadAs<std::uint16_t>(p, swap_);
    case PointField::Int32:
      return loadAs<std::int32_t>(p, swap_);
    case PointField::Uint32:
      return loadAs<std::uint32_t>(p, swap_);
    case PointField::Float32:
      return loadAs<float>(p, swap_);
    default:
      return loadAs<double>(p, swap_);
  }
}

// Writing ------------------------------------------------------------------------------------

namespace {

/// An organised cloud of rows x cols with x, y, z, [intensity], ring, time; every point NaN.
PointCloud2 organisedCloud(std::size_t rows, std::size_t cols, bool withIntensity,
                           mrpt::Clock::time_point stamp, const std::string& frameId) {
  PointCloud2 c;
  c.header.stamp = toRosTime(stamp);
  c.header.frameId = frameId;
  c.height = static_cast<std::uint32_t>(rows);
  c.width = static_cast<std::uint32_t>(cols);
  appendField(c, "x", PointField::Float32);
  appendField(c, "y", PointField::Float32);
  appendField(c, "z", PointField::Float32);
  if (withIntensity) appendField(c, "intensity", PointField::Float32);
  appendField(c, "ring", PointField::Uint16);
  c.pointStep += 2;  // keeps `time` 4-byte aligned, as PCL's point types do
  appendField(c, "time", PointField::Float32);
  c.isBigendian = hostIsBigEndian();
  c.rowStep = c.pointStep * c.width;
  c.data.assign(static_cast<std::size_t>(c.rowStep) * rows, 0);
  c.isDense = false;
  for (std::size_t i = 0; i < rows * cols; ++i) {
    std::uint8_t* p = c.data.data() + i * c.pointStep;
    for (int k = 0; k < 3; ++k) put(p, c.fields[k], kNaN);
  }
  return c;
}

/// Sets point (row, col): position, ring = row, time, intensity.
void setPoint(PointCloud2& c, std::size_t row, std::size_t col, float x, float y, float z,
              float time, float intensity) {
  std::uint8_t* p = c.data.data() + row * c.rowStep + col * c.pointStep;
  put(p, c.fields[0], x);
  put(p, c.fields[1], y);
  put(p, c.fields[2], z);
  std::size_t k = 3;
  if (c.fields[k].name == "intensity") put(p, c.fields[k++], intensity);
  const auto ring = static_cast<std::uint16_t>(row);
  std::memcpy(p + c.fields[k].offset, &ring, 2);
  put(p, c.fields[k + 1], time);
}

/// Only the ring and time of every point (no-returns too).
void stampRingsAndTimes(PointCloud2& c, double sweep) {
  const std::size_t ringField = c.fields.size() - 2;
  for (std::size_t r = 0; r < c.height; ++r)
    for (std::size_t col = 0; col < c.width; ++col) {
      std::uint8_t* p = c.data.data() + r * c.rowStep + col * c.pointStep;
      const auto ring = static_cast<std::uint16_t>(r);
      std::memcpy(p + c.fields[ringField].offset, &ring, 2);
      put(p, c.fields[ringField + 1],
          static_cast<float>(sweep * static_cast<double>(col) / static_cast<double>(c.width)));
    }
}

}  // namespace

PointCloud2 toPointCloud2(const mrpt::obs::CObservation3DRangeScan& scan,
                          const SphericalRangeImageLayout& layout, double sweepDuration,
                          const std::string& frameId) {
  const std::size_t rows = static_cast<std::size_t>(scan.rangeImage.rows());
  const std::size_t cols = static_cast<std::size_t>(scan.rangeImage.cols());
  PointCloud2 c = organisedCloud(rows, cols, false, scan.timestamp, frameId);
  stampRingsAndTimes(c, sweepDuration);
  auto timeOf = [&](std::size_t col) {
    return static_cast<float>(sweepDuration * static_cast<double>(col) / static_cast<double>(cols));
  };
  std::vector<bool> done(rows * cols, false);
  const bool indexed = scan.hasPoints3D && scan.points3D_idxs_x.size() == scan.points3D_x.size() &&
                       scan.points3D_idxs_y.size() == scan.points3D_x.size();
  if (indexed)
    for (std::size_t k = 0; k < scan.points3D_x.size(); ++k) {
      const std::size_t col = scan.points3D_idxs_x[k], row = scan.points3D_idxs_y[k];
      if (row >= rows || col >= cols || done[row * cols + col]) continue;
      setPoint(c, row, col, scan.points3D_x[k], scan.points3D_y[k], scan.points3D_z[k], timeOf(col),
               0);
      done[row * cols + col] = true;
    }
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t col = 0; col < cols; ++col) {
      const auto units = scan.rangeImage(static_cast<int>(r), static_cast<int>(col));
      if (units == 0 || done[r * cols + col]) continue;
      const double d = units * static_cast<double>(scan.rangeUnits);
      const auto dir = layout.direction(static_cast<double>(r), static_cast<double>(col));
      setPoint(c, r, col, static_cast<float>(d * dir.x), static_cast<float>(d * dir.y),
               static_cast<float>(d * dir.z), timeOf(col), 0);
    }
  return c;
}

PointCloud2 toPointCloud2(const mrpt::obs::CObservationRotatingScan& scan,
                          const std::vector<double>& elevations, const std::string& frameId) {
  const std::size_t rows = scan.rowCount, cols = scan.columnCount;
  if (static_cast<std::size_t>(scan.rangeImage.rows()) != rows ||
      static_cast<std::size_t>(scan.rangeImage.cols()) != cols)
    throw ConversionError("a rotating scan whose range image is not rowCount x columnCount");
  if (elevations.size() != rows && elevations.size() != 2)
    throw ConversionError("a rotating scan of " + std::to_string(rows) + " rings needs one " +
                          "elevation per ring or two (lowest, highest); " +
                          std::to_string(elevations.size()) + " given");
  const bool withIntensity = scan.intensityImage.rows() == scan.rangeImage.rows() &&
                             scan.intensityImage.cols() == scan.rangeImage.cols() &&
                             scan.intensityImage.rows() > 0;
  PointCloud2 c = organisedCloud(rows, cols, withIntensity, scan.timestamp, frameId);
  stampRingsAndTimes(c, scan.sweepDuration);
  const double step = cols > 1 ? scan.azimuthSpan / static_cast<double>(cols - 1) : 0.0;
  for (std::size_t r = 0; r < rows; ++r) {
    const double el = elevations.size() == rows
                          ? elevations[r]
                          : elevations[0] + (elevations[1] - elevations[0]) *
                                                static_cast<double>(r) /
                                                static_cast<double>(rows > 1 ? rows - 1 : 1);
    for (std::size_t col = 0; col < cols; ++col) {
      const auto units = scan.rangeImage(static_cast<int>(r), static_cast<int>(col));
      if (units == 0) continue;
      const double d = units * scan.rangeResolution;
      const double az = scan.startAzimuth + step * static_cast<double>(col);
      const float t = static_cast<float>(scan.sweepDuration * static_cast<double>(col) /
                                         static_cast<double>(cols));
      const float in =
          withIntensity ? scan.intensityImage(static_cast<int>(r), static_cast<int>(col)) : 0;
      setPoint(c, r, col, static_cast<float>(d * std::cos(el) * std::cos(az)),
               static_cast<float>(d * std::cos(el) * std::sin(az)),
               static_cast<float>(d * std::sin(el)), t, in);
    }
  }
  return c;
}

PointCloud2 returnsOnly(const PointCloud2& organised) {
  PointCloud2 c = organised;
  c.data.clear();
  const CloudLayout layout(organised);
  const cloud_points::Fields f = cloud_points::xyzFields(layout);
  std::size_t n = 0;
  for (std::size_t r = 0; r < layout.rows(); ++r)
    for (std::size_t col = 0; col < layout.cols(); ++col) {
      if (!std::isfinite(layout.read(f.x, r, col))) continue;
      const std::uint8_t* p =
          organised.data.data() + r * organised.rowStep + col * organised.pointStep;
      c.data.insert(c.data.end(), p, p + organised.pointStep);
      ++n;
    }
  c.height = 1;
  c.width = static_cast<std::uint32_t>(n);
  c.rowStep = c.pointStep * c.width;
  c.isDense = true;
  return c;
}

namespace {

/// x, y, z (+ intensity) (+ rgb packed as PCL and RViz read it: a float32 field whose bytes
/// are the uint32 0x00RRGGBB).
PointCloud2 unorganisedCloud(const std::vector<float>& x, const std::vector<float>& y,
                             const std::vector<float>& z, const std::vector<float>& intensity,
                             const std::vector<std::uint32_t>& rgb, mrpt::Clock::time_point stamp,
                             const std::string& frameId) {
  PointCloud2 c;
  c.header.stamp = toRosTime(stamp);
  c.header.frameId = frameId;
  const std::size_t n = std::min({x.size(), y.size(), z.size()});
  const bool withIntensity = intensity.size() >= n && !intensity.empty();
  const bool withColour = rgb.size() >= n && !rgb.empty();
  c.height = 1;
  c.width = static_cast<std::uint32_t>(n);
  appendField(c, "x", PointField::Float32);
  appendField(c, "y", PointField::Float32);
  appendField(c, "z", PointField::Float32);
  if (withIntensity) appendField(c, "intensity", PointField::Float32);
  if (withColour) appendField(c, "rgb", PointField::Float32);
  c.isBigendian = hostIsBigEndian();
  c.rowStep = c.pointStep * c.width;
  c.data.resize(c.rowStep);
  c.isDense = true;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = c.data.data() + i * c.pointStep;
    put(p, c.fields[0], x[i]);
    put(p, c.fields[1], y[i]);
    put(p, c.fields[2], z[i]);
    if (withIntensity) put(p, c.fields[3], intensity[i]);
    if (withColour) std::memcpy(p + c.fields.back().offset, &rgb[i], 4);
    c.isDense = c.isDense && std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]);
  }
  return c;
}

std::uint32_t rgbByte(float v) {
  return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

}  // namespace

PointCloud2 toPointCloud2(const std::vector<float>& x, const std::vector<float>& y,
                          const std::vector<float>& z, const std::vector<float>& intensity,
                          mrpt::Clock::time_point stamp, const std::string& frameId) {
  return unorganisedCloud(x, y, z, intensity, {}, stamp, frameId);
}

PointCloud2 toPointCloud2(const mrpt::maps::CPointsMap& points, mrpt::Clock::time_point stamp,
                          const std::string& frameId) {
  auto copy = [](const auto& buffer) { return std::vector<float>(buffer.begin(), buffer.end()); };
  std::vector<float> intensity;
  std::vector<std::uint32_t> rgb;
  if (const auto* xyzi = dynamic_cast<const mrpt::maps::CPointsMapXYZI*>(&points))
    for (std::size_t i = 0; i < xyzi->size(); ++i) intensity.push_back(xyzi->getPointIntensity(i));
  if (const auto* coloured = dynamic_cast<const mrpt::maps::CColouredPointsMap*>(&points))
    for (std::size_t i = 0; i < coloured->size(); ++i) {
      float r = 0, g = 0, b = 0;
      coloured->getPointColor(i, r, g, b);
      rgb.push_back(rgbByte(r) << 16 | rgbByte(g) << 8 | rgbByte(b));
    }
  return unorganisedCloud(copy(points.getPointsBufferRef_x()), copy(points.getPointsBufferRef_y()),
                          copy(points.getPointsBufferRef_z()), intensity, rgb, stamp, frameId);
}

}  // namespace strata::rosmsg
