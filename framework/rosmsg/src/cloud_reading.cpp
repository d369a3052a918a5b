// PointCloud2 -> MRPT observations (pointcloud.h): a point cloud, or a rotating scan organised
// by ring and firing. The conversions are written once over a point reader (cloud_points.h), so
// the fixed-offset reading of the drivers' layout and the field-by-field reading of any other
// give the same observation; their buffers live in CloudConverter from cloud to cloud.
#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/pointcloud.h>

#include "azimuth.h"
#include "cloud_points.h"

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

}  // namespace

/// One return of a rotating scan (a point with a finite, non-zero range).
struct Return {
  std::uint32_t row, col;  // image cell (col filled in later for unorganised clouds)
  std::uint32_t point;     // index in the cloud (row-major)
  float azimuth;           // rad, from the float coordinates (unorganised clouds only)
  double range, time;      // m; s after the stamp (0 when not finite)
};

struct CloudConverter::Buffers {
  std::vector<Return> returns;
  std::vector<double> sinSum, dirX, dirY;  // per ring; per organised column
  std::vector<std::size_t> ringReturns;
  // organiseByAzimuth: returns grouped by ring (ringStart[r] .. ringStart[r + 1] in byRing)
  std::vector<std::size_t> ringStart, byRing;
  std::vector<double> advances, past;
  std::vector<long long> column;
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
  double tMin = std::numeric_limits<double>::infinity(), tMax = -tMin;
};

/// Every point of the cloud: ring and time checked, time span, returns with their range (and
/// azimuth or column direction), per-ring elevation sums.
template <class Points>
void gatherReturns(const CloudLayout& layout, const Points& points, std::uint8_t timeType,
                   double stamp, const CloudOptions& options, bool organised,
                   CloudConverter::Buffers& b, ScanPass& pass, CloudInfo& info) {
  std::size_t rings = options.ringCount;
  double tMin = pass.tMin, tMax = pass.tMax;
  const std::size_t cols = layout.cols();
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
      b.sinSum[row] += z / d;
      ++b.ringReturns[row];
      float azimuth = 0;
      if (organised) {
        const double rho = std::sqrt(x * x + y * y);
        if (rho > 0) b.dirX[c] += x / rho, b.dirY[c] += y / rho;
      } else {
        // Single precision is plenty to bin a return (a firing step is 1e-3 rad or more).
        azimuth = azimuthOf(static_cast<float>(y), static_cast<float>(x));
      }
      b.returns.push_back({static_cast<std::uint32_t>(row), static_cast<std::uint32_t>(c),
                           static_cast<std::uint32_t>(r * cols + c), azimuth, d,
                           std::isfinite(t) ? t : 0.0});
    }
  }
  pass.rings = rings;
  pass.tMin = tMin, pass.tMax = tMax;
}

