#include "ros_publisher.h"

#include "ros_topic_source.h"

#include <strata/errors.h>
#include <strata/evaluation.h>
#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/recording_writer.h>

#include <mrpt/maps/CPointsMap.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

namespace strata::ros1 {

namespace {

/// The smallest value with at least a fraction `q` of the values at or below it.
double nearestRank(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::min(values.size(), std::max<std::size_t>(rank, 1)) - 1];
}

std::string planStatusText(const PlanResult& r) {
  char buf[160];
  if (r.status == PlanStatus::Found)
    std::snprintf(buf, sizeof buf, "found: %.2f m, %zu poses, planned in %.3f s", r.length,
                  r.path.size(), r.planningTime);
  else
    std::snprintf(buf, sizeof buf, "%s: ", planStatusName(r.status));
  return r.status == PlanStatus::Found ? std::string(buf) : buf + r.message;
}

}  // namespace

const ParamBinding<RosPublisherSettings>& RosPublisher::settings() {
  using S = RosPublisherSettings;
  static const auto b =
      ParamBinding<S>()
          .group(&S::messages, rosmsg::frameNamesBinding())
          .string("tf_topic", &S::tfTopic)
          .describe("topic of the transforms (topic names from the root)")
          .string("tf_static_topic", &S::tfStaticTopic)
          .describe("topic of the sensors' fixed poses")
          .string("path_topic", &S::pathTopic)
          .describe("nav_msgs/Path of the trajectory, latched (empty: not published)")
          .labels("observations", &S::observations)
          .describe(
              "sensor labels of the frames' observations published on /<label> (scans as "
              "LaserScan, 3D scans and clouds as PointCloud2), e.g. virtual_scans' scans")
          .group(&S::messages, rosmsg::observationWritingBinding())
          .labels("grids", &S::grids)
          .describe(
              "grid products (COccupancyGridMap2D) published as latched "
              "nav_msgs/OccupancyGrid when published anew: the first on map_topic, the "
              "others on /<product> ('.' -> '/')")
          .string("map_topic", &S::mapTopic)
          .describe("topic of the first grid (RViz's and move_base's map)")
          .labels("points", &S::points)
          .describe(
              "point-map products (mrpt::maps::CPointsMap, e.g. colored_2d_map's "
              "<instance>.points) published as latched PointCloud2 in map_frame (rgb for "
              "coloured maps)")
          .labels("plans", &S::plans)
          .describe("plan products (<planner>.plan) published as latched nav_msgs/Path")
          .string("planner", &S::planner)
          .describe(
              "planner instance that plans the goals of goal_topic from the current pose "
              "(empty: no planning on request)")
          .string("goal_topic", &S::goalTopic)
          .describe(
              "geometry_msgs/PoseStamped goals in map_frame or odom_frame (RViz's 2D Nav "
              "Goal)")
          .string("plan_topic", &S::planTopic)
          .describe("nav_msgs/Path of the plan for the last goal, latched")
          .string("plan_status_topic", &S::planStatusTopic)
          .describe("std_msgs/String: the last goal's plan status and figures, latched")
          .real("linger", &S::linger)
          .unitIs("s")
          .range(0, 60)
          .describe(
              "at the end, keep the node up this long so that subscribers get the final "
              "state");
  return b;
}

ParamSchema RosPublisher::schema() {
  ParamSchema s;
  declareNodeParams(s);
  settings().declare(s);
  return s;
}

void RosPublisher::configure(const Params& params) {
  const std::string& cfg = context().configFile;
  const RosPublisherSettings set = settings().read(params);
  rosmsg::MessageWriterOptions o =
      rosmsg::toMessageWriterOptions(set.messages, cfg, params.instance());
  tfTopic_ = rosmsg::rootTopic(set.tfTopic);
  tfStaticTopic_ = rosmsg::rootTopic(set.tfStaticTopic);
  o.tfTopic = tfTopic_;
  o.tfStaticTopic = tfStaticTopic_;
  writer_ = rosmsg::MessageWriter(o);
  pathTopic_ = rosmsg::rootTopic(set.pathTopic);
  mapTopic_ = rosmsg::rootTopic(set.mapTopic);
  planTopic_ = rosmsg::rootTopic(set.planTopic);
  statusTopic_ = rosmsg::rootTopic(set.planStatusTopic);
  observations_ = set.observations;
  grids_ = set.grids;
  points_ = set.points;
  plans_ = set.plans;
  plannerName_ = set.planner;
  linger_ = set.linger;
  if (!grids_.empty() && mapTopic_.empty())
    throw ConfigError(cfg, params.instance(), "map_topic", "is empty but grids are published");

  node_ = acquireNode(params, cfg);
  sink_ = std::make_unique<PublisherSink>(node_);
  writer_.setSink(*sink_);
  if (!plannerName_.empty()) goals_ = std::make_unique<GoalInbox>(*node_, set.goalTopic);
}

