// The same cloud in other PointCloud2 layouts gives the same observation: the fixed-offset
// reading of the drivers' layout and the field-by-field reading of any other (big endian,
// float64, padded and extra fields, integer rings and times), organised and unorganised, point
// clouds and rotating scans; clouds decoded in place; and the two numeric helpers of the
// conversion (the azimuth, the exact k-th smallest) against their references.
#include <strata/rosmsg/codec.h>
#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/pointcloud.h>

#include "azimuth.h"
#include "kth_smallest.h"

#include <mrpt/maps/CPointsMapXYZI.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using namespace strata::rosmsg;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A rotating scan of 16 rings x 900 firings with gaps and intensities, as an organised cloud
/// (x y z intensity ring time, float32 / uint16, the host's byte order).
PointCloud2 organisedScan() {
  mrpt::obs::CObservationRotatingScan s;
  s.rowCount = 16, s.columnCount = 900;
  s.rangeResolution = 0.001;
  s.startAzimuth = -kPi + 0.01, s.azimuthSpan = 899 * 2 * kPi / 900;
  s.sweepDuration = 0.1;
  s.timestamp = toMrptTime(Time{1700000000, 250000000});
  s.rangeImage.resize(16, 900);
  s.intensityImage.resize(16, 900);
  std::mt19937 rng(11);
  for (int r = 0; r < 16; ++r)
    for (int c = 0; c < 900; ++c) {
      const bool sky = (r > 12 && c > 300 && c < 700) || rng() % 17 == 0;
      s.rangeImage(r, c) = sky ? 0 : static_cast<std::uint16_t>(1500 + rng() % 60000);
      s.intensityImage(r, c) = static_cast<std::uint8_t>(rng() % 256);
    }
  return toPointCloud2(s, {-0.26, 0.26}, "velodyne");
}

/// The returns of `organised` as one row, firing by firing (the order of Velodyne's driver).
PointCloud2 firingOrder(const PointCloud2& organised) {
  PointCloud2 c = organised;
  c.data.clear();
  const CloudLayout layout(organised);
  const FieldRef x = *layout.field("x");
  std::size_t n = 0;
  for (std::size_t col = 0; col < layout.cols(); ++col)
    for (std::size_t r = 0; r < layout.rows(); ++r) {
      if (!std::isfinite(layout.read(x, r, col))) continue;
      const std::uint8_t* p = layout.point(r, col);
      c.data.insert(c.data.end(), p, p + organised.pointStep);
      ++n;
    }
  c.height = 1, c.width = static_cast<std::uint32_t>(n);
  c.rowStep = c.pointStep * c.width;
  return c;
}

struct FieldSpec {
  std::string name;
  std::uint8_t datatype;
  std::uint32_t offset;
};

template <class T>
void store(std::uint8_t* p, double v, bool bigEndian) {
  const T t = static_cast<T>(v);
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &t, sizeof(T));
  if (bigEndian) std::reverse(b, b + sizeof(T));
  std::memcpy(p, b, sizeof(T));
}

void storeAs(std::uint8_t* p, std::uint8_t datatype, double v, bool bigEndian) {
  switch (datatype) {
    case PointField::Uint8:
      return store<std::uint8_t>(p, v, bigEndian);
    case PointField::Uint16:
      return store<std::uint16_t>(p, v, bigEndian);
    case PointField::Uint32:
      return store<std::uint32_t>(p, v, bigEndian);
    case PointField::Int32:
      return store<std::int32_t>(p, v, bigEndian);
    case PointField::Float32:
      return store<float>(p, v, bigEndian);
    default:
      return store<double>(p, v, bigEndian);
  }
}

/// `c` rewritten in another layout: the fields of `specs` (those `c` has take its values; the
/// others, extra fields, get junk), `pointStep` and `rowPadding` bytes after each row (junk too).
PointCloud2 relaid(const PointCloud2& c, const std::vector<FieldSpec>& specs,
                   std::uint32_t pointStep, std::uint32_t rowPadding, bool bigEndian) {
  const CloudLayout from(c);
  PointCloud2 out = c;
  out.fields.clear();
  for (const auto& s : specs) out.fields.push_back({s.name, s.offset, s.datatype, 1});
  out.pointStep = pointStep;
  out.rowStep = pointStep * c.width + rowPadding;
  out.isBigendian = bigEndian;
  out.data.assign(static_cast<std::size_t>(out.rowStep) * c.height, 0xA5);
  for (std::size_t r = 0; r < from.rows(); ++r)
    for (std::size_t col = 0; col < from.cols(); ++col) {
      std::uint8_t* p = out.data.data() + r * out.rowStep + col * pointStep;
      for (const auto& s : specs)
        if (const auto f = from.field(s.name))
          storeAs(p + s.offset, s.datatype, from.read(*f, r, col), bigEndian);
    }
  return out;
}

