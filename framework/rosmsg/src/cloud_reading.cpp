// PointCloud2 -> MRPT observations (pointcloud.h): a point cloud, or a rotating scan organised
// by ring and firing. The conversions are written once over a point reader (cloud_points.h), so
// the fixed-offset reading of the drivers' layout and the field-by-field reading of any other
// give the same observation; their buffers live in CloudConverter from cloud to cloud.
#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/pointcloud.h>

#include "azimuth.h"
#include "cloud_points.h"
#include "kth_smallest.h"

#include <mrpt/maps/CPointsMapXYZI.h>
#include <mrpt/maps/CSimplePointsMap.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::rosmsg {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxRings = 1024;
// Largest time of a rotating scan's point from its cloud's stamp, s (a day).
constexpr double kMaxPointTimeOffset = 86400;

double wrapAngle(double a) {  // to (-pi, pi], for |a| < 3 pi (differences of two angles)
  if (a > kPi) return a - 2 * kPi;
  if (a <= -kPi) return a + 2 * kPi;
  return a;
}

/// A point's time field value `v` as seconds after the header stamp.
double pointTime(double v, std::uint8_t datatype, double stamp) {
  if (datatype == PointField::Float32 || datatype == PointField::Float64)
    return std::fabs(v) > 1e8 ? v - stamp : v;
  return v * 1e-9;  // integer fields: nanoseconds (Ouster `t`, Livox `offset_time`)
}

/// std::llround for |v| < 2^52 without libm's call: the integer part, one more away from zero
/// from a fraction of one half.
long long roundHalfAway(double v) {
  const auto whole = static_cast<long long>(v);
  const double fraction = v - static_cast<double>(whole);
  return whole + (fraction >= 0.5) - (fraction <= -0.5);
}

/// One return of a rotating scan (a point with a finite, non-zero range).
struct Return {
  std::uint32_t row, col;  // image cell (unorganised clouds: col offset, see organiseByAzimuth)
  std::uint32_t point;     // index in the cloud (row-major)
  float azimuth;           // rad, from the float coordinates (unorganised clouds only)
  double range, time;      // m; s after the stamp (0 when not finite)
};

}  // namespace

struct CloudConverter::Buffers {
  std::vector<Return> returns;
  std::vector<double> sinSum, dirX, dirY;  // per ring; per organised column
  std::vector<std::size_t> ringReturns;
  // organiseByAzimuth: returns grouped by ring (ringStart[r] .. ringStart[r + 1] in byRing)
  std::vector<std::size_t> ringStart, byRing, next;
  std::vector<double> advances, inside;
};

CloudConverter::CloudConverter() : buffers_(std::make_unique<Buffers>()) {}
CloudConverter::~CloudConverter() = default;

bool isRotatingScan(const CloudLayout& layout, const CloudOptions& options) {
  return !options.ringField.empty() && layout.field("x") && layout.field("y") &&
         layout.field("z") && layout.field(options.ringField) &&
         layout.firstField(options.timeFields);
}

// Point clouds -------------------------------------------------------------------------------

namespace {

template <class Points>
void fillPointMap(const CloudLayout& layout, const Points& points, mrpt::maps::CPointsMap& map,
                  mrpt::maps::CPointsMapXYZI* xyzi, CloudInfo& info) {
  for (std::size_t r = 0; r < layout.rows() && layout.cols() > 0; ++r) {
    const std::uint8_t* pt = layout.point(r, 0);
    const std::size_t step = layout.cols() > 1 ? layout.point(r, 1) - pt : 0;
    for (std::size_t c = 0; c < layout.cols(); ++c, pt += step) {
      const double x = points.x(pt), y = points.y(pt), z = points.z(pt);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        ++info.invalidPoints;
        continue;
      }
      map.insertPointFast(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      if (xyzi) xyzi->setPointIntensity(map.size() - 1, static_cast<float>(points.intensity(pt)));
    }
  }
}

}  // namespace

