/// @file live_topics.h
/// Live ROS 1 topics as a rosmsg::MessageSource: what the bag reader hands the recording core
/// (connections, then each message's serialized bytes in arrival order), from roscpp
/// subscriptions instead of a file.
///
/// - Topics: every topic the master lists whose type the recording core reads as input
///   (LaserScan, PointCloud2, Imu, Odometry; with `topics` named, only those of the sensor
///   types), the tf topics, and every topic named in the options whatever its type (so that a
///   wrong type is reported, not ignored). The master is asked again every `discoveryPeriod`, so
///   topics that appear later are subscribed then. Topics this process publishes
///   (ros_publisher's) are left out, and on the tf topics its own messages are skipped.
/// - Connections appear when their topic is discovered, with the type the master lists; the
///   first message of each is checked against it (type and MD5 sum: another definition of the
///   type is a DataError, like a bag connection's).
/// - The queue: messages wait in arrival order for next(); each topic holds at most
///   `queueSize` of them, and a message arriving at a full topic drops that topic's oldest
///   (counted per topic: the live source's drops).
/// - next() waits for a message, and returns false on SIGINT / SIGTERM (stop_signals.h) or after
///   `idleTimeout` s without a message (0: never) — both within `pollPeriod`; on a signal the
///   messages queued by then are handed over first (at most `queueSize` per topic), later ones
///   are not taken. A master that no longer answers, or a node roscpp shut down, is a DataError
///   naming the master.
/// - Record times are the receipt times in ROS time (sim or wall).
#pragma once

#include "raw_subscription.h"
#include "ros_node.h"
#include "stop_signals.h"

#include <strata/rosmsg/message_source.h>

#include <ros/subscriber.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace strata::ros1 {

struct LiveTopicsOptions {
  std::set<std::string> named;   ///< topics subscribed whatever their type (root names)
  bool allSensorTopics = true;   ///< also every LaserScan, PointCloud2 and Imu topic
  bool odometryTopics = true;    ///< also every Odometry topic (odometry 'auto')
  std::size_t queueSize = 50;    ///< messages waiting per topic
  double idleTimeout = 0;        ///< s of wall time without a message: the end (0: never)
  double pollPeriod = 0.1;       ///< s
  double discoveryPeriod = 0.5;  ///< s
  double masterCheckPeriod = 1;  ///< s
};

/// What one topic received, for the report.
struct TopicFigures {
  std::string topic, type;
  std::size_t received = 0, dropped = 0;
  double firstWall = 0, lastWall = 0;  ///< s, wall clock of the first and last receipt
};

class LiveTopics : public rosmsg::MessageSource {
 public:
  LiveTopics(std::shared_ptr<RosNode> node, LiveTopicsOptions options);
  ~LiveTopics() override;

  const std::vector<rosmsg::Connection>& connections() const override { return connections_; }
  bool next(rosmsg::RawMessage& message) override;
  double progress() const override { return 0; }
  const std::string& name() const override { return name_; }
  bool indexed() const override { return false; }
  InputSummary describeContainer() const override;

  std::vector<TopicFigures> figures() const;
  std::size_t highWater() const;  ///< most messages waiting at once
  /// Why the stream ended ("SIGINT", "no message for 5 s (idle_timeout)"), empty while running.
  /// A signal counts even when the host stopped at a frame boundary before next() saw it.
  std::string endReason() const;

 private:
  struct Item {
    std::size_t connection;
    ReceivedMessage message;
  };
  /// What the subscription callbacks share with next(), kept alive by both.
  struct Inbox {
    std::mutex mutex;
    std::condition_variable arrived;
    std::deque<Item> queue;
    std::vector<std::size_t> queued;  // per connection
    std::vector<TopicFigures> figures;
    std::size_t highWater = 0;
    bool closed = false;  // stopping: messages arriving now are not queued (nor counted)
  };

  void discover();
  bool wanted(const std::string& topic, const std::string& type) const;
  void subscribe(const std::string& topic, const std::string& type);
  void checkFirst(const Item& item);
  [[noreturn]] void fail(const std::string& what) const;

  std::shared_ptr<RosNode> node_;
  LiveTopicsOptions options_;
  // Installed at the first next(): after the host's own handlers (strata run installs them
  // once the plugins are configured), so that ours hand each signal on to them.
  std::optional<StopSignals> signals_;
  std::string name_;
  std::shared_ptr<Inbox> inbox_;
  std::vector<rosmsg::Connection> connections_;
  std::vector<ros::Subscriber> subscribers_;
  std::vector<bool> checked_;  // per connection: first message checked
  Item current_;
  std::size_t handed_ = 0;
  double started_ = 0, nextDiscovery_ = 0, nextMasterCheck_ = 0, lastMessage_ = 0;
  bool warnedWaiting_ = false;
  std::string endReason_;
};

}  // namespace strata::ros1
