/// @file recording_reader.h
/// From a recording's messages (a MessageSource: bag, MCAP, live topics) to strata::Frames:
/// the core that rosbag_source and mcap_source share.
///
/// Topics and what they become:
/// - sensor topics: sensor_msgs/LaserScan -> CObservation2DRangeScan, sensor_msgs/PointCloud2
///   -> CObservationRotatingScan when it has ring and time fields, else CObservationPointCloud
///   (pointcloud.h), sensor_msgs/Imu -> CObservationIMU; by default every such topic, else those
///   listed. The sensor label is the topic without its leading '/'.
/// - /tf and /tf_static (tf2_msgs/TFMessage; ROS 1's older tf/tfMessage too): each sensor's pose
///   on the base frame (REP-105 `base_link`) at its message's stamp, from the frame its header
///   names; and the odometry (odom -> base_link) when no odometry topic is used.
/// - odometry: a nav_msgs/Odometry topic (`auto`: the only one besides the ground truth's, else
///   the one named `odom` when there are several, else /tf when there is a tf topic), sampled at
///   each frame's time: `frame.odometryAbsolute`, `frame.odometryIncrement` from the previous
///   frame's (covariance of MRPT's default Gaussian motion model on the planar increment), and a
///   CObservationOdometry labelled with the topic (or "odom" from /tf).
/// - ground truth: a named nav_msgs/Odometry, geometry_msgs/PoseStamped or
///   PoseWithCovarianceStamped topic (`auto`: /ground_truth when there is one, as rosbag_writer
///   and mcap_writer name it), sampled at each frame's time: `frame.groundTruth`.
///
/// Frames are assembled by stamp like rawlog_source's observations-only logs: one frame per
/// message of the frame topic (default: the first point cloud topic, else the first scan topic,
/// else the first IMU topic, in connection order; for a container without an index, among the
/// connections known at its first sensor message); every other sensor message joins the frame
/// whose stamp is nearest (before the first frame: the first). Sampled signals (tf, odometry,
/// ground truth) are interpolated at the stamp, and held at their nearest sample up to
/// `maxExtrapolation` beyond. Messages arrive in recording order, which need not be stamp order:
/// a frame is complete once a stamp `reorderWindow` past the midpoint to the next frame has been
/// seen (a message older than that joins the next frame and is counted as late). With
/// `settledFrames` (live sources) a frame is also complete before the next frame message, as
/// soon as nothing still to come can change it: no sensor topic but the frame topic is in use,
/// and every sampled signal the frame reads (its sensor's mount, the odometry, the ground truth)
/// has data at or after its stamp. Messages of each topic arriving in stamp order, such frames
/// are those the batch rule assembles. With `settledFrames` the batch rule also waits for those
/// signals (live topics are separate connections: one may lag another on a loaded machine; a
/// transform once tf connects its frames), up to a stamp `signalWait` past the frame's; a frame
/// built then without them is counted. The odometry is then chosen at the first frame message
/// among the connections known by then (a live source lists its topics before their messages;
/// a container that reveals connections as it goes should not use settledFrames).
///
/// Errors, as strata::DataError naming the file, the message's index in the file and its topic:
/// a damaged container, a message that does not decode, a topic whose type is not one its role
/// takes (the tf topics, a named topic, one topic with two types), an encoding or a message
/// definition Strata does not decode, and (with MissingPose::Error) a sensor frame absent from
/// tf. The frames assembled before the error are returned first; the error is raised by the
/// following next().
#pragma once

#include <strata/file_source.h>
#include <strata/frame.h>
#include <strata/input_summary.h>
#include <strata/rosmsg/message_source.h>
#include <strata/rosmsg/pointcloud.h>
#include <strata/rosmsg/tf_buffer.h>

#include <mrpt/obs/CActionRobotMovement2D.h>

#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace strata::rosmsg {

