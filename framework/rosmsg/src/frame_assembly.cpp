// Frames from the decoded messages: one per frame-topic message, other sensor messages joined by
// nearest stamp, tf / odometry / ground truth sampled at the frame's stamp (recording_reader.h).
#include <strata/errors.h>
#include <strata/odometry.h>
#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/recording_reader.h>

#include <mrpt/obs/CObservationOdometry.h>

#include <algorithm>
#include <limits>

namespace strata::rosmsg {

bool RecordingReader::readMore() {
  RawMessage m;
  try {
    if (!source_->next(m)) {
      ended_ = true;
      return false;
    }
    ingest(m);
  } catch (...) {
    // Everything read before stays: the frames are completed, the error comes after them.
    pendingError_ = std::current_exception();
    ended_ = true;
    return false;
  }
  return true;
}

bool RecordingReader::next(Frame& frame) {
  for (;;) {
    if (!ready_.empty()) {
      const std::size_t index = frame.index;
      frame = std::move(ready_.front());
      frame.index = index;
      ready_.pop_front();
      return true;
    }
    if (done_ || ended_) {
      if (!done_ && ended_ && emitReady(true)) continue;
      done_ = true;
      if (pendingError_) {
        auto e = pendingError_;
        pendingError_ = nullptr;
        std::rethrow_exception(e);
      }
      return false;
    }
    if (readMore()) emitReady(false);
  }
}

bool RecordingReader::emitReady(bool flushAll) {
  bool emitted = false;
  while (!triggers_.empty() && !done_) {
    double mid = std::numeric_limits<double>::infinity();
    if (triggers_.size() >= 2) mid = 0.5 * (triggers_[0].t + triggers_[1].t);
    bool byNext = triggers_.size() >= 2 && watermark_ >= mid + options_.reorderWindow;
    if (byNext && options_.settledFrames && signalsBehind(triggers_.front(), false)) {
      byNext = watermark_ >= triggers_.front().t + options_.signalWait;
      if (byNext) ++stats_.framesBeforeTheirSignals;
    }
    const bool early = !flushAll && !byNext && settledAlone(triggers_.front());
    if (!flushAll && !byNext && !early) break;
    if (early) {
      ++stats_.framesSettledEarly;
      mid = triggers_.front().t;  // nothing else joins; a later sensor message is late
    }
    Pending trigger = std::move(triggers_.front());
    triggers_.pop_front();
    std::vector<Pending> joined;
    auto keep = std::stable_partition(waiting_.begin(), waiting_.end(),
                                      [&](const Pending& p) { return !(p.t < mid); });
    for (auto it = keep; it != waiting_.end(); ++it) {
      if (it->t < lastMid_) ++stats_.late;
      joined.push_back(std::move(*it));
    }
    waiting_.erase(keep, waiting_.end());
    lastMid_ = mid;
    const std::size_t index = framesAssembled_++;
    if (options_.frames.skips(index)) {
      ++stats_.framesSkipped;
      continue;
    }
    Frame f;
    buildFrame(trigger, std::move(joined), f);
    ready_.push_back(std::move(f));
    emitted = true;
    ++stats_.framesProduced;
    if (options_.frames.exhausted(index + 1, stats_.framesProduced)) done_ = true;
  }
  if (flushAll && triggers_.empty()) waiting_.clear();  // no frame to join
  return emitted;
}

const RecordingReader::OdometryTrack* RecordingReader::chosenOdometry() const {
  const OdometryTrack* track = nullptr;
  for (const auto& [topic, t] : odometry_)
    if (TfBuffer::normalise(topic) == TfBuffer::normalise(odometryTopic_)) track = &t;
  return track;
}

bool RecordingReader::settledAlone(const Pending& trigger) {
  if (!options_.settledFrames) return false;
  const auto& conns = source_->connections();
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    const Route& r = routes_[i];
    if (!r.error.empty()) continue;
    if ((r.role == TopicRole::Scan || r.role == TopicRole::Cloud || r.role == TopicRole::Imu) &&
        TfBuffer::normalise(conns[i].topic) != TfBuffer::normalise(frameTopic_))
      return false;  // another sensor's messages may still join the frame
  }
  return !signalsBehind(trigger, true);
}