/// Columns of an unorganised cloud (pointcloud.h): the firing step is the median azimuth advance
/// between consecutive returns of a ring in time order; a return's column is its azimuth past
/// the first firing's, in the turning direction, in steps. Time only tells which turn a return
/// belongs to where a sweep overlaps its start, so gaps (rings that see the sky for half a turn)
/// cannot shift columns.
void organiseByAzimuth(CloudConverter::Buffers& b, std::size_t rings, double& start, double& step,
                       std::size_t& cols) {
  std::vector<Return>& returns = b.returns;
  // Returns grouped by ring, each ring's in cloud order (a counting sort).
  b.ringStart.assign(rings + 1, 0);
  for (const Return& p : returns) ++b.ringStart[p.row + 1];
  for (std::size_t r = 0; r < rings; ++r) b.ringStart[r + 1] += b.ringStart[r];
  b.byRing.resize(returns.size());
  b.column.assign(b.ringStart.begin(), b.ringStart.end() - 1);  // next slot of each ring
  for (std::size_t i = 0; i < returns.size(); ++i)
    b.byRing[static_cast<std::size_t>(b.column[returns[i].row]++)] = i;
  const auto byTime = [&](std::size_t a, std::size_t c) {
    return returns[a].time < returns[c].time;
  };
  const auto azimuth = [&](std::size_t i) { return static_cast<double>(returns[i].azimuth); };
  b.advances.clear();
  for (std::size_t r = 0; r < rings; ++r) {
    const auto first = b.byRing.begin() + static_cast<std::ptrdiff_t>(b.ringStart[r]);
    const auto last = b.byRing.begin() + static_cast<std::ptrdiff_t>(b.ringStart[r + 1]);
    if (!std::is_sorted(first, last, byTime)) std::stable_sort(first, last, byTime);
    for (auto k = first + (first != last); k < last; ++k)
      b.advances.push_back(wrapAngle(azimuth(*k) - azimuth(*(k - 1))));
  }
  std::vector<double>& advances = b.advances;
  if (advances.empty()) {
    for (auto& p : returns) p.col = 0;
    start = returns.empty() ? -kPi : returns.front().azimuth, step = 0, cols = 1;
    return;
  }
  std::nth_element(advances.begin(), advances.begin() + advances.size() / 2, advances.end());
  step = advances[advances.size() / 2];
  if (!(std::fabs(step) > 1e-9))
    throw ConversionError("a rotating scan whose returns do not advance in azimuth");
  const auto [first, last] =
      std::minmax_element(returns.begin(), returns.end(),
                          [](const Return& a, const Return& c) { return a.time < c.time; });
  const double az0 = first->azimuth, t0 = first->time, sweep = last->time - first->time;
  const double turn = step > 0 ? 1.0 : -1.0;
  long long lo = std::numeric_limits<long long>::max(), hi = std::numeric_limits<long long>::min();
  b.column.resize(returns.size());
  b.past.resize(returns.size());  // azimuth past the first firing's
  for (std::size_t i = 0; i < returns.size(); ++i) {
    const Return& p = returns[i];
    double u = turn * (static_cast<double>(p.azimuth) - az0);  // in (-2 pi, 2 pi)
    if (u < 0) u += 2 * kPi;
    const double when = sweep > 0 ? (p.time - t0) / sweep : 0.5;
    if (when > 0.75 && u < 0.5 * kPi) u += 2 * kPi;  // past a full turn
    if (when < 0.25 && u > 1.5 * kPi) u -= 2 * kPi;  // just before the first firing
    b.column[i] = roundHalfAway(u / std::fabs(step));
    b.past[i] = u;
    lo = std::min(lo, b.column[i]);
    hi = std::max(hi, b.column[i]);
  }
  const long long span = hi - lo + 1;
  if (span > 65535 || static_cast<std::size_t>(span) > 4 * returns.size() + 16)
    throw ConversionError("a rotating scan that spans " + std::to_string(span) + " firings of " +
                          std::to_string(step) + " rad for " + std::to_string(returns.size()) +
                          " returns");
  // The columns' azimuths fitted on every return (one return's azimuth is only as precise as a
  // float): past = a + b * column.
  double sc = 0, su = 0, scc = 0, scu = 0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    const double c = static_cast<double>(b.column[i] - lo);
    returns[i].col = static_cast<std::uint32_t>(b.column[i] - lo);
    sc += c, su += b.past[i], scc += c * c, scu += c * b.past[i];
  }
  const double n = static_cast<double>(returns.size()), den = n * scc - sc * sc;
  const double slope = den > 0 ? (n * scu - sc * su) / den : std::fabs(step);
  const double a = (su - slope * sc) / n;
  start = az0 + turn * a;
  step = turn * slope;
  cols = static_cast<std::size_t>(span);
}

/// The range and intensity images from the returns (the first return of a cell kept).
template <class Points>
void fillImages(const CloudLayout& layout, const Points& points, bool intensity, double unit,
                const std::vector<Return>& returns, mrpt::obs::CObservationRotatingScan& out,
                CloudInfo& info) {
  const double inv = 1.0 / unit;
  for (const auto& p : returns) {
    const double units = p.range * inv + 0.5;
    if (units >= 65535.5) {
      ++info.beyondRange;
      continue;
    }
    auto& cell = out.rangeImage(static_cast<int>(p.row), static_cast<int>(p.col));
    if (cell != 0) {
      ++info.sharedCells;
      continue;
    }
    cell = static_cast<std::uint16_t>(std::max(1.0, units));
    if (intensity) {
      const double v =
          points.intensity(layout.point(p.point / layout.cols(), p.point % layout.cols()));
      out.intensityImage(static_cast<int>(p.row), static_cast<int>(p.col)) =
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
  b.returns.clear();
  b.returns.reserve(layout.size());
  b.sinSum.assign(kMaxRings, 0.0);
  b.ringReturns.assign(kMaxRings, 0);
  b.dirX.assign(organised ? layout.cols() : 0, 0.0);
  b.dirY.assign(b.dirX.size(), 0.0);
  ScanPass pass;
  double start = -kPi, step = 0;
  std::size_t cols = layout.cols();
  lastFixed_ = cloud_points::withPointReader(layout, f, fixedOffsets_, [&](const auto& points) {
    gatherReturns(layout, points, time->second.datatype, stamp, options, organised, b, pass, info);
    if (organised)
      std::tie(start, step) = fitColumns(b.dirX, b.dirY);
    else
      organiseByAzimuth(b, pass.rings, start, step, cols);

    out.rangeImage.resize(static_cast<int>(pass.rings), static_cast<int>(cols));
    out.rangeImage.fill(0);
    if (f.intensity) {
      out.intensityImage.resize(static_cast<int>(pass.rings), static_cast<int>(cols));
      out.intensityImage.fill(0);
    } else {
      out.intensityImage.resize(0, 0);
    }
    fillImages(layout, points, f.intensity.has_value(), unit, b.returns, out, info);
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
  info.ringElevations.resize(rings);
  for (std::size_t r = 0; r < rings; ++r)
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