std::vector<ProductDecl> RosPublisher::needs() const {
  std::vector<ProductDecl> out;
  for (const auto& g : grids_)
    out.push_back(ProductDecl::of<mrpt::maps::COccupancyGridMap2D>(g, "COccupancyGridMap2D"));
  for (const auto& p : points_)
    out.push_back(ProductDecl::of<mrpt::maps::CPointsMap>(p, "CPointsMap"));
  for (const auto& p : plans_) out.push_back(ProductDecl::of<PlanResult>(p, "strata::PlanResult"));
  if (!plannerName_.empty())
    out.push_back(ProductDecl::of<Planner>(plannerProductName(plannerName_), "strata::Planner"));
  return out;
}

std::string RosPublisher::gridTopic(const std::string& product) const {
  return !grids_.empty() && product == grids_.front() ? mapTopic_ : rosmsg::productTopic(product);
}

void RosPublisher::publishPose(const Frame& frame, const Trajectory& trajectory) {
  std::optional<mrpt::poses::CPose3D> pose;
  if (const auto e = trajectory.entryOf(frame.index)) pose = trajectory.poses()[*e].pose;
  if (!pose && frame.pose) pose = *frame.pose;
  if (frame.odometryAbsolute)
    odometry_ = frame.odometryAbsolute;
  else if (frame.odometryIncrement)
    odometry_ = (odometry_ ? *odometry_ : mrpt::poses::CPose3D()) + frame.odometryIncrement->mean;
  if (!pose) return;
  const rosmsg::MessageWriterOptions& o = writer_.options();
  const std::optional<mrpt::poses::CPose3D> odometry =
      frame.odometryAbsolute || frame.odometryIncrement ? odometry_ : std::nullopt;
  mapToOdom_ = rosmsg::mapToOdom(*pose, odometry);
  pose_ = pose;
  writer_.transform(o.mapFrame, odometry ? o.odomFrame : o.baseFrame, *mapToOdom_, lastStamp_,
                    false);
  latencies_.push_back(RosNode::now() - toSeconds(frame.timestamp));
}

void RosPublisher::publishTrajectory(const Trajectory& trajectory, bool force) {
  if (pathTopic_.empty()) return;
  if (!force && pathPublished_ && trajectory.poses().size() == pathPoses_ &&
      trajectory.revision() == pathRevision_)
    return;
  const rosmsg::Path path = writer_.path(trajectory.poses());
  writer_.put(pathTopic_, rosmsg::MessageType::Path, path.header.stamp, path, true);
  pathPoses_ = trajectory.poses().size();
  pathRevision_ = trajectory.revision();
  pathPublished_ = true;
  ++pathsPublished_;
}

void RosPublisher::publishProducts(const rosmsg::Time& stamp, bool force) {
  const Products& products = *context().products;
  auto changed = [&](const std::string& name, const void* object) {
    if (!object) return false;
    const void*& last = lastProduct_[name];
    if (!force && last == object) return false;
    last = object;
    ++productsPublished_;
    return true;
  };
  for (const auto& g : grids_) {
    const auto grid = products.find<mrpt::maps::COccupancyGridMap2D>(g);
    if (changed(g, grid.get())) writer_.grid(gridTopic(g), *grid, stamp);
  }
  for (const auto& p : points_) {
    const auto points = products.find<mrpt::maps::CPointsMap>(p);
    if (changed(p, points.get())) writer_.points(rosmsg::productTopic(p), *points, stamp, true);
  }
  for (const auto& p : plans_) {
    const auto plan = products.find<PlanResult>(p);
    if (changed(p, plan.get()))
      writer_.put(rosmsg::productTopic(p), rosmsg::MessageType::Path, stamp,
                  writer_.planPath(*plan, stamp), true);
  }
}

void RosPublisher::publishStatus(const std::string& status, const rosmsg::Time& stamp) {
  lastPlanStatus_ = status;
  if (!statusTopic_.empty())
    writer_.put(statusTopic_, rosmsg::MessageType::String, stamp, rosmsg::String{status}, true);
}