void CloudConverter::toPointCloud(const PointCloud2& cloud, const CloudLayout& layout,
                                  const mrpt::poses::CPose3D& frameOnRobot,
                                  const std::string& label, const CloudOptions& options,
                                  mrpt::obs::CObservationPointCloud& out, CloudInfo& info) {
  cloud_points::Fields f = cloud_points::xyzFields(layout);
  f.intensity = layout.field(options.intensityField);
  info = CloudInfo{};
  info.points = layout.size();
  mrpt::maps::CPointsMap::Ptr map;
  std::shared_ptr<mrpt::maps::CPointsMapXYZI> xyzi;
  if (f.intensity)
    map = xyzi = std::make_shared<mrpt::maps::CPointsMapXYZI>();
  else
    map = std::make_shared<mrpt::maps::CSimplePointsMap>();
  map->reserve(layout.size());
  lastFixed_ = cloud_points::withPointReader(layout, f, fixedOffsets_, [&](const auto& points) {
    fillPointMap(layout, points, *map, xyzi.get(), info);
  });
  out.sensorLabel = label;
  out.timestamp = toMrptTime(cloud.header.stamp);
  out.sensorPose = frameOnRobot;
  out.pointcloud = map;
}

// Rotating scans -----------------------------------------------------------------------------

namespace {

/// Least-squares azimuth of column 0 and step, from each organised column's mean direction.
std::pair<double, double> fitColumns(const std::vector<double>& sx, const std::vector<double>& sy) {
  const std::size_t cols = sx.size();
  double sumC = 0, sumA = 0, sumCC = 0, sumCA = 0, prev = 0;
  std::size_t used = 0;
  bool first = true;
  for (std::size_t c = 0; c < cols; ++c) {
    if (sx[c] == 0 && sy[c] == 0) continue;
    double a = std::atan2(sy[c], sx[c]);
    if (!first) a = prev + wrapAngle(a - prev);
    first = false;
    prev = a;
    const double cc = static_cast<double>(c);
    sumC += cc, sumA += a, sumCC += cc * cc, sumCA += cc * a;
    ++used;
  }
  if (used == 0) return {-kPi, 0.0};
  const double m = static_cast<double>(used);
  const double den = m * sumCC - sumC * sumC;
  if (used < 2 || std::fabs(den) < 1e-12) return {sumA / m, 0.0};
  const double step = (m * sumCA - sumC * sumA) / den;
  return {(sumA - step * sumC) / m, step};
}

/// What the pass over a rotating scan's points found besides its returns.
struct ScanPass {
  std::size_t rings = 0;
  double tMin = std::numeric_limits<double>::infinity(), tMax = -tMin;  // of every point
  // The returns of the earliest and of the latest time (the first, the last of equal ones).
  std::size_t earliest = 0, latest = 0;
};

/// Every point of the cloud: ring and time checked, time span, returns with their range (and
/// azimuth or column direction), per-ring return counts and (with `elevations`) elevation sums.
template <class Points>
void gatherReturns(const CloudLayout& layout, const Points& points, std::uint8_t timeType,
                   double stamp, const CloudOptions& options, bool organised, bool elevations,
                   CloudConverter::Buffers& b, ScanPass& pass, CloudInfo& info) {
  std::size_t rings = options.ringCount;
  double tMin = pass.tMin, tMax = pass.tMax;
  const std::size_t cols = layout.cols();
  b.returns.resize(layout.size());  // at most one return per point; cut to the returns below
  std::size_t n = 0;
  double earliestTime = std::numeric_limits<double>::infinity(), latestTime = -earliestTime;
  for (std::size_t r = 0; r < layout.rows() && cols > 0; ++r) {
    const std::uint8_t* pt = layout.point(r, 0);
    const std::size_t step = cols > 1 ? layout.point(r, 1) - pt : 0;
    for (std::size_t c = 0; c < cols; ++c, pt += step) {
      const double rv = points.ring(pt);
      if (!(rv >= 0) || rv >= static_cast<double>(kMaxRings))
        throw ConversionError("point " + std::to_string(r * cols + c) + " has the ring value " +
                              std::to_string(rv) + " (0.." + std::to_string(kMaxRings - 1) +
                              " expected)");
      const auto row = static_cast<std::size_t>(rv + 0.5);
      if (options.ringCount == 0) rings = std::max(rings, row + 1);
      if (row >= rings)
        throw ConversionError("ring " + std::to_string(row) + " is beyond the configured " +
                              std::to_string(options.ringCount) + " rings");
      // Times of no-return points count too: an organised cloud keeps its firing times.
      const double t = pointTime(points.time(pt), timeType, stamp);
      // A sweep lasts a fraction of a second; an offset this far cannot be one, and shifting
      // the stamp by it would overflow the clock's ticks (a fuzz_bag finding: -5e44 s).
      if (std::isfinite(t) && std::abs(t) > kMaxPointTimeOffset)
        throw ConversionError("point " + std::to_string(r * cols + c) + " has the time " +
                              std::to_string(t) + " s from the cloud's stamp (within " +
                              std::to_string(kMaxPointTimeOffset) + " s expected)");
      if (std::isfinite(t)) tMin = std::min(tMin, t), tMax = std::max(tMax, t);
      const double x = points.x(pt), y = points.y(pt), z = points.z(pt);
      const double d = std::sqrt(x * x + y * y + z * z);
      if (!std::isfinite(d) || d <= 0) {
        ++info.invalidPoints;
        continue;
      }
      if (elevations) b.sinSum[row] += z / d;
      ++b.ringReturns[row];
      float azimuth = 0;
      if (organised) {
        const double rho = std::sqrt(x * x + y * y);
        if (rho > 0) b.dirX[c] += x / rho, b.dirY[c] += y / rho;
      } else {
        // Single precision is plenty to bin a return (a firing step is 1e-3 rad or more).
        azimuth = azimuthOf(static_cast<float>(y), static_cast<float>(x));
      }
      // Field by field into the buffer: a Return built aside and copied in stalled the loop
      // (its small stores could not be forwarded to the copy's wide loads).
      Return& ret = b.returns[n++];
      ret.row = static_cast<std::uint32_t>(row);
      ret.col = static_cast<std::uint32_t>(c);
      ret.point = static_cast<std::uint32_t>(r * cols + c);
      ret.azimuth = azimuth;
      ret.range = d;
      ret.time = std::isfinite(t) ? t : 0.0;
      if (ret.time < earliestTime) earliestTime = ret.time, pass.earliest = n - 1;
      if (ret.time >= latestTime) latestTime = ret.time, pass.latest = n - 1;
    }
  }
  b.returns.resize(n);
  pass.rings = rings;
  pass.tMin = tMin, pass.tMax = tMax;
}

/// Columns of an unorganised cloud (pointcloud.h): the firing step is the median azimuth advance
/// between consecutive returns of a ring in time order; a return's column is its azimuth past
/// the first firing's, in the turning direction, in steps. Time only tells which turn a return
/// belongs to where a sweep overlaps its start, so gaps (rings that see the sky for half a turn)
/// cannot shift columns. `first` and `last` are the returns of the earliest and the latest time
/// (the first and the last of them when several share it). Each return's `col` is left as its
/// column plus `colOffset` (modulo 2^32: the image column is col - colOffset).
void organiseByAzimuth(CloudConverter::Buffers& b, std::size_t rings, std::size_t first,
                       std::size_t last, double& start, double& step, std::size_t& cols,
                       std::uint32_t& colOffset) {
  std::vector<Return>& returns = b.returns;
  const std::size_t n = returns.size();
  // Returns grouped by ring, each ring's in cloud order (a counting sort).
  b.ringStart.assign(rings + 1, 0);
  for (const Return& p : returns) ++b.ringStart[p.row + 1];
  for (std::size_t r = 0; r < rings; ++r) b.ringStart[r + 1] += b.ringStart[r];
  b.byRing.resize(n);
  b.next.assign(b.ringStart.begin(), b.ringStart.end() - 1);
  for (std::size_t i = 0; i < n; ++i) b.byRing[b.next[returns[i].row]++] = i;
  const auto byTime = [&](std::size_t x, std::size_t y) {
    return returns[x].time < returns[y].time;
  };
  const auto azimuth = [&](std::size_t i) { return static_cast<double>(returns[i].azimuth); };
  // Advances of each ring in time order (a ring found out of order is sorted and done again).
  if (b.advances.size() < n) b.advances.resize(n);  // kept from cloud to cloud: no zero-filling
  std::size_t advances = 0;
  for (std::size_t r = 0; r < rings; ++r) {
    const std::size_t* ring = b.byRing.data() + b.ringStart[r];
    const std::size_t count = b.ringStart[r + 1] - b.ringStart[r];
    const std::size_t mark = advances;
    bool sorted = true;
    for (std::size_t k = 1; k < count; ++k) {
      sorted = sorted && !byTime(ring[k], ring[k - 1]);
      b.advances[advances++] = wrapAngle(azimuth(ring[k]) - azimuth(ring[k - 1]));
    }
    if (sorted) continue;
    const auto begin = b.byRing.begin() + static_cast<std::ptrdiff_t>(b.ringStart[r]);
    std::stable_sort(begin, begin + static_cast<std::ptrdiff_t>(count), byTime);
    advances = mark;
    for (std::size_t k = 1; k < count; ++k)
      b.advances[advances++] = wrapAngle(azimuth(ring[k]) - azimuth(ring[k - 1]));
  }
  if (advances == 0) {
    for (auto& p : returns) p.col = 0;
    start = returns.empty() ? -kPi : returns.front().azimuth, step = 0, cols = 1, colOffset = 0;
    return;
  }
  step = kthSmallest(b.advances.data(), advances, advances / 2, b.inside);
  if (!(std::fabs(step) > 1e-9))
    throw ConversionError("a rotating scan whose returns do not advance in azimuth");
  const double az0 = returns[first].azimuth, t0 = returns[first].time;
  const double sweep = returns[last].time - t0;
  const double turn = step > 0 ? 1.0 : -1.0;
  // A sweep of no duration puts every return at its middle: neither early nor late.
  const double late = sweep > 0 ? 0.75 * sweep : std::numeric_limits<double>::infinity();
  const double early = sweep > 0 ? 0.25 * sweep : -std::numeric_limits<double>::infinity();
  // Columns, and the sums of the least-squares fit of the columns' azimuths, in one pass: the
  // columns counted from the first return's (c0), so that their sums stay exact integers.
  long long lo = std::numeric_limits<long long>::max(), hi = std::numeric_limits<long long>::min();
  long long c0 = 0;
  double sc = 0, su = 0, scc = 0, scu = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Return& p = returns[i];
    double u = turn * (static_cast<double>(p.azimuth) - az0);  // in (-2 pi, 2 pi)
    if (u < 0) u += 2 * kPi;
    // When in the sweep: past three quarters, or before one (no division per return).
    const double since = p.time - t0;
    if (since > late && u < 0.5 * kPi) u += 2 * kPi;   // past a full turn
    if (since < early && u > 1.5 * kPi) u -= 2 * kPi;  // just before the first firing
    const long long column = roundHalfAway(u / std::fabs(step));
    if (i == 0) c0 = column;
    const auto c = static_cast<double>(column - c0);
    sc += c, su += u, scc += c * c, scu += c * u;
    p.col = static_cast<std::uint32_t>(column);
    lo = std::min(lo, column);
    hi = std::max(hi, column);
  }
  const long long span = hi - lo + 1;
  if (span > 65535 || static_cast<std::size_t>(span) > 4 * n + 16)
    throw ConversionError("a rotating scan that spans " + std::to_string(span) + " firings of " +
                          std::to_string(step) + " rad for " + std::to_string(n) + " returns");
  // The columns' azimuths fitted on every return (one return's azimuth is only as precise as a
  // float): past = a + slope * (column - lo), the sums moved from c0 to lo.
  const double count = static_cast<double>(n), shift = static_cast<double>(c0 - lo);
  scc += 2 * shift * sc + count * shift * shift;
  scu += shift * su;
  sc += count * shift;
  const double den = count * scc - sc * sc;
  const double slope = den > 0 ? (count * scu - sc * su) / den : std::fabs(step);
  const double a = (su - slope * sc) / count;
  start = az0 + turn * a;
  step = turn * slope;
  cols = static_cast<std::size_t>(span);
  colOffset = static_cast<std::uint32_t>(lo);
}

