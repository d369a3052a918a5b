/// @file ros_publisher.h
/// `ros_publisher`: a live run's results on ROS 1 topics, as they change (encoded by
/// strata::rosmsg::MessageWriter, the writers' encoding, and sent by PublisherSink).
///
/// Per frame, at the frame's stamp:
/// - the robot pose on tf: map_frame -> odom_frame (REP-105: the pose composed with the inverse
///   of the frame's odometry, so that the robot's own odom -> base_link completes the chain), or
///   map_frame -> base_frame for a frame without odometry; the latency from the frame's stamp
///   to this publication (ROS time) is the run's live latency;
/// - the observations labelled in `observations` (the virtual landmark and obstacle scans by
///   default) as LaserScan / PointCloud2 on `/<label>`, with their sensor poses on tf_static;
/// - nav_msgs/Path of the trajectory on `path_topic` (latched) when it grew or its revision
///   changed;
/// - each product of `grids` (nav_msgs/OccupancyGrid; the first on `map_topic`, the others on
///   `/<product>`), `points` (mrpt::maps::CPointsMap as PointCloud2, with rgb for coloured maps)
///   and `plans` (strata::PlanResult as nav_msgs/Path) when its producer published it anew,
///   latched;
/// - with a `planner`: the newest goal received on `goal_topic` (geometry_msgs/PoseStamped in
///   map_frame or odom_frame) is planned from the current pose with that planner instance
///   (strata/planner.h: plannerProductName), its path published on `plan_topic` and a
///   std_msgs/String status ("found: 12.3 m, ...", "no_path: ...") on `plan_status_topic`.
///   Goals are served at frames, on the host's thread: while no frame comes, a goal waits.
/// At the end (save(), after the finalizers and planners): the final trajectory, grids, points
/// and plans once more; the node then stays up `linger` s so that subscribers receive them.
#pragma once

#include "goal_inbox.h"
#include "publisher_sink.h"

#include <strata/mapper.h>
#include <strata/param_binding.h>
#include <strata/planner.h>
#include <strata/rosmsg/message_writer.h>
#include <strata/rosmsg/recording_settings.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace strata::ros1 {

/// Everything ros_publisher reads but the node keys (nodeBinding()). Topic names as the schema
/// shows them, rooted (rosmsg::rootTopic()) in configure().
struct RosPublisherSettings {
  rosmsg::MessageWriterSettings messages;  ///< frame names and how observations are written
  std::string tfTopic = "tf", tfStaticTopic = "tf_static";
  std::string pathTopic = "trajectory";  ///< empty: not published
  std::vector<std::string> observations{"LANDMARK_SCAN", "OBSTACLE_SCAN"};  ///< sensor labels
  std::vector<std::string> grids;                                           ///< grid products
  std::string mapTopic = "map";                                             ///< of the first grid
  std::vector<std::string> points, plans;
  std::string planner;  ///< instance planning the goals (empty: none)
  std::string goalTopic = "move_base_simple/goal";
  std::string planTopic = "plan", planStatusTopic = "plan_status";
  double linger = 1.0;  ///< s the node stays up at the end
};

class RosPublisher : public Mapper {
 public:
  /// The keys after node_name, master_uri and master_timeout.
  static const ParamBinding<RosPublisherSettings>& settings();
  static ParamSchema schema();
  void configure(const Params& params) override;
  std::vector<ProductDecl> needs() const override;
  void process(const Frame& frame, const Trajectory& trajectory) override;
  void trajectoryFinal(const Trajectory& trajectory) override;
  void save() override;
  Report report() const override;

 private:
  void publishPose(const Frame& frame, const Trajectory& trajectory);
  void publishTrajectory(const Trajectory& trajectory, bool force);
  void publishProducts(const rosmsg::Time& stamp, bool force);
  void serveGoal(const rosmsg::PoseStamped& goal, const rosmsg::Time& stamp);
  void publishStatus(const std::string& status, const rosmsg::Time& stamp);
  std::string gridTopic(const std::string& product) const;

  std::shared_ptr<RosNode> node_;
  std::unique_ptr<PublisherSink> sink_;
  rosmsg::MessageWriter writer_;
  std::string tfTopic_, tfStaticTopic_, pathTopic_, mapTopic_, planTopic_, statusTopic_;
  std::vector<std::string> observations_, grids_, points_, plans_;
  std::string plannerName_;
  std::shared_ptr<Planner> planner_;
  std::unique_ptr<GoalInbox> goals_;
  double linger_ = 1.0;

  std::optional<mrpt::poses::CPose3D> odometry_;  // composed, for frames with increments only
  std::optional<mrpt::poses::CPose3D> pose_, mapToOdom_;
  rosmsg::Time lastStamp_;
  std::size_t pathPoses_ = 0, pathRevision_ = 0;
  bool pathPublished_ = false;
  std::map<std::string, const void*> lastProduct_;  // product -> the object last published
  Trajectory final_;
  bool haveFinal_ = false;

  std::vector<double> latencies_;  // s
  double firstWall_ = 0, lastWall_ = 0;
  std::size_t frames_ = 0, pathsPublished_ = 0, productsPublished_ = 0;
  std::size_t plansRequested_ = 0, plansFound_ = 0;
  std::string lastPlanStatus_;
};

}  // namespace strata::ros1
