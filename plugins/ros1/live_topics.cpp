#include "live_topics.h"

#include "ros1_types.h"

#include <strata/errors.h>

#include <ros/console.h>
#include <ros/master.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace strata::ros1 {

namespace {

rosmsg::Time rosmsgTime(double seconds) {
  const double whole = std::floor(seconds);
  return {static_cast<std::int64_t>(whole),
          static_cast<std::uint32_t>(std::min(999999999.0, std::round((seconds - whole) * 1e9)))};
}

bool isSensorType(rosmsg::MessageType t) {
  return t == rosmsg::MessageType::LaserScan || t == rosmsg::MessageType::PointCloud2 ||
         t == rosmsg::MessageType::Imu;
}

}  // namespace

LiveTopics::LiveTopics(std::shared_ptr<RosNode> node, LiveTopicsOptions options)
    : node_(std::move(node)),
      options_(std::move(options)),
      name_("ROS master " + node_->masterUri()),
      inbox_(std::make_shared<Inbox>()) {
  started_ = RosNode::wallNow();
  discover();
}

LiveTopics::~LiveTopics() {
  for (auto& s : subscribers_) s.shutdown();
}

bool LiveTopics::wanted(const std::string& topic, const std::string& type) const {
  if (options_.named.count(topic)) return true;
  if (node_->ownTopic(topic)) return false;
  const auto t = rosmsg::messageTypeFromName(type);
  if (!t) return false;
  if (isSensorType(*t)) return options_.allSensorTopics;
  return *t == rosmsg::MessageType::Odometry && options_.odometryTopics;
}

void LiveTopics::subscribe(const std::string& topic, const std::string& type) {
  const std::size_t index = connections_.size();
  rosmsg::Connection c;
  c.topic = topic;
  c.type = type;
  c.encodingName = "ros1";
  c.encoding = rosmsg::Encoding::Ros1;
  connections_.push_back(c);
  checked_.push_back(false);
  {
    std::lock_guard<std::mutex> lock(inbox_->mutex);
    inbox_->queued.push_back(0);
    inbox_->figures.push_back({topic, type, 0, 0, 0, 0});
  }
  const std::size_t limit = options_.queueSize;
  const std::string self = node_->name();
  std::weak_ptr<Inbox> weak = inbox_;
  subscribers_.push_back(subscribeRaw(
      // roscpp's own queue, in front of the callback, drops without telling: it is made deep
      // enough that the drops are this queue's, counted (the callback only moves the bytes).
      node_->handle(), topic, static_cast<std::uint32_t>(std::max<std::size_t>(limit, 1000)),
      [weak, index, limit, self](ReceivedMessage&& m) {
        if (m.publisher == self) return;  // our own output (ros_publisher's /tf)
        const auto inbox = weak.lock();
        if (!inbox) return;
        {
          std::lock_guard<std::mutex> lock(inbox->mutex);
          if (inbox->closed) return;
          TopicFigures& f = inbox->figures[index];
          if (f.received++ == 0) f.firstWall = m.receiptWall;
          f.lastWall = m.receiptWall;
          if (inbox->queued[index] >= limit) {
            // A full topic drops its oldest message: the newest data matters in a live run.
            auto oldest = std::find_if(inbox->queue.begin(), inbox->queue.end(),
                                       [&](const Item& i) { return i.connection == index; });
            inbox->queue.erase(oldest);
            --inbox->queued[index];
            ++f.dropped;
          }
          inbox->queue.push_back({index, std::move(m)});
          ++inbox->queued[index];
          inbox->highWater = std::max(inbox->highWater, inbox->queue.size());
        }
        inbox->arrived.notify_one();
      }));
}

void LiveTopics::discover() {
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) fail("the ROS master went away (it no longer answers)");
  std::sort(topics.begin(), topics.end(),
            [](const ros::master::TopicInfo& a, const ros::master::TopicInfo& b) {
              return a.name < b.name;
            });
  for (const auto& t : topics) {
    const bool known = std::any_of(connections_.begin(), connections_.end(),
                                   [&](const rosmsg::Connection& c) { return c.topic == t.name; });
    if (!known && wanted(t.name, t.datatype)) subscribe(t.name, t.datatype);
  }
  nextDiscovery_ = RosNode::wallNow() + options_.discoveryPeriod;
}

void LiveTopics::fail(const std::string& what) const { throw DataError(name_, handed_, what); }

