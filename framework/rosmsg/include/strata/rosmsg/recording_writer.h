/// @file recording_writer.h
/// The Mapper shared by rosbag_writer and mcap_writer: frames and products as the messages a
/// ROS system would have recorded (encoded by message_writer.h). The subclass opens the file (a
/// MessageSink).
///
/// Per frame, stamped with each observation's own time:
/// - observations, on `/<label>` in frame `<label>` (characters other than letters, digits, '_'
///   and '/' become '_'): CObservation2DRangeScan -> sensor_msgs/LaserScan (the virtual scans
///   too); CObservation3DRangeScan in the spherical layout (camera_models.h) and
///   CObservationRotatingScan -> organised sensor_msgs/PointCloud2 with ring and time fields
///   (pointcloud.h; or their returns only, `organised_clouds = false`); other 3D scans with points
///   and CObservationPointCloud -> unorganised PointCloud2; CObservationIMU -> sensor_msgs/Imu.
///   Other classes are counted, not written.
/// - each sensor's pose on the robot: /tf_static base_frame -> `<label>` when first seen, and on
///   /tf at its stamp whenever it changes afterwards.
/// - odometry (`frame.odometryAbsolute`, else the increments composed from the first frame):
///   nav_msgs/Odometry on `odometry_topic` and /tf odom_frame -> base_frame.
/// - ground truth (`frame.groundTruth`): nav_msgs/Odometry map_frame -> base_frame on
///   `ground_truth_topic`.
/// At the end (save(), after every plugin finalized and the planners planned):
/// - the final trajectory (unless `trajectory = false`): /tf map_frame -> odom_frame at each
///   frame's stamp (REP-105: the pose estimate composed with the inverse odometry) and
///   nav_msgs/Path on `path_topic`;
/// - the grid products named in `grids` as latched nav_msgs/OccupancyGrid on `/<product>`
///   ('.' -> '/'), and the plans named in `plans` (strata::PlanResult products) as nav_msgs/Path
///   on `/<product>`, stamped at the last frame.
/// The file is committed by save() also after an upstream error, so it holds every frame seen.
#pragma once

#include <strata/mapper.h>
#include <strata/params.h>
#include <strata/planner.h>
#include <strata/rosmsg/message_sink.h>
#include <strata/rosmsg/message_writer.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace strata::rosmsg {

struct MessageWriterSettings;  // recording_settings.h
struct RecordingWriterSettings;

struct RecordingWriterOptions {
  MessageWriterOptions messages;    ///< frames, tf topics, cloud options
  std::vector<std::string> labels;  ///< observations written (empty: all)
  std::string odometryTopic = "/odom", groundTruthTopic = "/ground_truth";
  std::string pathTopic = "/trajectory";
  bool trajectory = true;                 ///< write the final trajectory (tf map -> odom, path)
  std::vector<std::string> grids, plans;  ///< product names
};

class RecordingWriter : public Mapper {
 public:
  ~RecordingWriter() override;
  std::vector<ProductDecl> needs() const override;
  void process(const Frame& frame, const Trajectory& trajectory) override;
  void trajectoryFinal(const Trajectory& trajectory) override;
  void save() override;
  Report report() const override;

  /// Final path of the file (in the instance's output folder).
  std::string outputPath() const;

 protected:
  /// The subclass's configure(): `file` (its key, with the writer's default name) and the keys
  /// of recordingWriterBinding() (recording_settings.h), whose topic names are rooted here.
  /// ConfigError naming `section` and the key.
  void configureRecording(const std::string& section, const std::string& file,
                          const RecordingWriterSettings& settings);

  /// Opens the file at `path` for writing (OutputError).
  virtual std::unique_ptr<MessageSink> openSink(const std::string& path) = 0;

 private:
  struct FrameRecord {
    std::size_t index;
    Time stamp;
    std::optional<mrpt::poses::CPose3D> odometry;
  };
  MessageSink& sink();
  void writeTrajectory();
  void writeProducts();

  std::string fileName_;
  RecordingWriterOptions options_;
  std::unique_ptr<MessageSink> sink_;
  MessageWriter writer_;
  std::optional<mrpt::poses::CPose3D> odometry_;  // composed increments
  std::vector<FrameRecord> frames_;
  Trajectory final_;
  bool haveFinal_ = false;
  std::map<std::string, std::size_t> skipped_;  // by class
  std::size_t gridsWritten_ = 0, plansWritten_ = 0;
};

/// Settings of those parameters as MessageWriterOptions (ring elevations parsed, in rad);
/// ConfigError naming `section` for bad rotating_elevations.
MessageWriterOptions toMessageWriterOptions(const MessageWriterSettings& settings,
                                            const std::string& configFile,
                                            const std::string& section);

}  // namespace strata::rosmsg
