// Routing and decoding of a recording's messages (the frame assembly is in frame_assembly.cpp).
#include <strata/errors.h>
#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/recording_reader.h>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationIMU.h>

#include <algorithm>

namespace strata::rosmsg {

namespace {

std::string labelOf(const std::string& topic) {
  return !topic.empty() && topic[0] == '/' ? topic.substr(1) : topic;
}

std::optional<TopicRole> sensorRole(MessageType t) {
  switch (t) {
    case MessageType::LaserScan:
      return TopicRole::Scan;
    case MessageType::PointCloud2:
      return TopicRole::Cloud;
    case MessageType::Imu:
      return TopicRole::Imu;
    default:
      return std::nullopt;
  }
}

bool isPoseType(MessageType t) {
  return t == MessageType::Odometry || t == MessageType::PoseStamped ||
         t == MessageType::PoseWithCovarianceStamped;
}

bool sameTopic(const std::string& a, const std::string& b) {
  return !a.empty() && !b.empty() && labelOf(a) == labelOf(b);
}

}  // namespace

const char* topicRoleName(TopicRole role) {
  switch (role) {
    case TopicRole::Unused:
      return "unused";
    case TopicRole::Scan:
      return "scan";
    case TopicRole::Cloud:
      return "point cloud";
    case TopicRole::Imu:
      return "imu";
    case TopicRole::Odometry:
      return "odometry";
    case TopicRole::GroundTruth:
      return "ground truth";
    case TopicRole::Tf:
      return "tf";
    case TopicRole::TfStatic:
      return "tf_static";
  }
  return "";
}

RecordingReader::RecordingReader(std::unique_ptr<MessageSource> source, RecordingOptions options)
    : source_(std::move(source)),
      options_(std::move(options)),
      tf_(60.0, options_.maxExtrapolation) {
  resolveRoutes();
  if (source_->indexed()) chooseFrameTopic(), chooseOdometry();
}

RecordingReader::~RecordingReader() = default;

std::string RecordingReader::groundTruthTopic() const {
  return options_.groundTruthTopic == "auto" ? "/ground_truth" : options_.groundTruthTopic;
}

RecordingReader::Route RecordingReader::resolve(std::size_t i) {
  const Connection& c = source_->connections()[i];
  Route r;
  r.type = messageTypeFromName(c.type);
  r.label = labelOf(c.topic);
  auto [it, added] = topicIndex_.try_emplace(c.topic, stats_.topics.size());
  if (added) stats_.topics.push_back({c.topic, c.type, TopicRole::Unused, 0});
  r.topic = it->second;
  const std::string wrongType = "is a " + c.type + " topic";

  const bool named = std::find_if(options_.topics.begin(), options_.topics.end(),
                                  [&](const std::string& t) { return sameTopic(t, c.topic); }) !=
                     options_.topics.end();
  if (sameTopic(c.topic, options_.tfTopic) || sameTopic(c.topic, options_.tfStaticTopic)) {
    r.role = sameTopic(c.topic, options_.tfTopic) ? TopicRole::Tf : TopicRole::TfStatic;
    if (r.type != MessageType::TFMessage) r.error = wrongType + " (tf2_msgs/TFMessage expected)";
  } else if (sameTopic(c.topic, groundTruthTopic()) &&
             (options_.groundTruthTopic != "auto" || (r.type && isPoseType(*r.type)))) {
    r.role = TopicRole::GroundTruth;
    if (!r.type || !isPoseType(*r.type))
      r.error = wrongType +
                " (the ground truth is a nav_msgs/Odometry, "
                "geometry_msgs/PoseStamped or PoseWithCovarianceStamped topic)";
  } else if (options_.odometryTopic != "auto" && options_.odometryTopic != "tf" &&
             options_.odometryTopic != "none" && sameTopic(c.topic, options_.odometryTopic)) {
    r.role = TopicRole::Odometry;
    if (r.type != MessageType::Odometry) r.error = wrongType + " (nav_msgs/Odometry expected)";
  } else if (r.type == MessageType::Odometry && options_.odometryTopic == "auto") {
    r.role = TopicRole::Odometry;
    odometryCandidates_.insert(c.topic);
  } else if (named || sameTopic(c.topic, options_.frameTopic)) {
    const auto role = r.type ? sensorRole(*r.type) : std::nullopt;
    r.role = role.value_or(TopicRole::Scan);
    if (!role)
      r.error = wrongType + " (sensor topics are sensor_msgs/LaserScan, PointCloud2 or Imu)";
  } else if (options_.topics.empty() && r.type && sensorRole(*r.type)) {
    r.role = *sensorRole(*r.type);
  }
  if (r.role != TopicRole::Unused && r.error.empty()) {
    if (!c.encoding)
      r.error = "is in the encoding '" + c.encodingName + "', which Strata does not decode";
    else if (!c.definitionProblem.empty())
      r.error = "has a message definition Strata does not decode: " + c.definitionProblem;
  }
  // One topic, one type: a second connection with another type is a broken recording.
  auto [known, first] = topicType_.try_emplace(c.topic, c.type);
  if (!first && known->second != c.type && r.role != TopicRole::Unused)
    r.error = "carries " + c.type + " on a second connection after " + known->second;
  if (stats_.topics[r.topic].role == TopicRole::Unused) stats_.topics[r.topic].role = r.role;
  return r;
}

void RecordingReader::resolveRoutes() {
  for (std::size_t i = routes_.size(); i < source_->connections().size(); ++i)
    routes_.push_back(resolve(i));
}

void RecordingReader::chooseFrameTopic() {
  frameTopicChosen_ = true;
  const auto& conns = source_->connections();
  // Named, or the first cloud topic, else scan, else IMU topic.
  frameTopic_ = options_.frameTopic;
  for (TopicRole want : {TopicRole::Cloud, TopicRole::Scan, TopicRole::Imu}) {
    if (!frameTopic_.empty()) break;
    for (std::size_t i = 0; i < routes_.size(); ++i)
      if (routes_[i].role == want && routes_[i].error.empty()) {
        frameTopic_ = conns[i].topic;
        break;
      }
  }
  stats_.frameTopic = frameTopic_;
}

void RecordingReader::chooseOdometry() {
  odometryChosen_ = true;
  const auto& conns = source_->connections();
  // Named, tf, none, or (auto) the one Odometry topic, else the one named odom, else tf.
  const std::string& o = options_.odometryTopic;
  if (o == "none") {
    odometryTopic_.clear();
  } else if (o == "tf") {
    odometryFromTf_ = true;
  } else if (o != "auto") {
    odometryTopic_ = o;
  } else if (odometryCandidates_.size() == 1) {
    odometryTopic_ = *odometryCandidates_.begin();
  } else if (odometryCandidates_.empty()) {
    // Odometry from tf when the recording has a tf topic at all.
    odometryFromTf_ = std::any_of(routes_.begin(), routes_.end(),
                                  [](const Route& r) { return r.role == TopicRole::Tf; });
  } else {
    for (const auto& t : odometryCandidates_)
      if (labelOf(t) == "odom" || (t.size() > 5 && t.compare(t.size() - 5, 5, "/odom") == 0))
        odometryTopic_ = t;
    if (odometryTopic_.empty()) {
      std::string list;
      for (const auto& t : odometryCandidates_) list += (list.empty() ? "" : ", ") + t;
      if (source_->indexed())
        throw OptionError("odometry_topic", "is 'auto' but " + source_->name() +
                                                " has several nav_msgs/Odometry topics (" + list +
                                                "): name one, or 'tf' or 'none'");
      odometryTopic_ = *odometryCandidates_.begin();
    }
  }
  for (std::size_t i = 0; i < routes_.size(); ++i)
    if (routes_[i].role == TopicRole::Odometry && !sameTopic(conns[i].topic, odometryTopic_)) {
      routes_[i].role = TopicRole::Unused;
      stats_.topics[routes_[i].topic].role = TopicRole::Unused;
    }
  stats_.odometrySource = odometryFromTf_ ? "tf " + options_.odomFrame + " -> " + options_.baseFrame
                          : odometryTopic_.empty() ? "none"
                                                   : odometryTopic_;
}

void RecordingReader::fail(const RawMessage& m, const std::string& what) const {
  const Connection& c = source_->connections()[m.connection];
  const Route& r = routes_[m.connection];
  throw DataError(
      source_->name(), m.index,
      "topic " + c.topic + " (message " + std::to_string(r.seen - 1) + " of the topic) " + what);
}

Time RecordingReader::stampOf(const Header& h, const RawMessage& m) {
  if (options_.stamps == RecordingOptions::Stamps::Record ||
      (h.stamp.sec == 0 && h.stamp.nsec == 0)) {
    if (options_.stamps == RecordingOptions::Stamps::Header) ++stats_.stampsFromRecordTime;
    return m.recordTime;
  }
  return h.stamp;
}

void RecordingReader::ingest(const RawMessage& m) {
  resolveRoutes();
  Route& r = routes_.at(m.connection);
  ++r.seen;
  ++stats_.messages;
  ++stats_.topics[r.topic].messages;
  if (r.role == TopicRole::Unused) {
    ++stats_.unusedMessages;
    return;
  }
  if (!r.error.empty()) fail(m, r.error);
  if (odometryChosen_ && r.role == TopicRole::Odometry &&
      !sameTopic(source_->connections()[m.connection].topic, odometryTopic_)) {
    r.role = TopicRole::Unused;  // a candidate not chosen (topic seen after the choice)
    ++stats_.unusedMessages;
    return;
  }
  const Encoding e = *source_->connections()[m.connection].encoding;
  DecodeInfo info;
  try {
    switch (*r.type) {
      case MessageType::LaserScan: {
        info = decode(e, m.data, m.size, scan_);
        scan_.header.stamp = stampOf(scan_.header, m);
        auto obs = mrpt::obs::CObservation2DRangeScan::Create();
        toObservation(scan_, mrpt::poses::CPose3D(), r.label, *obs);
        addObservation(m, r, toSeconds(scan_.header.stamp), obs, scan_.header.frameId);
        break;
      }
      case MessageType::PointCloud2: {
        BytesView points;  // the cloud's points stay in the message (not copied)
        info = decodeInPlace(e, m.data, m.size, cloud_, points);
        cloud_.header.stamp = stampOf(cloud_.header, m);
        const CloudLayout layout(cloud_, points.data, points.size);
        CloudInfo ci;
        mrpt::obs::CObservation::Ptr obs;
        if (isRotatingScan(layout, options_.cloud)) {
          auto rs = mrpt::obs::CObservationRotatingScan::Create();
          clouds_.setRingElevations(!stats_.ringElevations.count(r.label));  // reported once
          clouds_.toRotatingScan(cloud_, layout, {}, r.label, options_.cloud, *rs, ci);
          if (!stats_.ringElevations.count(r.label))
            stats_.ringElevations[r.label] = ci.ringElevations;
          obs = rs;
        } else {
          auto pc = mrpt::obs::CObservationPointCloud::Create();
          clouds_.toPointCloud(cloud_, layout, {}, r.label, options_.cloud, *pc, ci);
          obs = pc;
        }
        stats_.cloudInvalidPoints += ci.invalidPoints;
        stats_.cloudSharedCells += ci.sharedCells;
        stats_.cloudBeyondRange += ci.beyondRange;
        addObservation(m, r, mrpt::Clock::toDouble(obs->timestamp), obs, cloud_.header.frameId);
        break;
      }
      case MessageType::Imu: {
        info = decode(e, m.data, m.size, imu_);
        imu_.header.stamp = stampOf(imu_.header, m);
        auto obs = mrpt::obs::CObservationIMU::Create();
        toObservation(imu_, {}, r.label, *obs);
        addObservation(m, r, toSeconds(imu_.header.stamp), obs, imu_.header.frameId);
        break;
      }
      case MessageType::Odometry: {
        info = decode(e, m.data, m.size, odom_);
        const double t = toSeconds(stampOf(odom_.header, m));
        const mrpt::poses::CPose3D pose = toPose(odom_.pose.pose);
        if (r.role == TopicRole::GroundTruth) {
          groundTruth_.add(t, pose, 60.0);
        } else {
          OdometryTrack& track = odometry_[source_->connections()[m.connection].topic];
          track.poses.add(t, pose, 60.0);
          const Twist& tw = odom_.twist.twist;
          track.twists.push_back({t, {tw.linear.x, tw.linear.y, tw.angular.z}});
          while (track.twists.size() > 2 && track.twists.back().t - track.twists.front().t > 60.0)
            track.twists.pop_front();
        }
        watermark_ = std::max(watermark_, t);
        break;
      }
      case MessageType::PoseStamped: {
        info = decode(e, m.data, m.size, pose_);
        const double t = toSeconds(stampOf(pose_.header, m));
        groundTruth_.add(t, toPose(pose_.pose), 60.0);
        watermark_ = std::max(watermark_, t);
        break;
      }
      case MessageType::PoseWithCovarianceStamped: {
        info = decode(e, m.data, m.size, poseCov_);
        const double t = toSeconds(stampOf(poseCov_.header, m));
        groundTruth_.add(t, toPose(poseCov_.pose.pose), 60.0);
        watermark_ = std::max(watermark_, t);
        break;
      }
      case MessageType::TFMessage: {
        info = decode(e, m.data, m.size, tfMessage_);
        const bool isStatic = r.role == TopicRole::TfStatic;
        for (auto& t : tfMessage_.transforms) {
          if (!(t.header.stamp.sec || t.header.stamp.nsec)) t.header.stamp = m.recordTime;
          tf_.add(t, isStatic);
          if (!isStatic) watermark_ = std::max(watermark_, toSeconds(t.header.stamp));
        }
        break;
      }
      default:
        break;
    }
  } catch (const WireError& err) {
    fail(m, std::string("does not decode as ") + ros1Name(*r.type) + ": " + err.what());
  } catch (const ConversionError& err) {
    fail(m, std::string("cannot be converted: ") + err.what());
  }
  if (info.trailingBytes) ++stats_.trailingBytes;
}

void RecordingReader::addObservation(const RawMessage& m, const Route& r, double t,
                                     mrpt::obs::CObservation::Ptr obs, const std::string& frameId) {
  const Connection& c = source_->connections()[m.connection];
  Pending p{t, std::move(obs), frameId, c.topic, m.index};
  watermark_ = std::max(watermark_, t);
  if (!frameTopicChosen_) chooseFrameTopic();
  if (sameTopic(c.topic, frameTopic_)) {
    triggers_.push_back(std::move(p));
    return;
  }
  waiting_.push_back(std::move(p));
  if (waiting_.size() > options_.maxPending)
    fail(m, "is one of " + std::to_string(waiting_.size()) +
                " sensor messages waiting for a message of the frame topic " +
                (frameTopic_.empty() ? std::string("(none)") : frameTopic_) +
                ": is frame_topic right?");
  (void)r;
}

std::vector<std::string> RecordingReader::topicNames() const {
  std::vector<std::string> out;
  for (const auto& t : stats_.topics) out.push_back(t.topic);
  return out;
}

const RecordingStats& RecordingReader::stats() const { return stats_; }

std::optional<std::size_t> RecordingReader::expectedFrames() const {
  if (!source_->indexed() || frameTopic_.empty()) return std::nullopt;
  std::size_t n = 0;
  for (const auto& c : source_->connections())
    if (sameTopic(c.topic, frameTopic_)) n += c.count.value_or(0);
  return options_.frames.producedOf(n);
}

InputSummary RecordingReader::describe() {
  InputSummary s = source_->describeContainer();
  if (!source_->indexed()) {
    // Count every connection's messages by reading the file (nothing is decoded).
    std::map<std::string, StreamSummary> byTopic;
    RawMessage m;
    while (source_->next(m)) {
      const Connection& c = source_->connections()[m.connection];
      auto& st = byTopic[c.topic];
      st.name = c.topic;
      st.type = c.type;
      ++st.count;
      const double t = toSeconds(m.recordTime);
      st.first = st.first ? std::min(*st.first, t) : t;
      st.last = st.last ? std::max(*st.last, t) : t;
    }
    s.streams.clear();
    for (const auto& c : source_->connections())
      if (byTopic.count(c.topic)) s.streams.push_back(byTopic[c.topic]), byTopic.erase(c.topic);
    s.start.reset(), s.end.reset();
    for (const auto& st : s.streams) {
      if (st.first) s.start = s.start ? std::min(*s.start, *st.first) : *st.first;
      if (st.last) s.end = s.end ? std::max(*s.end, *st.last) : *st.last;
    }
  }
  resolveRoutes();
  if (!frameTopicChosen_) chooseFrameTopic();
  if (!odometryChosen_) chooseOdometry();
  // One row per topic (a bag may have several connections per topic), with its role.
  std::vector<StreamSummary> merged;
  for (const auto& st : s.streams) {
    auto it = std::find_if(merged.begin(), merged.end(),
                           [&](const StreamSummary& m) { return m.name == st.name; });
    if (it == merged.end()) {
      merged.push_back(st);
      continue;
    }
    it->count += st.count;
    if (st.first) it->first = it->first ? std::min(*it->first, *st.first) : *st.first;
    if (st.last) it->last = it->last ? std::max(*it->last, *st.last) : *st.last;
  }
  for (auto& st : merged) {
    const auto it = topicIndex_.find(st.name);
    if (it == topicIndex_.end()) continue;
    std::size_t route = 0;
    while (route < routes_.size() && routes_[route].topic != it->second) ++route;
    const Route& r = routes_[route];
    if (!r.error.empty())
      st.note = "not read: " + r.error;
    else if (r.role == TopicRole::Unused)
      st.note = r.type ? "not used" : "not read (type not supported)";
    else if (sameTopic(st.name, frameTopic_))
      st.note = "frames (" + std::string(topicRoleName(r.role)) + ")";
    else
      st.note = topicRoleName(r.role);
    if (st.note == "odometry" || st.note == "ground truth" || st.note.rfind("tf", 0) == 0) continue;
    if (st.note.rfind("frames", 0) == 0 && !s.frames) s.frames = st.count;
  }
  s.streams = std::move(merged);
  s.properties.emplace_back("odometry", stats_.odometrySource);
  return s;
}

}  // namespace strata::rosmsg