bool RecordingReader::signalsBehind(const Pending& trigger, bool unconnectedTransformsHold) {
  // A topic that is there (an Odometry topic, the ground truth) holds the frame from the start;
  // for the batch rule's wait a transform does only once tf connects its frames (a sensor frame
  // absent from tf is common), for a frame settled alone always.
  const double t = trigger.t;
  const std::string base = TfBuffer::normalise(options_.baseFrame);
  const auto transformBehind = [&](const std::string& target, const std::string& source) {
    return (unconnectedTransformsHold || tf_.connected(target, source)) &&
           !tf_.settled(target, source, t);
  };
  const std::string sensor = TfBuffer::normalise(trigger.frameId);
  if (!sensor.empty() && sensor != base && transformBehind(base, sensor)) return true;
  // Among the connections known now: a live source lists its topics before their messages.
  if (!odometryChosen_) chooseOdometry();
  if (odometryFromTf_ && transformBehind(options_.odomFrame, base)) return true;
  if (!odometryTopic_.empty()) {
    const OdometryTrack* track = chosenOdometry();
    if (!track || track->poses.empty() || track->poses.lastTime() < t) return true;
  }
  const bool groundTruth = std::any_of(routes_.begin(), routes_.end(), [](const Route& r) {
    return r.error.empty() && r.role == TopicRole::GroundTruth;
  });
  return groundTruth && (groundTruth_.empty() || groundTruth_.lastTime() < t);
}

void RecordingReader::placeSensor(Pending& p) {
  const std::string frame = TfBuffer::normalise(p.frameId);
  if (frame.empty() || frame == TfBuffer::normalise(options_.baseFrame)) return;
  const auto mount = tf_.lookup(options_.baseFrame, frame, p.t);
  if (!mount) {
    if (options_.missingSensorPose == RecordingOptions::MissingPose::Error)
      throw DataError(source_->name(), p.index,
                      "topic " + p.topic + ": no transform from " + options_.baseFrame + " to " +
                          frame + " at " + std::to_string(p.t) + " s in " + options_.tfTopic +
                          " or " + options_.tfStaticTopic);
    ++stats_.missingTransforms[frame];
    return;
  }
  if (mount->extrapolation > 0) ++stats_.extrapolated;
  mrpt::poses::CPose3D inFrame;  // the conversion's own offset (a scan's centre yaw)
  p.obs->getSensorPose(inFrame);
  p.obs->setSensorPose(mount->pose + inFrame);
}

void RecordingReader::buildFrame(const Pending& trigger, std::vector<Pending>&& joined, Frame& f) {
  const double t = trigger.t;
  f.timestamp = trigger.obs->timestamp;
  f.sourceRecord =
      source_->name() + "#" + std::to_string(trigger.index) + " (" + trigger.topic + ")";
  joined.push_back(trigger);
  std::stable_sort(joined.begin(), joined.end(),
                   [](const Pending& a, const Pending& b) { return a.t < b.t; });
  for (auto& p : joined) {
    placeSensor(p);
    f.observations.insert(p.obs);
    ++stats_.observations;
  }

  if (!odometryChosen_) chooseOdometry();
  std::optional<PoseTrack::Result> odometry;
  const OdometryTrack* track = chosenOdometry();
  if (odometryFromTf_)
    odometry = tf_.lookup(options_.odomFrame, options_.baseFrame, t);
  else if (track)
    odometry = track->poses.at(t, options_.maxExtrapolation);
  if (odometry) {
    ++stats_.framesWithOdometry;
    if (odometry->extrapolation > 0) ++stats_.extrapolated;
    f.odometryAbsolute = odometry->pose;
    if (previousOdometry_) {
      const mrpt::poses::CPose3D delta = odometry->pose - *previousOdometry_;
      auto increment = gaussianOdometryIncrement(mrpt::poses::CPose2D(delta));
      increment.mean = delta;
      f.odometryIncrement = increment;
    }
    previousOdometry_ = odometry->pose;
    auto obs = mrpt::obs::CObservationOdometry::Create();
    obs->sensorLabel = odometryFromTf_ ? options_.odomFrame : TfBuffer::normalise(odometryTopic_);
    obs->timestamp = f.timestamp;
    obs->odometry = mrpt::poses::CPose2D(odometry->pose);
    if (track) {
      auto nearest = std::min_element(
          track->twists.begin(), track->twists.end(),
          [&](const Twist2& a, const Twist2& b) { return std::abs(a.t - t) < std::abs(b.t - t); });
      if (nearest != track->twists.end() && std::abs(nearest->t - t) <= options_.maxExtrapolation) {
        obs->hasVelocities = true;
        obs->velocityLocal = nearest->v;
      }
    }
    f.observations.insert(obs);
  }
  if (const auto truth = groundTruth_.at(t, options_.maxExtrapolation)) {
    ++stats_.framesWithGroundTruth;
    if (truth->extrapolation > 0) ++stats_.extrapolated;
    f.groundTruth = truth->pose;
  }
}

}  // namespace strata::rosmsg
