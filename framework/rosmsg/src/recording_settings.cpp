#include <strata/rosmsg/recording_settings.h>

namespace strata::rosmsg {

const ParamBinding<RecordingSettings>& recordingBinding() {
  using S = RecordingSettings;
  using O = RecordingOptions;
  using C = CloudOptions;
  static const auto b =
      ParamBinding<S>()
          .group(&S::options,
                 ParamBinding<O>()
                     .labels("topics", &O::topics)
                     .describe("sensor topics read (sensor_msgs/LaserScan, PointCloud2, Imu); "
                               "empty: every one there is")
                     .string("frame_topic", &O::frameTopic)
                     .describe("topic whose messages make frames (empty: the first PointCloud2 "
                               "topic, else the first LaserScan topic, else the first Imu topic)")
                     .string("odometry_topic", &O::odometryTopic)
                     .describe("nav_msgs/Odometry topic of the odometry, 'tf' (odom_frame -> "
                               "base_frame in the tf topic), 'none', or 'auto' (the only Odometry "
                               "topic besides the ground truth, else the one named odom, else tf)")
                     .string("ground_truth_topic", &O::groundTruthTopic)
                     .describe("nav_msgs/Odometry, geometry_msgs/PoseStamped or "
                               "PoseWithCovarianceStamped topic of the true robot pose; 'auto': "
                               "ground_truth when there is one (as the writers name it); empty: "
                               "none"))
          .string("tf_topic", &S::tfTopic)
          .describe(
              "topic of the transforms that change (tf2_msgs/TFMessage; topic names are "
              "compared with or without their leading slash)")
          .string("tf_static_topic", &S::tfStaticTopic)
          .describe("topic of the static transforms")
          .group(&S::options,
                 ParamBinding<O>()
                     .string("base_frame", &O::baseFrame)
                     .describe("the robot's frame (REP-105): sensor poses are given on it")
                     .string("odom_frame", &O::odomFrame)
                     .describe("the odometry frame (REP-105) for odometry from tf")
                     .choice(
                         "missing_sensor_pose", &O::missingSensorPose,
                         {{"identity", O::MissingPose::Identity}, {"error", O::MissingPose::Error}})
                     .describe("a sensor frame that tf does not connect to base_frame: the sensor "
                               "at the robot's origin (counted in the report), or a data error")
                     .choice("stamps", &O::stamps,
                             {{"header", O::Stamps::Header}, {"record", O::Stamps::Record}})
                     .describe("time of a message: its header stamp (the record time when the "
                               "stamp is 0), or the time it was recorded")
                     .real("reorder_window", &O::reorderWindow)
                     .unitIs("s")
                     .range(0, 60)
                     .describe("a frame is complete once a message stamped this much past the "
                               "midpoint to the next frame has been read (messages arrive in "
                               "recording order, not stamp order)")
                     .real("max_extrapolation", &O::maxExtrapolation)
                     .unitIs("s")
                     .range(0, 10)
                     .describe("tf, odometry and ground truth are held at their nearest sample at "
                               "most this far beyond their data; farther, a frame has none")
                     .group(&O::cloud,
                            ParamBinding<C>()
                                .string("ring_field", &C::ringField)
                                .describe("PointCloud2 field of the laser ring: a cloud with it "
                                          "and a time field is a rotating scan (empty: clouds "
                                          "are always point clouds)")
                                .labels("time_fields", &C::timeFields)
                                .describe("PointCloud2 fields tried, in order, for the point "
                                          "time (floats: s after the stamp, or absolute s above "
                                          "1e8; 32-bit integers: ns after the stamp)")
                                .real("range_resolution", &C::rangeResolution)
                                .unitIs("m")
                                .range(1e-5, 1)
                                .describe("metres per range unit of the rotating scans' range "
                                          "images")
                                .integer("ring_count", &C::ringCount)
                                .range(0, 1024)
                                .describe("rows of the rotating scans (0: the largest ring value "
                                          "+ 1 of each cloud)")
                                .real("cloud_max_range", &C::maxRange)
                                .unitIs("m")
                                .min(0)
                                .describe("maxRange of the rotating scans (0: the largest range "
                                          "the image holds)")));
  return b;
}

const ParamBinding<MessageWriterSettings>& frameNamesBinding() {
  using S = MessageWriterSettings;
  using O = MessageWriterOptions;
  static const auto b = ParamBinding<S>().group(
      &S::options, ParamBinding<O>()
                       .string("base_frame", &O::baseFrame)
                       .describe("the robot's frame (REP-105)")
                       .string("odom_frame", &O::odomFrame)
                       .describe("the odometry frame (REP-105)")
                       .string("map_frame", &O::mapFrame)
                       .describe("the map frame of the trajectory, plans and grids"));
  return b;
}

const ParamBinding<MessageWriterSettings>& observationWritingBinding() {
  using S = MessageWriterSettings;
  using O = MessageWriterOptions;
  static const auto b =
      ParamBinding<S>()
          .group(&S::options,
                 ParamBinding<O>()
                     .real("sweep_duration", &O::sweepDuration)
                     .unitIs("s")
                     .range(0, 3600)
                     .describe("3D range images (no firing times in MRPT): column i of N fired "
                               "at i * sweep_duration / N (the rotating scan's own sweepDuration "
                               "is used for those)")
                     .boolean("organised_clouds", &O::organisedClouds)
                     .describe("rotating scans as organised clouds, one row per ring with NaN "
                               "points for no returns (Ouster's layout), or as one row of their "
                               "returns (Velodyne's driver)"))
          .string("rotating_elevations", &S::rotatingElevations)
          .unitIs("deg")
          .describe(
              "CObservationRotatingScan (MRPT 2.5 stores no ring angles): the elevation of "
              "each ring, or 'lowest highest' for uniform rings; empty: rotating scans are "
              "not written");
  return b;
}

const ParamBinding<RecordingWriterSettings>& recordingWriterBinding() {
  using S = RecordingWriterSettings;
  static const auto b =
      ParamBinding<S>()
          .labels("labels", &S::labels)
          .describe(
              "sensor labels of the observations written (empty: all); odometry and "
              "ground truth are always written")
          .group(&S::messages, frameNamesBinding())
          .string("odometry_topic", &S::odometryTopic)
          .describe(
              "nav_msgs/Odometry topic of the odometry (topic names are written from the "
              "root namespace, with a leading slash)")
          .string("ground_truth_topic", &S::groundTruthTopic)
          .describe("nav_msgs/Odometry topic of the frames' ground truth")
          .string("path_topic", &S::pathTopic)
          .describe("nav_msgs/Path topic of the final trajectory (empty: not written)")
          .boolean("trajectory", &S::trajectory)
          .describe(
              "write the final trajectory at the end (tf map_frame -> odom_frame and the "
              "path); false for recordings of what the robot measured, to be played to a "
              "live Strata")
          .group(&S::messages, observationWritingBinding())
          .labels("grids", &S::grids)
          .describe(
              "grid products (COccupancyGridMap2D) written at the end as "
              "nav_msgs/OccupancyGrid")
          .labels("plans", &S::plans)
          .describe("plan products (<planner>.plan, strata::PlanResult) written as nav_msgs/Path");
  return b;
}

std::vector<std::pair<std::string, ChunkCompression>> compressionChoices(
    std::initializer_list<ChunkCompression> offered) {
  std::vector<std::pair<std::string, ChunkCompression>> choices;
  for (const ChunkCompression c : offered) choices.emplace_back(compressionName(c), c);
  return choices;
}

}  // namespace strata::rosmsg