/// The drivers' layout with padding and extra fields between and after (offsets not packed).
PointCloud2 padded(const PointCloud2& c, std::uint8_t ringType = PointField::Uint16) {
  return relaid(c,
                {{"x", PointField::Float32, 0},
                 {"y", PointField::Float32, 4},
                 {"z", PointField::Float32, 8},
                 {"intensity", PointField::Float32, 16},
                 {"reflectivity", PointField::Uint16, 20},
                 {"ring", ringType, 22},
                 {"ambient", PointField::Uint16, 24},
                 {"time", PointField::Float32, 28}},
                48, 13, false);
}

/// Every field big endian, x y z and time in double precision, the ring as int32.
PointCloud2 bigEndianDoubles(const PointCloud2& c) {
  return relaid(c,
                {{"time", PointField::Float64, 0},
                 {"ring", PointField::Int32, 8},
                 {"x", PointField::Float64, 12},
                 {"y", PointField::Float64, 20},
                 {"z", PointField::Float64, 28},
                 {"intensity", PointField::Float32, 36}},
                40, 0, true);
}

struct Converted {
  mrpt::obs::CObservationRotatingScan scan;
  CloudInfo info;
  bool fixed = false;
};

Converted rotating(const PointCloud2& c, bool fixedOffsets) {
  CloudConverter converter;
  converter.setFixedOffsets(fixedOffsets);
  Converted out;
  converter.toRotatingScan(c, CloudLayout(c), mrpt::poses::CPose3D(0, 0, 1, 0, 0, 0), "lidar", {},
                           out.scan, out.info);
  out.fixed = converter.lastReadAtFixedOffsets();
  return out;
}

void expectSame(const Converted& a, const Converted& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.scan.rangeImage, b.scan.rangeImage);
  EXPECT_EQ(a.scan.intensityImage, b.scan.intensityImage);
  EXPECT_EQ(a.scan.startAzimuth, b.scan.startAzimuth);
  EXPECT_EQ(a.scan.azimuthSpan, b.scan.azimuthSpan);
  EXPECT_EQ(a.scan.timestamp, b.scan.timestamp);
  EXPECT_EQ(a.scan.sweepDuration, b.scan.sweepDuration);
  EXPECT_EQ(a.scan.rowCount, b.scan.rowCount);
  EXPECT_EQ(a.scan.columnCount, b.scan.columnCount);
  EXPECT_EQ(a.info.invalidPoints, b.info.invalidPoints);
  EXPECT_EQ(a.info.sharedCells, b.info.sharedCells);
  EXPECT_EQ(a.info.beyondRange, b.info.beyondRange);
  ASSERT_EQ(a.info.ringElevations.size(), b.info.ringElevations.size());
  for (std::size_t r = 0; r < a.info.ringElevations.size(); ++r)
    EXPECT_TRUE(a.info.ringElevations[r] == b.info.ringElevations[r] ||
                (std::isnan(a.info.ringElevations[r]) && std::isnan(b.info.ringElevations[r])))
        << "ring " << r;
}

}  // namespace

TEST(RosmsgCloudLayouts, FixedOffsetsAndFieldByFieldGiveTheSameRotatingScan) {
  const PointCloud2 organised = organisedScan();
  for (const PointCloud2& c : {organised, firingOrder(organised), returnsOnly(organised)}) {
    const std::string what = c.height > 1 ? "organised" : "one row of " + std::to_string(c.width);
    const Converted fixed = rotating(c, true), general = rotating(c, false);
    EXPECT_TRUE(fixed.fixed) << what;
    EXPECT_FALSE(general.fixed) << what;
    expectSame(fixed, general, what);
    EXPECT_GT(fixed.scan.rangeImage.sum(), 0) << what;
  }
}