void RosPublisher::serveGoal(const rosmsg::PoseStamped& goal, const rosmsg::Time& stamp) {
  ++plansRequested_;
  const rosmsg::MessageWriterOptions& o = writer_.options();
  const std::string frame = goal.header.frameId.empty() || goal.header.frameId[0] != '/'
                                ? goal.header.frameId
                                : goal.header.frameId.substr(1);
  mrpt::poses::CPose3D target;
  try {
    target = rosmsg::toPose(goal.pose);
  } catch (const rosmsg::ConversionError& e) {
    return publishStatus(std::string("invalid_goal: ") + e.what(), stamp);
  }
  if (frame == o.odomFrame && mapToOdom_)
    target = *mapToOdom_ + target;
  else if (frame != o.mapFrame)
    return publishStatus("invalid_goal: the goal is in frame '" + frame + "', not in " +
                             o.mapFrame + (mapToOdom_ ? " or " + o.odomFrame : std::string()),
                         stamp);
  if (!pose_) return publishStatus("invalid_start: no robot pose yet", stamp);
  if (!planner_)
    planner_ =
        context().products->get<Planner>(plannerProductName(plannerName_), context().instance);
  PlanRequest request = planner_->configuredRequest();
  request.start = mrpt::math::TPose2D(pose_->x(), pose_->y(), pose_->yaw());
  request.goal = mrpt::math::TPose2D(target.x(), target.y(), target.yaw());
  PlanResult result;
  try {
    result = planner_->plan(request);
  } catch (const Error& e) {
    // The grid may not be published yet: the request is answered, the run goes on.
    return publishStatus(std::string("no_map: ") + e.what(), stamp);
  }
  if (result.status == PlanStatus::Found) ++plansFound_;
  writer_.put(planTopic_, rosmsg::MessageType::Path, stamp, writer_.planPath(result, stamp), true);
  publishStatus(planStatusText(result), stamp);
}

void RosPublisher::process(const Frame& frame, const Trajectory& trajectory) {
  lastStamp_ = rosmsg::toRosTime(frame.timestamp);
  publishPose(frame, trajectory);
  for (const auto& o : frame.observations)
    if (o && std::find(observations_.begin(), observations_.end(), o->sensorLabel) !=
                 observations_.end())
      writer_.observation(*o);
  publishTrajectory(trajectory, false);
  publishProducts(lastStamp_, false);
  if (goals_) {
    if (const std::string problem = goals_->takeProblem(); !problem.empty())
      publishStatus("invalid_goal: " + problem, lastStamp_);
    if (const auto goal = goals_->take()) serveGoal(*goal, lastStamp_);
  }
  lastWall_ = RosNode::wallNow();
  if (frames_++ == 0) firstWall_ = lastWall_;
}

void RosPublisher::trajectoryFinal(const Trajectory& trajectory) {
  final_ = trajectory;
  haveFinal_ = true;
}

void RosPublisher::save() {
  if (haveFinal_) publishTrajectory(final_, true);
  publishProducts(lastStamp_, true);
  if (linger_ > 0) std::this_thread::sleep_for(std::chrono::duration<double>(linger_));
}

Report RosPublisher::report() const {
  Report r;
  r.texts["master"] = node_->masterUri();
  r.texts["node"] = node_->name();
  r.texts["clock"] = node_->simTime() ? "/clock (use_sim_time)" : "wall";
  r.numbers["frames"] = static_cast<double>(frames_);
  r.numbers["messages"] = static_cast<double>(writer_.messages());
  for (const auto& [topic, n] : writer_.written())
    r.numbers["topics." + topic] = static_cast<double>(n);
  r.numbers["paths_published"] = static_cast<double>(pathsPublished_);
  r.numbers["products_published"] = static_cast<double>(productsPublished_);
  if (!latencies_.empty()) {
    const ErrorStats s = errorStats(latencies_);
    r.numbers["latency_s.count"] = static_cast<double>(s.count);
    r.numbers["latency_s.mean"] = s.mean;
    r.numbers["latency_s.median"] = s.median;
    r.numbers["latency_s.p99"] = nearestRank(latencies_, 0.99);
    r.numbers["latency_s.max"] = s.max;
  }
  if (frames_ > 1 && lastWall_ > firstWall_)
    r.numbers["frame_rate_hz"] = static_cast<double>(frames_ - 1) / (lastWall_ - firstWall_);
  if (goals_) {
    const auto c = goals_->counts();
    r.numbers["goals_received"] = static_cast<double>(c.received);
    r.numbers["goals_superseded"] = static_cast<double>(c.superseded);
    r.numbers["goals_refused"] = static_cast<double>(c.refused);
    r.numbers["plans_requested"] = static_cast<double>(plansRequested_);
    r.numbers["plans_found"] = static_cast<double>(plansFound_);
    if (!lastPlanStatus_.empty()) r.texts["last_plan_status"] = lastPlanStatus_;
  }
  return r;
}

}  // namespace strata::ros1
