/// @file pointcloud.h
/// sensor_msgs/PointCloud2 <-> MRPT point observations.
///
/// Reading: a cloud's layout is checked once (CloudLayout: every point of every row inside
/// `data`, or the bytes a cloud decoded in place views, every field inside `pointStep`, known
/// datatypes); fields of any datatype, byte order and alignment are then read as numbers (the
/// drivers' layout at fixed offsets, see CloudConverter). Points are in the cloud's frame
/// (`header.frameId`); the observation's sensor pose is that frame on the robot.
///
/// - **Rotating scan** (CObservationRotatingScan): when the cloud has a ring field and a time
///   field (Velodyne `ring`/`time`, Ouster `ring`/`t`, Hesai `ring`/`timestamp`, ...). Row r of
///   the range image is ring r (ring values are the rows, so rows keep their meaning from scan
///   to scan); columns are firings:
///     - an organised cloud (height > 1) keeps its columns;
///     - an unorganised one (height 1, no-returns dropped) is sorted by time within each ring,
///       and each point goes to column round((azimuth - azimuth0) / step) (azimuths in single
///       precision, as close as atan2f is), with the step the median azimuth advance between
///       consecutive firings of a ring (azimuth unwrapped in the turning direction from the
///       first firing).
///   rangeImage = round(|p| / rangeResolution) (0: no return, NaN point or beyond 65535 units);
///   startAzimuth and azimuthSpan = (columns - 1) * step come from a least-squares fit of the
///   columns' azimuths; `timestamp` is the header stamp plus the earliest point time (MRPT: the
///   first firing) and sweepDuration the spread of point times. Time fields: floats are seconds
///   after the header stamp (or absolute seconds when above 1e8), 32-bit integers nanoseconds
///   after it. MRPT 2.5's class holds no ring elevations: the fitted ones are in CloudInfo.
/// - **Point cloud** (CObservationPointCloud): any other cloud with x, y, z: a CSimplePointsMap,
///   or a CPointsMapXYZI when it has an intensity field; NaN and infinite points are dropped.
///
/// Writing: organised clouds (one row per ring, one column per firing) with x, y, z (float32),
/// intensity (float32, when present), ring (uint16) and time (float32, seconds after the header
/// stamp), NaN points for no returns; unorganised x, y, z (+ intensity or rgb) clouds for point
/// maps.
#pragma once

#include <strata/camera_models.h>
#include <strata/rosmsg/messages.h>

#include <mrpt/maps/CPointsMap.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/obs/CObservationRotatingScan.h>
#include <mrpt/poses/CPose3D.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace strata::rosmsg {

/// One field of a checked cloud.
struct FieldRef {
  std::uint32_t offset = 0;
  std::uint8_t datatype = PointField::Float32;
};

/// Reads one field of a point as a double (the datatype and byte order chosen once).
struct FieldReader {
  std::uint32_t offset = 0;
  double (*load)(const std::uint8_t*) = nullptr;
  double operator()(const std::uint8_t* point) const { return load(point + offset); }
};

/// A cloud's checked layout and typed field access. Throws ConversionError on construction when
/// the sizes do not hold together.
class CloudLayout {
 public:
  /// The points in `cloud.data`.
  explicit CloudLayout(const PointCloud2& cloud);
  /// The points in `size` bytes at `data` instead (a cloud decoded in place, codec.h's
  /// decodeInPlace); they must outlive the layout.
  CloudLayout(const PointCloud2& cloud, const std::uint8_t* data, std::size_t size);
  std::optional<FieldRef> field(const std::string& name) const;
  /// The first of `names` the cloud has, with its name.
  std::optional<std::pair<std::string, FieldRef>> firstField(
      const std::vector<std::string>& names) const;
  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return cols_; }
  std::size_t size() const { return rows_ * cols_; }
  /// Field value of point (row, col) as a double.
  double read(const FieldRef& f, std::size_t row, std::size_t col) const;
  /// A reader of field `f` and the first byte of point (row, col), for loops over points.
  FieldReader reader(const FieldRef& f) const;
  const std::uint8_t* point(std::size_t row, std::size_t col) const;
  /// Whether the cloud's byte order is not the host's.
  bool swapped() const { return swap_; }

 private:
  const PointCloud2& cloud_;
  const std::uint8_t* data_ = nullptr;
  std::size_t rows_ = 0, cols_ = 0;
  bool swap_ = false;
};

struct CloudOptions {
  std::string ringField = "ring";  ///< empty: never a rotating scan
  std::vector<std::string> timeFields = {"time", "t", "timestamp", "time_stamp", "offset_time"};
  std::string intensityField = "intensity";
  double rangeResolution = 0.001;  ///< m per range-image unit of rotating scans
  std::size_t ringCount = 0;       ///< rows of rotating scans (0: the largest ring value + 1)
  double maxRange = 0;             ///< m, CObservationRotatingScan::maxRange (0: 65535 units)
};

