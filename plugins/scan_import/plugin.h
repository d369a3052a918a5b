/// @file plugin.h
/// `uos_source` and `pointcloud_source`: Source plugins over UosSequence and CloudSequence
/// (see uos_sequence.h, cloud_sequence.h and docs/scan-import.md).
#pragma once

#include "cloud_sequence.h"
#include "observations.h"
#include "uos_sequence.h"

#include <strata/params.h>
#include <strata/sensor.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace strata::scan_import {

enum class OutputKind { Auto, RangeScan, PointCloud, Both };

/// Figures of the profile structures of a run's scans, for the report.
struct ProfileFigures {
  struct MinMax {
    double min = 0, max = 0, sum = 0;
    std::size_t count = 0;
  };
  MinMax profiles, beams, beamResidualRms, outliers, height, offset, travel, planeOffsetRms;
  std::size_t estimated = 0, calibrated = 0, interlaced = 0;
  void add(const ProfileStructure& p);
  void fillReport(Report& r) const;
};

/// What both sources share: turning a scan into a frame's observations and odometry, figures
/// for the report, and optional previews.
class ScanFrameBuilder {
 public:
  struct Settings {
    OutputKind output = OutputKind::RangeScan;
    ObservationOptions obs;
    double startTime = 1.0, period = 1.0;  // s
    bool poseIsGroundTruth = false;
    double sigmaXyz = 0.05, sigmaAngleDeg = 1.0;
    int previews = 0;
  };
  void setup(const Settings& s) { s_ = s; }

  /// Fill `frame` from one scan. `pose` = the scan frame's pose in the world (or nullopt).
  void build(Frame& frame, const std::string& record, const ScanData& data,
             const std::vector<ReturnKind>& kinds, const ReturnCounts& counts,
             const OrganiseResult& organised, const std::optional<mrpt::poses::CPose3D>& pose);
  void savePreviews(const std::string& outputDir) const;
  void fillReport(Report& r) const;
  std::size_t frames() const { return frames_; }

 private:
  Settings s_;
  std::size_t frames_ = 0, withPose_ = 0, withoutPose_ = 0, byProfiles_ = 0, byGrid_ = 0,
              byFile_ = 0, unorganised_ = 0, unrepresentable_ = 0;
  ReturnCounts counts_;
  double fillSum_ = 0, rangeUnits_ = 0;
  std::size_t lastRows_ = 0, lastCols_ = 0;
  std::optional<ProfileStructure> lastProfiles_;
  std::string lastProfileFailure_;
  ProfileFigures profileFigures_;
  std::optional<mrpt::poses::CPose3D> previousRobot_;
  struct Preview {
    std::string name;
    ScanData data;
    std::vector<ReturnKind> kinds;
    std::optional<RangeImage> image;
  };
  std::vector<Preview> previews_;
};

class UosSourcePlugin : public Source {
 public:
  static ParamSchema schema();
  void configure(const Params& params) override;
  bool next(Frame& frame) override;
  std::optional<std::size_t> sizeHint() const override;
  std::optional<double> progress() const override;
  void save() override;
  Report report() const override;

 private:
  std::unique_ptr<UosSequence> seq_;
  ScanFrameBuilder builder_;
  std::size_t headers_ = 0;
  double medianRangeSum_ = 0;
};

class PointCloudSourcePlugin : public Source {
 public:
  static ParamSchema schema();
  void configure(const Params& params) override;
  bool next(Frame& frame) override;
  std::optional<std::size_t> sizeHint() const override;
  std::optional<double> progress() const override;
  void save() override;
  Report report() const override;

 private:
  std::unique_ptr<CloudSequence> seq_;
  ScanFrameBuilder builder_;
  std::size_t nodes_ = 0;
  std::optional<std::size_t> sizeHint_;
};

}  // namespace strata::scan_import