/// An option that does not fit the recording (several Odometry topics for `auto`, ...): `key` is
/// the option's parameter name; RecordingSource turns it into a ConfigError.
class OptionError : public std::runtime_error {
 public:
  OptionError(std::string key, const std::string& what)
      : std::runtime_error(what), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

struct RecordingOptions {
  std::vector<std::string> topics;     ///< sensor topics (empty: every supported one)
  std::string frameTopic;              ///< "" : chosen as in the file comment
  std::string odometryTopic = "auto";  ///< "auto", "tf", "none" or an Odometry topic
  /// "auto" (/ground_truth when the recording has it), "" (none) or a topic.
  std::string groundTruthTopic = "auto";
  std::string tfTopic = "/tf", tfStaticTopic = "/tf_static";
  std::string baseFrame = "base_link", odomFrame = "odom";  ///< REP-105
  enum class MissingPose { Identity, Error } missingSensorPose = MissingPose::Identity;
  enum class Stamps { Header, Record } stamps = Stamps::Header;
  double reorderWindow = 0.5;     ///< s
  double maxExtrapolation = 0.2;  ///< s
  /// Complete a frame as soon as later messages cannot change it (see the file comment).
  bool settledFrames = false;
  /// With settledFrames: how far past a frame's stamp the stamps seen may go while the frame
  /// waits for its sampled signals (a stream that stopped does not hold the frames forever).
  double signalWait = 5.0;  ///< s
  CloudOptions cloud;
  FrameRange frames;  ///< frames produced, as indices in recording order
  /// Sensor messages waiting for a frame message before the reader gives up (a wrong frame
  /// topic would otherwise hold the whole recording in memory).
  std::size_t maxPending = 20000;
};

/// What a topic is used for.
enum class TopicRole { Unused, Scan, Cloud, Imu, Odometry, GroundTruth, Tf, TfStatic };
const char* topicRoleName(TopicRole role);

struct TopicStats {
  std::string topic, type;
  TopicRole role = TopicRole::Unused;
  std::size_t messages = 0;
};

struct RecordingStats {
  std::size_t messages = 0;        ///< read from the container
  std::size_t unusedMessages = 0;  ///< on topics not used
  std::size_t framesProduced = 0, framesSkipped = 0;
  std::size_t observations = 0;          ///< sensor observations in produced frames
  std::size_t late = 0;                  ///< joined a later frame than their stamp's
  std::size_t stampsFromRecordTime = 0;  ///< header stamp 0: the record time was used
  std::size_t trailingBytes = 0;         ///< messages with bytes after their last field
  std::size_t framesWithOdometry = 0, framesWithGroundTruth = 0;
  std::size_t framesSettledEarly = 0;  ///< complete before the next frame message (settledFrames)
  /// Built (settledFrames) when the stamps seen went `signalWait` past the frame's, before every
  /// sampled signal it reads reached its stamp.
  std::size_t framesBeforeTheirSignals = 0;
  std::size_t extrapolated = 0;  ///< samples held beyond their data (within maxExtrapolation)
  std::map<std::string, std::size_t> missingTransforms;  ///< sensor frame -> observations
  std::size_t cloudInvalidPoints = 0, cloudSharedCells = 0, cloudBeyondRange = 0;
  std::map<std::string, std::vector<double>> ringElevations;  ///< topic -> first scan's (rad)
  std::vector<TopicStats> topics;  ///< in connection order, one per topic
  std::string frameTopic, odometrySource;
};

class RecordingReader {
 public:
  /// Resolves the topics an indexed source lists right away. Throws DataError from the source.
  RecordingReader(std::unique_ptr<MessageSource> source, RecordingOptions options);
  ~RecordingReader();

  /// Fill the next frame (all fields but `index`); false at the end of the recording or of the
  /// frame range. Throws DataError as the file comment says.
  bool next(Frame& frame);