/// What one conversion found (for reports).
struct CloudInfo {
  bool rotating = false;
  std::size_t points = 0;         ///< points in the cloud
  std::size_t invalidPoints = 0;  ///< NaN / infinite / zero-range points
  std::size_t beyondRange = 0;    ///< returns beyond 65535 range units (rotating scans)
  std::size_t sharedCells = 0;    ///< returns that fell on a cell already taken (first kept)
  std::size_t rings = 0, columns = 0;
  std::string timeField;
  std::vector<double> ringElevations;  ///< rad, mean elevation of each ring's returns (NaN: none)
};

/// Whether the cloud becomes a rotating scan under `options` (x, y, z, ring and a time field).
bool isRotatingScan(const CloudLayout& layout, const CloudOptions& options);

/// Converts clouds one after another, keeping its buffers from cloud to cloud (the clouds of a
/// recording have about the same size: after the first, no point-sized allocation but the
/// observation's own). Clouds in the layout drivers write (x, y, z as float32 in the host's byte
/// order, ring uint8 or uint16, time float32 or uint32, intensity float32; any offsets, padding
/// and extra fields) are read at fixed offsets; any other layout field by field. Both read the
/// same values and share the conversion code: the observation is the same.
class CloudConverter {
 public:
  CloudConverter();
  ~CloudConverter();
  CloudConverter(const CloudConverter&) = delete;
  CloudConverter& operator=(const CloudConverter&) = delete;

  /// As the free toPointCloud below.
  void toPointCloud(const PointCloud2& cloud, const CloudLayout& layout,
                    const mrpt::poses::CPose3D& frameOnRobot, const std::string& label,
                    const CloudOptions& options, mrpt::obs::CObservationPointCloud& out,
                    CloudInfo& info);
  /// As the free toRotatingScan below.
  void toRotatingScan(const PointCloud2& cloud, const CloudLayout& layout,
                      const mrpt::poses::CPose3D& frameOnRobot, const std::string& label,
                      const CloudOptions& options, mrpt::obs::CObservationRotatingScan& out,
                      CloudInfo& info);
  /// false: every layout field by field (the tests compare both ways). Default true.
  void setFixedOffsets(bool enabled) { fixedOffsets_ = enabled; }
  /// false: rotating scans leave CloudInfo::ringElevations empty (a reader reports the first
  /// scan's only; the division per return is saved). Default true.
  void setRingElevations(bool enabled) { ringElevations_ = enabled; }
  /// Whether the last cloud converted was read at fixed offsets.
  bool lastReadAtFixedOffsets() const { return lastFixed_; }

  struct Buffers;  ///< the scratch vectors (defined where they are used)

 private:
  std::unique_ptr<Buffers> buffers_;
  bool fixedOffsets_ = true, ringElevations_ = true, lastFixed_ = false;
};

/// PointCloud2 -> CObservationPointCloud; throws ConversionError without x, y, z.
void toPointCloud(const PointCloud2& cloud, const CloudLayout& layout,
                  const mrpt::poses::CPose3D& frameOnRobot, const std::string& label,
                  const CloudOptions& options, mrpt::obs::CObservationPointCloud& out,
                  CloudInfo& info);

/// PointCloud2 with ring and time fields -> CObservationRotatingScan (see the file comment).
/// Throws ConversionError for ring values that are negative or above 1024, or a ring count
/// below the largest ring value.
void toRotatingScan(const PointCloud2& cloud, const CloudLayout& layout,
                    const mrpt::poses::CPose3D& frameOnRobot, const std::string& label,
                    const CloudOptions& options, mrpt::obs::CObservationRotatingScan& out,
                    CloudInfo& info);

/// A spherical range image (strata/camera_models.h layout) as an organised cloud with ring and
/// time; column i fired at i * sweepDuration / columns. Points from `points3D` when the
/// observation has them for its pixels, else from the layout.
PointCloud2 toPointCloud2(const mrpt::obs::CObservation3DRangeScan& scan,
                          const SphericalRangeImageLayout& layout, double sweepDuration,
                          const std::string& frameId);
/// A rotating scan as an organised cloud with ring and time; ring r at `ringElevations[r]`
/// (rad, one per row, or two values for uniformly spaced rings from row 0 to the last).
/// Throws ConversionError when the elevations do not match the rows.
PointCloud2 toPointCloud2(const mrpt::obs::CObservationRotatingScan& scan,
                          const std::vector<double>& ringElevations, const std::string& frameId);
/// An organised cloud's points with a return only, as one row (the layout of Velodyne's driver,
/// which drops no-returns); the fields stay as they are.
PointCloud2 returnsOnly(const PointCloud2& organised);

/// Any points (a point cloud observation's map, or a 3D scan's points3D) as an unorganised
/// cloud, with intensity when `intensity` is not empty.
PointCloud2 toPointCloud2(const std::vector<float>& x, const std::vector<float>& y,
                          const std::vector<float>& z, const std::vector<float>& intensity,
                          mrpt::Clock::time_point stamp, const std::string& frameId);
/// A point map as an unorganised cloud: x, y, z, with intensity for a CPointsMapXYZI and rgb
/// (PCL's packing: a float32 field holding the bytes of 0x00RRGGBB, which RViz colours by) for a
/// CColouredPointsMap.
PointCloud2 toPointCloud2(const mrpt::maps::CPointsMap& points, mrpt::Clock::time_point stamp,
                          const std::string& frameId);

}  // namespace strata::rosmsg