/// The range and intensity images from the returns (the first return of a cell kept).
template <class Points>
void fillImages(const CloudLayout& layout, const Points& points, bool intensity, double unit,
                const std::vector<Return>& returns, std::uint32_t colOffset,
                mrpt::obs::CObservationRotatingScan& out, CloudInfo& info) {
  const double inv = 1.0 / unit;
  for (const auto& p : returns) {
    const std::uint32_t col = p.col - colOffset;
    const double units = p.range * inv + 0.5;
    if (units >= 65535.5) {
      ++info.beyondRange;
      continue;
    }
    auto& cell = out.rangeImage(static_cast<int>(p.row), static_cast<int>(col));
    if (cell != 0) {
      ++info.sharedCells;
      continue;
    }
    cell = static_cast<std::uint16_t>(std::max(1.0, units));
    if (intensity) {
      const double v =
          points.intensity(layout.point(p.point / layout.cols(), p.point % layout.cols()));
      out.intensityImage(static_cast<int>(p.row), static_cast<int>(col)) =
          static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
}

}  // namespace

void CloudConverter::toRotatingScan(const PointCloud2& cloud, const CloudLayout& layout,
                                    const mrpt::poses::CPose3D& frameOnRobot,
                                    const std::string& label, const CloudOptions& options,
                                    mrpt::obs::CObservationRotatingScan& out, CloudInfo& info) {
  cloud_points::Fields f = cloud_points::xyzFields(layout);
  f.ring = layout.field(options.ringField);
  const auto time = layout.firstField(options.timeFields);
  if (!f.ring || !time)
    throw ConversionError("a point cloud without the ring field '" + options.ringField +
                          "' and a time field");
  f.time = time->second;
  f.intensity = layout.field(options.intensityField);
  info = CloudInfo{};
  info.rotating = true;
  info.points = layout.size();
  info.timeField = time->first;
  const double stamp = toSeconds(cloud.header.stamp);
  const double unit = options.rangeResolution;

  // Rings of every point (no-return points of organised clouds keep their ring).
  Buffers& b = *buffers_;
  const bool organised = layout.rows() > 1;
  b.sinSum.assign(kMaxRings, 0.0);
  b.ringReturns.assign(kMaxRings, 0);
  b.dirX.assign(organised ? layout.cols() : 0, 0.0);
  b.dirY.assign(b.dirX.size(), 0.0);
  ScanPass pass;
  double start = -kPi, step = 0;
  std::size_t cols = layout.cols();
  std::uint32_t colOffset = 0;
  lastFixed_ = cloud_points::withPointReader(layout, f, fixedOffsets_, [&](const auto& points) {
    gatherReturns(layout, points, time->second.datatype, stamp, options, organised, ringElevations_,
                  b, pass, info);
    if (organised)
      std::tie(start, step) = fitColumns(b.dirX, b.dirY);
    else
      organiseByAzimuth(b, pass.rings, pass.earliest, pass.latest, start, step, cols, colOffset);

    // CMatrixDynamic zero-fills the buffer it allocates on a new size; a kept one is cleared.
    const auto zeroed = [&](auto& image) {
      const bool same =
          image.rows() == static_cast<int>(pass.rings) && image.cols() == static_cast<int>(cols);
      image.resize(static_cast<int>(pass.rings), static_cast<int>(cols));
      if (same) image.fill(0);
    };
    zeroed(out.rangeImage);
    if (f.intensity) {
      zeroed(out.intensityImage);
    } else {
      out.intensityImage.resize(0, 0);
    }
    fillImages(layout, points, f.intensity.has_value(), unit, b.returns, colOffset, out, info);
  });
  const std::size_t rings = pass.rings;
  const double tMin = pass.tMin, tMax = pass.tMax;
  out.sensorLabel = label;
  out.timestamp = toMrptTime(cloud.header.stamp);
  if (std::isfinite(tMin))
    out.timestamp +=
        std::chrono::duration_cast<mrpt::Clock::duration>(std::chrono::duration<double>(tMin));
  out.originalReceivedTimestamp = out.timestamp;
  out.sweepDuration = std::isfinite(tMin) ? tMax - tMin : 0.0;
  out.sensorPose = frameOnRobot;
  out.rowCount = static_cast<std::uint16_t>(rings);
  out.columnCount = static_cast<std::uint16_t>(cols);
  out.rangeResolution = unit;
  out.startAzimuth = start;
  out.azimuthSpan = step * static_cast<double>(cols > 0 ? cols - 1 : 0);
  out.minRange = 0;
  out.maxRange = options.maxRange > 0 ? options.maxRange : 65535.0 * unit;
  out.lidarModel = "PointCloud2";
  info.rings = rings;
  info.columns = cols;
  info.ringElevations.resize(ringElevations_ ? rings : 0);
  for (std::size_t r = 0; r < info.ringElevations.size(); ++r)
    info.ringElevations[r] =
        b.ringReturns[r]
            ? std::asin(std::clamp(b.sinSum[r] / static_cast<double>(b.ringReturns[r]), -1.0, 1.0))
            : std::numeric_limits<double>::quiet_NaN();
}

// One-off conversions ------------------------------------------------------------------------

void toPointCloud(const PointCloud2& cloud, const CloudLayout& layout,
                  const mrpt::poses::CPose3D& frameOnRobot, const std::string& label,
                  const CloudOptions& options, mrpt::obs::CObservationPointCloud& out,
                  CloudInfo& info) {
  CloudConverter().toPointCloud(cloud, layout, frameOnRobot, label, options, out, info);
}

void toRotatingScan(const PointCloud2& cloud, const CloudLayout& layout,
                    const mrpt::poses::CPose3D& frameOnRobot, const std::string& label,
                    const CloudOptions& options, mrpt::obs::CObservationRotatingScan& out,
                    CloudInfo& info) {
  CloudConverter().toRotatingScan(cloud, layout, frameOnRobot, label, options, out, info);
}

}  // namespace strata::rosmsg