TEST(RosmsgCloudLayouts, UnusualLayoutsGiveTheSameRotatingScan) {
  const PointCloud2 organised = organisedScan();
  for (const PointCloud2& base : {organised, firingOrder(organised)}) {
    const std::string order = base.height > 1 ? "organised" : "firing order";
    const Converted reference = rotating(base, true);
    ASSERT_TRUE(reference.fixed);

    // Padded, extra fields, row padding: still the drivers' types, so still fixed offsets.
    const Converted pad = rotating(padded(base), true);
    EXPECT_TRUE(pad.fixed);
    expectSame(reference, pad, order + ", padded");
    const Converted ring8 = rotating(padded(base, PointField::Uint8), true);
    EXPECT_TRUE(ring8.fixed);
    expectSame(reference, ring8, order + ", uint8 rings");

    // Big endian, doubles, int32 rings: field by field, the same observation.
    const Converted big = rotating(bigEndianDoubles(base), true);
    EXPECT_FALSE(big.fixed);
    expectSame(reference, big, order + ", big endian doubles");
  }
}

TEST(RosmsgCloudLayouts, IntegerNanosecondTimesBothWays) {
  // Ouster's `t`: uint32 ns after the stamp.
  const PointCloud2 base = firingOrder(organisedScan());
  const CloudLayout layout(base);
  PointCloud2 ns = relaid(base,
                          {{"x", PointField::Float32, 0},
                           {"y", PointField::Float32, 4},
                           {"z", PointField::Float32, 8},
                           {"t", PointField::Uint32, 12},
                           {"ring", PointField::Uint16, 16}},
                          20, 0, false);
  const FieldRef time = *layout.field("time"), t = *CloudLayout(ns).field("t");
  for (std::size_t i = 0; i < base.width; ++i)
    storeAs(ns.data.data() + i * ns.pointStep + t.offset, PointField::Uint32,
            std::round(layout.read(time, 0, i) * 1e9), false);
  const Converted fixed = rotating(ns, true), general = rotating(ns, false);
  EXPECT_TRUE(fixed.fixed);
  EXPECT_FALSE(general.fixed);
  expectSame(fixed, general, "uint32 ns");
  EXPECT_EQ(fixed.info.timeField, "t");
  EXPECT_NEAR(fixed.scan.sweepDuration, rotating(base, true).scan.sweepDuration, 1e-6);
  EXPECT_EQ(fixed.scan.rangeImage, rotating(base, true).scan.rangeImage);
}

TEST(RosmsgCloudLayouts, PointCloudsBothWays) {
  std::vector<float> x, y, z, in;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-20, 20);
  for (int i = 0; i < 5000; ++i)
    x.push_back(i % 97 ? u(rng) : NAN), y.push_back(u(rng)), z.push_back(u(rng)),
        in.push_back(u(rng));
  const PointCloud2 base = toPointCloud2(x, y, z, in, toMrptTime(Time{100, 0}), "cam");
  const PointCloud2 layouts[] = {base,
                                 relaid(base,
                                        {{"x", PointField::Float32, 8},
                                         {"y", PointField::Float32, 0},
                                         {"z", PointField::Float32, 4},
                                         {"intensity", PointField::Float32, 20},
                                         {"extra", PointField::Uint16, 16}},
                                        32, 0, false),
                                 relaid(base,
                                        {{"x", PointField::Float64, 0},
                                         {"y", PointField::Float64, 8},
                                         {"z", PointField::Float64, 16},
                                         {"intensity", PointField::Float32, 24}},
                                        28, 0, true)};
  const bool fixedExpected[] = {true, true, false};
  mrpt::obs::CObservationPointCloud reference;
  CloudInfo info;
  CloudConverter().toPointCloud(base, CloudLayout(base), {}, "cam", {}, reference, info);
  const auto* ref = dynamic_cast<const mrpt::maps::CPointsMapXYZI*>(reference.pointcloud.get());
  ASSERT_NE(ref, nullptr);
  EXPECT_EQ(info.invalidPoints, 52u);
  for (int k = 0; k < 3; ++k)
    for (const bool fixedOffsets : {true, false}) {
      SCOPED_TRACE("layout " + std::to_string(k) + (fixedOffsets ? " fixed" : " by field"));
      CloudConverter converter;
      converter.setFixedOffsets(fixedOffsets);
      mrpt::obs::CObservationPointCloud out;
      converter.toPointCloud(layouts[k], CloudLayout(layouts[k]), {}, "cam", {}, out, info);
      EXPECT_EQ(converter.lastReadAtFixedOffsets(), fixedOffsets && fixedExpected[k]);
      const auto* map = dynamic_cast<const mrpt::maps::CPointsMapXYZI*>(out.pointcloud.get());
      ASSERT_NE(map, nullptr);
      ASSERT_EQ(map->size(), ref->size());
      EXPECT_EQ(map->getPointsBufferRef_x(), ref->getPointsBufferRef_x());
      EXPECT_EQ(map->getPointsBufferRef_y(), ref->getPointsBufferRef_y());
      EXPECT_EQ(map->getPointsBufferRef_z(), ref->getPointsBufferRef_z());
      for (std::size_t i = 0; i < map->size(); i += 101)
        EXPECT_EQ(map->getPointIntensity(i), ref->getPointIntensity(i));
    }
}