void LiveTopics::checkFirst(const Item& item) {
  if (checked_[item.connection]) return;
  checked_[item.connection] = true;
  const rosmsg::Connection& c = connections_[item.connection];
  const ReceivedMessage& m = item.message;
  if (m.type != c.type)
    fail("topic " + c.topic + " (message 0 of the topic) is a " + m.type +
         " topic now; the master listed it as " + c.type);
  const auto md5 = decodedMd5(m.type);
  if (md5 && *md5 != m.md5sum)
    fail("topic " + c.topic +
         " (message 0 of the topic) has a message definition Strata does not decode: its " +
         m.type + " has the MD5 sum " + m.md5sum + ", Strata decodes " + *md5);
}

bool LiveTopics::next(rosmsg::RawMessage& message) {
  if (!signals_) signals_.emplace();
  for (;;) {
    if (const int s = StopSignals::received(); s && endReason_.empty()) {
      // What is queued now is handed over; nothing more is taken, so the end is bounded.
      std::lock_guard<std::mutex> lock(inbox_->mutex);
      inbox_->closed = true;
      endReason_ = endReason();
    }
    {
      std::unique_lock<std::mutex> lock(inbox_->mutex);
      if (!inbox_->queue.empty()) {
        current_ = std::move(inbox_->queue.front());
        inbox_->queue.pop_front();
        --inbox_->queued[current_.connection];
        lock.unlock();
        checkFirst(current_);
        message.connection = current_.connection;
        message.index = handed_++;
        message.recordTime = rosmsgTime(current_.message.receiptTime);
        message.data = current_.message.bytes.data();
        message.size = current_.message.bytes.size();
        lastMessage_ = current_.message.receiptWall;
        return true;
      }
      if (inbox_->closed) return false;
    }
    if (!node_->running())
      fail("the ROS node " + node_->name() +
           " was shut down (rosnode kill, or another node started with its name)");
    const double now = RosNode::wallNow();
    if (now >= nextMasterCheck_) {
      if (!node_->masterReachable()) fail("the ROS master went away (it no longer answers)");
      nextMasterCheck_ = now + options_.masterCheckPeriod;
    }
    if (now >= nextDiscovery_) discover();
    const double quiet = now - (lastMessage_ > 0 ? lastMessage_ : started_);
    if (options_.idleTimeout > 0 && lastMessage_ > 0 && quiet > options_.idleTimeout) {
      std::ostringstream reason;
      reason << "no message for " << options_.idleTimeout << " s (idle_timeout)";
      endReason_ = reason.str();
      return false;
    }
    if (!warnedWaiting_ && lastMessage_ == 0 && quiet > 5) {
      std::string list;
      for (const auto& t : options_.named) list += (list.empty() ? "" : ", ") + t;
      ROS_WARN_STREAM("strata: no message yet from " << name_
                                                     << " (subscribed: " << connections_.size()
                                                     << " topics; named: " << list << ")");
      warnedWaiting_ = true;
    }
    std::unique_lock<std::mutex> lock(inbox_->mutex);
    inbox_->arrived.wait_for(lock, std::chrono::duration<double>(options_.pollPeriod),
                             [&] { return !inbox_->queue.empty(); });
  }
}

std::string LiveTopics::endReason() const {
  if (!endReason_.empty() || !signals_) return endReason_;
  const int s = StopSignals::received();
  return s == 0 ? std::string() : s == SIGINT ? "SIGINT" : "SIGTERM";
}

std::vector<TopicFigures> LiveTopics::figures() const {
  std::lock_guard<std::mutex> lock(inbox_->mutex);
  return inbox_->figures;
}

std::size_t LiveTopics::highWater() const {
  std::lock_guard<std::mutex> lock(inbox_->mutex);
  return inbox_->highWater;
}

InputSummary LiveTopics::describeContainer() const {
  InputSummary s;
  s.path = node_->masterUri();
  s.format = "ROS 1 topics (live)";
  s.properties.emplace_back("node", node_->name());
  s.properties.emplace_back("clock", node_->simTime() ? "/clock (use_sim_time)" : "wall");
  for (const auto& f : figures()) {
    StreamSummary st;
    st.name = f.topic;
    st.type = f.type;
    st.count = f.received;
    s.streams.push_back(st);
  }
  return s;
}

}  // namespace strata::ros1