  double progress() const { return source_->progress(); }
  /// Frames expected: the frame topic's message count when the container says, capped by the
  /// frame range; nullopt otherwise.
  std::optional<std::size_t> expectedFrames() const;
  const RecordingStats& stats() const;
  const MessageSource& source() const { return *source_; }
  const RecordingOptions& options() const { return options_; }

  /// The container's summary with each topic's role; counts a non-indexed container's messages
  /// by reading it (nothing is decoded). Call before next().
  InputSummary describe();

  /// Topic names of every connection known so far (for messages).
  std::vector<std::string> topicNames() const;

 private:
  struct Route {
    TopicRole role = TopicRole::Unused;
    std::optional<MessageType> type;
    std::string label;
    std::string error;      // raised at the connection's first message
    std::size_t topic = 0;  // index in stats_.topics
    std::size_t seen = 0;   // messages of this connection
  };
  struct Pending {
    double t;
    mrpt::obs::CObservation::Ptr obs;
    std::string frameId;
    std::string topic;
    std::size_t index;  // message index in the file
  };
  struct Twist2 {
    double t;
    mrpt::math::TTwist2D v;
  };

  std::string groundTruthTopic() const;
  void resolveRoutes();
  Route resolve(std::size_t connection);
  void chooseFrameTopic();
  void chooseOdometry();
  void ingest(const RawMessage& m);
  void addObservation(const RawMessage& m, const Route& r, double t,
                      mrpt::obs::CObservation::Ptr obs, const std::string& frameId);
  Time stampOf(const Header& h, const RawMessage& m);
  bool readMore();
  bool emitReady(bool flushAll);
  bool settledAlone(const Pending& trigger);
  /// A sampled signal the frame reads has no data at the frame's stamp yet (settledFrames); a
  /// transform whose frames tf does not connect counts only if `unconnectedTransformsHold`.
  bool signalsBehind(const Pending& trigger, bool unconnectedTransformsHold);
  void buildFrame(const Pending& trigger, std::vector<Pending>&& joined, Frame& frame);
  void placeSensor(Pending& p);
  [[noreturn]] void fail(const RawMessage& m, const std::string& what) const;

  std::unique_ptr<MessageSource> source_;
  RecordingOptions options_;
  std::vector<Route> routes_;
  std::map<std::string, std::size_t> topicIndex_;  // topic -> stats_.topics
  std::map<std::string, std::string> topicType_;   // topic -> first type seen
  std::set<std::string> odometryCandidates_;
  bool frameTopicChosen_ = false, odometryChosen_ = false;
  std::string frameTopic_, odometryTopic_;
  bool odometryFromTf_ = false;

  TfBuffer tf_;
  struct OdometryTrack {
    PoseTrack poses;
    std::deque<Twist2> twists;
  };
  std::map<std::string, OdometryTrack> odometry_;  // by topic, until one is chosen
  const OdometryTrack* chosenOdometry() const;
  PoseTrack groundTruth_;
  std::deque<Pending> triggers_;
  std::vector<Pending> waiting_;  // other sensor observations, not yet in a frame
  double watermark_ = -1e300;     // newest stamp seen (s)
  double lastMid_ = -1e300;       // the boundary of the last frame emitted
  std::deque<Frame> ready_;
  std::optional<mrpt::poses::CPose3D> previousOdometry_;
  mrpt::obs::CActionRobotMovement2D motionModel_;  // reused: its construction is not cheap
  std::size_t framesAssembled_ = 0;
  bool ended_ = false, done_ = false;
  std::exception_ptr pendingError_;

  // Decoding buffers, reused from message to message.
  LaserScan scan_;
  PointCloud2 cloud_;
  Imu imu_;
  Odometry odom_;
  TFMessage tfMessage_;
  PoseStamped pose_;
  PoseWithCovarianceStamped poseCov_;
  CloudConverter clouds_;

  mutable RecordingStats stats_;
};

}  // namespace strata::rosmsg