TEST(RosmsgCloudLayouts, DecodedInPlaceLikeCopied) {
  const PointCloud2 cloud = firingOrder(organisedScan());
  for (const Encoding e : {Encoding::Ros1, Encoding::Cdr}) {
    const std::vector<std::uint8_t> bytes = encode(e, cloud);
    PointCloud2 copied, inPlace;
    BytesView points;
    decode(e, bytes.data(), bytes.size(), copied);
    const DecodeInfo info = decodeInPlace(e, bytes.data(), bytes.size(), inPlace, points);
    EXPECT_EQ(info.trailingBytes, 0u);
    EXPECT_TRUE(inPlace.data.empty());
    ASSERT_EQ(points.size, copied.data.size());
    EXPECT_GE(points.data, bytes.data());
    EXPECT_LE(points.data + points.size, bytes.data() + bytes.size());
    EXPECT_EQ(std::memcmp(points.data, copied.data.data(), points.size), 0);
    EXPECT_EQ(inPlace.width, copied.width);
    EXPECT_EQ(inPlace.pointStep, copied.pointStep);
    ASSERT_EQ(inPlace.fields.size(), copied.fields.size());
    Converted a, b;
    toRotatingScan(copied, CloudLayout(copied), {}, "v", {}, a.scan, a.info);
    toRotatingScan(inPlace, CloudLayout(inPlace, points.data, points.size), {}, "v", {}, b.scan,
                   b.info);
    expectSame(a, b, encodingName(e));
    // A view too short for its points is refused as a copied cloud is.
    EXPECT_THROW(CloudLayout(inPlace, points.data, points.size - 1), ConversionError);
    // Every truncation is a WireError, in place too.
    for (std::size_t n = 0; n < bytes.size(); n += 997)
      EXPECT_THROW(decodeInPlace(e, bytes.data(), n, inPlace, points), WireError) << n;
  }
}

TEST(RosmsgCloudLayouts, AzimuthIsAsCloseAsFloatAtan2) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-100, 100);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    float y = u(rng), x = u(rng);
    if (i % 7 == 0) y *= 1e-5f;
    if (i % 11 == 0) x *= 1e-6f;
    if (i % 13 == 0) y = x;
    const double exact = std::atan2(static_cast<double>(y), static_cast<double>(x));
    worst = std::max(worst, std::fabs(static_cast<double>(azimuthOf(y, x)) - exact));
  }
  EXPECT_LT(worst, 3e-7);
  const float zero = 0.0f;
  for (const float y : {zero, -zero, 1.0f, -1.0f})
    for (const float x : {zero, -zero, 1.0f, -1.0f})
      EXPECT_EQ(azimuthOf(y, x), static_cast<float>(std::atan2(y, x))) << y << " " << x;
  EXPECT_TRUE(std::signbit(azimuthOf(-zero, 1.0f)));
}

TEST(RosmsgCloudLayouts, KthSmallestIsNthElement) {
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0175, 1e-7);
  std::vector<double> inside;
  for (const std::size_t n : {10u, 999u, 1024u, 5000u, 60000u}) {
    std::vector<double> spread(n), peaked(n), ties(n), unsampled(n);
    for (std::size_t i = 0; i < n; ++i) {
      spread[i] = std::uniform_real_distribution<double>(-3, 3)(rng);
      peaked[i] = i % 50 ? noise(rng) : 0.0175 * (2 + static_cast<double>(rng() % 200));
      ties[i] = static_cast<double>(rng() % 3);
      // The sample (every 64th value) sees only zeros: its bracket misses the median.
      unsampled[i] = i % 64 ? 1.0 + static_cast<double>(i) : 0.0;
    }
    std::vector<double> sorted = spread;
    std::sort(sorted.begin(), sorted.end());
    for (auto* v : {&spread, &peaked, &ties, &sorted, &unsampled})
      for (const std::size_t k : {std::size_t{0}, n / 2, n - 1}) {
        std::vector<double> a = *v, b = *v;
        std::nth_element(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(k), b.end());
        EXPECT_EQ(kthSmallest(a.data(), a.size(), k, inside), b[k]) << n << " " << k;
      }
  }
}
