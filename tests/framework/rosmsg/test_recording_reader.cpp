// The recording core on a recording made in memory: frames by nearest stamp whatever the
// arrival order, sensor poses from tf, odometry from a topic or from tf, ground truth, the frame
// range, and errors raised after the frames before them.
#include <strata/errors.h>
#include <strata/rosmsg/conversions.h>
#include <strata/rosmsg/recording_reader.h>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace strata;
using namespace strata::rosmsg;

namespace {

Time at(double t) {
  const auto s = static_cast<std::int64_t>(std::floor(t));
  return {s, static_cast<std::uint32_t>(std::llround((t - static_cast<double>(s)) * 1e9))};
}

/// A recording held in memory: connections and encoded messages, indexed or streamed.
class MemoryRecording : public MessageSource {
 public:
  explicit MemoryRecording(bool indexed) : indexed_(indexed) {}
  std::size_t connection(const std::string& topic, MessageType type, bool supported = true) {
    Connection c;
    c.topic = topic;
    c.type = ros1Name(type);
    c.encodingName = supported ? "ros1" : "protobuf";
    if (supported) c.encoding = Encoding::Ros1;
    all_.push_back(c);
    return all_.size() - 1;
  }
  template <class M>
  void add(std::size_t conn, double recordTime, const M& m) {
    messages_.push_back({conn, at(recordTime), encode(Encoding::Ros1, m)});
    ++count_[conn];
  }
  void failAfter(std::size_t n) { failAfter_ = n; }

  const std::vector<Connection>& connections() const override { return visible_(); }
  bool next(RawMessage& m) override {
    if (next_ == failAfter_) throw DataError("mem", next_, "the recording is damaged here");
    if (next_ >= messages_.size()) return false;
    const auto& e = messages_[next_];
    if (!indexed_)
      while (shown_ <= e.conn) ++shown_;
    m.connection = e.conn;
    m.index = next_++;
    m.recordTime = e.time;
    m.data = e.bytes.data();
    m.size = e.bytes.size();
    return true;
  }
  double progress() const override { return double(next_) / double(messages_.size() + 1); }
  std::size_t read() const { return next_; }
  const std::string& name() const override { return name_; }
  bool indexed() const override { return indexed_; }
  InputSummary describeContainer() const override {
    InputSummary s;
    s.format = "memory";
    for (std::size_t i = 0; i < all_.size(); ++i) {
      StreamSummary st;
      st.name = all_[i].topic;
      st.type = all_[i].type;
      st.count = count_.count(i) ? count_.at(i) : 0;
      s.streams.push_back(st);
    }
    return s;
  }
  void seal() {
    for (std::size_t i = 0; i < all_.size(); ++i) all_[i].count = count_[i];
  }

 private:
  const std::vector<Connection>& visible_() const {
    if (indexed_) return all_;
    visible.assign(all_.begin(), all_.begin() + static_cast<std::ptrdiff_t>(shown_));
    return visible;
  }
  struct Entry {
    std::size_t conn;
    Time time;
    std::vector<std::uint8_t> bytes;
  };
  bool indexed_;
  std::vector<Connection> all_;
  mutable std::vector<Connection> visible;
  std::vector<Entry> messages_;
  std::map<std::size_t, std::size_t> count_;
  std::size_t next_ = 0, shown_ = 0, failAfter_ = static_cast<std::size_t>(-1);
  std::string name_ = "mem";
};

LaserScan scan(double t, const std::string& frame) {
  LaserScan s;
  s.header.stamp = at(t);
  s.header.frameId = frame;
  s.angleMin = -1, s.angleMax = 1, s.angleIncrement = 1;
  s.rangeMax = 10;
  s.ranges = {1, 2, 3};
  return s;
}

TFMessage transform(double t, const std::string& parent, const std::string& child,
                    const mrpt::poses::CPose3D& p) {
  TFMessage m;
  m.transforms.resize(1);
  m.transforms[0].header.stamp = at(t);
  m.transforms[0].header.frameId = parent;
  m.transforms[0].childFrameId = child;
  m.transforms[0].transform = toRosTransform(p);
  return m;
}

std::vector<Frame> readAll(RecordingReader& r, std::string* error = nullptr) {
  std::vector<Frame> out;
  Frame f;
  try {
    while (r.next(f)) out.push_back(f), f = Frame();
  } catch (const DataError& e) {
    if (!error) throw;
    *error = e.what();
  }
  return out;
}

/// Two lasers at 10 Hz, the rear one 30 ms later, IMU at 50 Hz, odometry on /tf; messages are
/// recorded 80 ms after their stamp (scans) and at once (tf, IMU), so arrival is not stamp order.
std::unique_ptr<MemoryRecording> twoLasers(bool indexed) {
  auto rec = std::make_unique<MemoryRecording>(indexed);
  const auto front = rec->connection("/front_scan", MessageType::LaserScan);
  const auto rear = rec->connection("/rear_scan", MessageType::LaserScan);
  const auto imu = rec->connection("/imu", MessageType::Imu);
  const auto tf = rec->connection("/tf", MessageType::TFMessage);
  const auto tfs = rec->connection("/tf_static", MessageType::TFMessage);
  rec->add(tfs, 100.0, transform(0, "base_link", "front", {0.3, 0, 0.2, 0, 0, 0}));
  for (int k = 0; k < 100; ++k) {
    const double t = 100.0 + 0.02 * k;
    rec->add(tf, t, transform(t, "odom", "base_link", {0.5 * (t - 100), 0, 0, 0, 0, 0}));
    Imu m;
    m.header.stamp = at(t);
    m.header.frameId = "base_link";
    rec->add(imu, t, m);
    if (k % 5 == 4) {  // scans stamped 80 ms before they are recorded
      rec->add(front, t, scan(t - 0.08, "front"));
      rec->add(rear, t, scan(t - 0.05, "rear"));
    }
  }
  rec->seal();
  return rec;
}

}  // namespace

TEST(RecordingReader, FramesByNearestStampWithSensorPosesAndOdometryFromTf) {
  for (bool indexed : {true, false}) {
    RecordingReader reader(twoLasers(indexed), {});
    const auto frames = readAll(reader);
    ASSERT_EQ(frames.size(), 20u) << indexed;
    const auto& s = reader.stats();
    EXPECT_EQ(s.frameTopic, "/front_scan");
    EXPECT_EQ(s.late, 0u);
    std::size_t imu = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      const double t = 100.0 + 0.1 * static_cast<double>(i);  // the front scans' stamps
      EXPECT_NEAR(mrpt::Clock::toDouble(f.timestamp), t, 1e-6);
      const auto front = f.find<mrpt::obs::CObservation2DRangeScan>("front_scan");
      const auto rear = f.find<mrpt::obs::CObservation2DRangeScan>("rear_scan");
      ASSERT_TRUE(front && rear) << i;
      EXPECT_NEAR(front->sensorPose.x(), 0.3, 1e-12);  // from /tf_static
      EXPECT_NEAR(rear->sensorPose.x(), 0.0, 1e-12);   // no tf for "rear": the robot origin
      // Odometry sampled at the frame's stamp from odom -> base_link.
      ASSERT_TRUE(f.odometryAbsolute) << i;
      EXPECT_NEAR(f.odometryAbsolute->x(), 0.5 * (t - 100.0), 1e-9);
      if (i > 0) {
        ASSERT_TRUE(f.odometryIncrement);
        EXPECT_NEAR(f.odometryIncrement->mean.x(), 0.05, 1e-9);
      }
      EXPECT_TRUE(f.find<mrpt::obs::CObservationOdometry>("odom"));
      for (const auto& o : f.observations) imu += o->sensorLabel == "imu";
    }
    EXPECT_EQ(imu, 100u);  // every IMU message joined one frame
    EXPECT_EQ(s.missingTransforms.at("rear"), 20u);
    EXPECT_EQ(s.odometrySource, "tf odom -> base_link");
  }
}

TEST(RecordingReader, OdometryAndGroundTruthTopicsAndFrameRange) {
  auto rec = std::make_unique<MemoryRecording>(true);
  const auto laser = rec->connection("/scan", MessageType::LaserScan);
  const auto odom = rec->connection("/odom", MessageType::Odometry);
  const auto truth = rec->connection("/ground_truth", MessageType::Odometry);
  for (int k = 0; k < 30; ++k) {
    const double t = 10.0 + k;
    rec->add(odom, t,
             toOdometry({double(k), 0, 0, 0, 0, 0}, toMrptTime(at(t)), "odom", "base_link"));
    rec->add(truth, t,
             toOdometry({double(k), 1, 0, 0, 0, 0}, toMrptTime(at(t)), "map", "base_link"));
    rec->add(laser, t, scan(t + 0.5, "base_link"));
  }
  rec->seal();
  RecordingOptions o;
  o.frames.first = 5;
  o.frames.max = 10;
  RecordingReader reader(std::move(rec), o);
  EXPECT_EQ(reader.expectedFrames(), 10u);
  const auto frames = readAll(reader);
  ASSERT_EQ(frames.size(), 10u);
  EXPECT_EQ(reader.stats().odometrySource, "/odom");  // /ground_truth is the ground truth
  // Frame 5 of the recording is at 15.5 s: odometry and truth interpolated there.
  EXPECT_NEAR(frames[0].odometryAbsolute->x(), 5.5, 1e-9);
  EXPECT_NEAR(frames[0].groundTruth->y(), 1.0, 1e-9);
  EXPECT_NEAR(frames[0].groundTruth->x(), 5.5, 1e-9);
  EXPECT_FALSE(frames[0].odometryIncrement);  // the first frame produced has none
  EXPECT_NEAR(frames[1].odometryIncrement->mean.x(), 1.0, 1e-9);
  EXPECT_EQ(reader.stats().framesSkipped, 5u);
}

TEST(RecordingReader, ErrorsComeAfterTheFramesBeforeThem) {
  auto rec = twoLasers(true);
  rec->failAfter(200);  // about 40 % into the recording
  RecordingReader reader(std::move(rec), {});
  std::string error;
  const auto frames = readAll(reader, &error);
  EXPECT_GE(frames.size(), 6u);
  EXPECT_LT(frames.size(), 20u);
  EXPECT_NE(error.find("mem, record 200: the recording is damaged here"), std::string::npos)
      << error;
}

TEST(RecordingReader, WrongTypesEncodingsAndMissingPosesAreDataErrors) {
  {  // /tf carrying something else
    auto rec = std::make_unique<MemoryRecording>(true);
    const auto laser = rec->connection("/scan", MessageType::LaserScan);
    const auto tf = rec->connection("/tf", MessageType::Odometry);
    for (int k = 0; k < 5; ++k) rec->add(laser, 1.0 + k, scan(1.0 + k, "base_link"));
    rec->add(tf, 7.0, Odometry{});
    rec->seal();
    RecordingReader reader(std::move(rec), {});
    std::string error;
    const auto frames = readAll(reader, &error);
    EXPECT_EQ(frames.size(), 5u);
    EXPECT_NE(error.find("record 5: topic /tf (message 0 of the topic) is a nav_msgs/Odometry"),
              std::string::npos)
        << error;
  }
  {  // an encoding Strata does not decode, on a used topic
    auto rec = std::make_unique<MemoryRecording>(true);
    const auto laser = rec->connection("/scan", MessageType::LaserScan, false);
    rec->add(laser, 1.0, scan(1.0, "base_link"));
    rec->seal();
    RecordingReader reader(std::move(rec), {});
    std::string error;
    readAll(reader, &error);
    EXPECT_NE(error.find("encoding 'protobuf'"), std::string::npos) << error;
  }
  {  // a sensor frame tf does not know, with missing_sensor_pose = error
    RecordingOptions o;
    o.missingSensorPose = RecordingOptions::MissingPose::Error;
    RecordingReader reader(twoLasers(true), o);
    std::string error;
    const auto frames = readAll(reader, &error);
    EXPECT_TRUE(frames.empty());
    EXPECT_NE(error.find("no transform from base_link to rear"), std::string::npos) << error;
  }
  {  // a message that does not decode
    auto rec = std::make_unique<MemoryRecording>(true);
    const auto laser = rec->connection("/scan", MessageType::LaserScan);
    rec->add(laser, 1.0, scan(1.0, "base_link"));
    rec->add(laser, 2.0, Path{});  // the wrong bytes on a LaserScan connection
    rec->seal();
    RecordingReader reader(std::move(rec), {});
    std::string error;
    const auto frames = readAll(reader, &error);
    EXPECT_EQ(frames.size(), 1u);
    EXPECT_NE(error.find("topic /scan (message 1 of the topic) does not decode as "
                         "sensor_msgs/LaserScan"),
              std::string::npos)
        << error;
  }
}

TEST(RecordingReader, SeveralOdometryTopicsNeedAName) {
  auto rec = std::make_unique<MemoryRecording>(true);
  rec->connection("/wheel_odom", MessageType::Odometry);
  rec->connection("/visual_odom", MessageType::Odometry);
  rec->seal();
  EXPECT_THROW(RecordingReader(std::move(rec), {}), OptionError);
}

namespace {

/// One laser at 2 Hz on a mount from /tf_static, odometry at 20 Hz and ground truth at 10 Hz,
/// each recorded at its stamp (a live robot, whose topics are known before their messages); the
/// scans are recorded at message `scanAt[k]`.
std::unique_ptr<MemoryRecording> oneLaser(std::vector<std::size_t>& scanAt) {
  auto rec = std::make_unique<MemoryRecording>(true);
  const auto tfs = rec->connection("/tf_static", MessageType::TFMessage);
  const auto laser = rec->connection("/scan", MessageType::LaserScan);
  const auto odom = rec->connection("/odom", MessageType::Odometry);
  const auto truth = rec->connection("/ground_truth", MessageType::Odometry);
  std::size_t n = 0;
  rec->add(tfs, 10.0, transform(0, "base_link", "laser", {0.2, 0, 0.1, 0, 0, 0})), ++n;
  for (int k = 0; k <= 200; ++k) {
    const double t = 10.0 + 0.05 * k;
    const mrpt::poses::CPose3D p(0.1 * k, 0.01 * k, 0, 0.002 * k, 0, 0);
    if (k % 10 == 0) {  // the scan before the odometry of its stamp
      scanAt.push_back(n);
      rec->add(laser, t, scan(t, "laser")), ++n;
    }
    rec->add(odom, t, toOdometry(p, toMrptTime(at(t)), "odom", "base_link")), ++n;
    if (k % 2 == 0) rec->add(truth, t, toOdometry(p, toMrptTime(at(t)), "map", "base_link")), ++n;
  }
  rec->seal();
  return rec;
}

/// oneLaser's robot as a loaded machine may receive it live: the odometry topic's messages come
/// `lag` s of stamps behind the others (its connection lags), and stop at `odometryEnd` s.
std::unique_ptr<MemoryRecording> oneLaserLaggingOdometry(double lag, double odometryEnd = 1e9) {
  auto rec = std::make_unique<MemoryRecording>(true);
  const auto tfs = rec->connection("/tf_static", MessageType::TFMessage);
  const auto laser = rec->connection("/scan", MessageType::LaserScan);
  const auto odom = rec->connection("/odom", MessageType::Odometry);
  const auto truth = rec->connection("/ground_truth", MessageType::Odometry);
  rec->add(tfs, 10.0, transform(0, "base_link", "laser", {0.2, 0, 0.1, 0, 0, 0}));
  const auto pose = [](int k) {
    return mrpt::poses::CPose3D(0.1 * k, 0.01 * k, 0, 0.002 * k, 0, 0);
  };
  const int lagSteps = static_cast<int>(std::lround(lag / 0.05));
  for (int k = 0; k <= 200 + lagSteps; ++k) {
    const double t = 10.0 + 0.05 * k;
    if (k <= 200) {
      if (k % 10 == 0) rec->add(laser, t, scan(t, "laser"));
      if (k % 2 == 0)
        rec->add(truth, t, toOdometry(pose(k), toMrptTime(at(t)), "map", "base_link"));
    }
    const int late = k - lagSteps;
    const double stamp = 10.0 + 0.05 * late;
    if (late >= 0 && late <= 200 && stamp < odometryEnd)
      rec->add(odom, t, toOdometry(pose(late), toMrptTime(at(stamp)), "odom", "base_link"));
  }
  rec->seal();
  return rec;
}

}  // namespace

TEST(RecordingReader, SettledFramesComeAtOnceAndAreTheBatchFrames) {
  std::vector<std::size_t> scanAt, ignored;
  RecordingReader batch(oneLaser(ignored), {});
  const auto expected = readAll(batch);
  RecordingOptions live;
  live.settledFrames = true;
  auto rec = oneLaser(scanAt);
  const MemoryRecording* source = rec.get();
  RecordingReader reader(std::move(rec), live);
  std::vector<Frame> frames;
  Frame f;
  while (reader.next(f)) {
    // Frame k is complete once the odometry and truth of its stamp are read, long before the
    // next scan (the batch rule waits for it and half a second more).
    const std::size_t k = frames.size();
    if (k + 1 < scanAt.size()) {
      EXPECT_LE(source->read(), scanAt[k] + 3) << k;
    }
    frames.push_back(f), f = Frame();
  }
  ASSERT_EQ(frames.size(), 21u);
  ASSERT_EQ(expected.size(), frames.size());
  EXPECT_EQ(reader.stats().framesSettledEarly, 21u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].timestamp, expected[i].timestamp);
    ASSERT_TRUE(frames[i].odometryAbsolute && frames[i].groundTruth) << i;
    EXPECT_EQ(frames[i].odometryAbsolute->asTPose(), expected[i].odometryAbsolute->asTPose()) << i;
    EXPECT_EQ(frames[i].groundTruth->asTPose(), expected[i].groundTruth->asTPose()) << i;
    const auto a = frames[i].find<mrpt::obs::CObservation2DRangeScan>("scan");
    const auto b = expected[i].find<mrpt::obs::CObservation2DRangeScan>("scan");
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(a->sensorPose.x(), 0.2, 1e-12);
    EXPECT_EQ(a->sensorPose.asTPose(), b->sensorPose.asTPose());
  }
}

TEST(RecordingReader, SettledFramesWaitForTheNextFrameWhenOtherSensorsMayJoin) {
  RecordingOptions live;
  live.settledFrames = true;
  RecordingReader reader(twoLasers(false), live);
  const auto frames = readAll(reader);
  EXPECT_EQ(frames.size(), 20u);
  EXPECT_EQ(reader.stats().framesSettledEarly, 0u);
  EXPECT_EQ(reader.stats().late, 0u);
}

TEST(RecordingReader, SettledFramesWaitForALaggingSignalAndAreTheBatchFrames) {
  std::vector<std::size_t> ignored;
  RecordingReader batch(oneLaser(ignored), {});
  const auto expected = readAll(batch);
  // The batch rule alone builds each frame 0.75 s of stamps past it: 1.5 s of odometry lag would
  // leave every frame without its odometry.
  RecordingReader plain(oneLaserLaggingOdometry(1.5), {});
  const auto unsettled = readAll(plain);
  ASSERT_EQ(unsettled.size(), expected.size());
  EXPECT_FALSE(unsettled[5].odometryAbsolute);
  RecordingOptions live;
  live.settledFrames = true;
  RecordingReader reader(oneLaserLaggingOdometry(1.5), live);
  const auto frames = readAll(reader);
  ASSERT_EQ(frames.size(), expected.size());
  EXPECT_EQ(reader.stats().framesBeforeTheirSignals, 0u);
  EXPECT_EQ(reader.stats().extrapolated, batch.stats().extrapolated);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].timestamp, expected[i].timestamp);
    ASSERT_TRUE(frames[i].odometryAbsolute) << i;
    EXPECT_EQ(frames[i].odometryAbsolute->asTPose(), expected[i].odometryAbsolute->asTPose()) << i;
    ASSERT_TRUE(frames[i].groundTruth) << i;
  }
}

TEST(RecordingReader, SettledFramesDoNotWaitLongerThanTheSignalWaitForAStoppedSignal) {
  RecordingOptions live;
  live.settledFrames = true;
  live.signalWait = 2.0;
  // The odometry stops at 13 s of stamps; the scans (every 0.5 s) and the truth go on to 20 s.
  RecordingReader reader(oneLaserLaggingOdometry(0, 13.0), live);
  const auto frames = readAll(reader);
  ASSERT_EQ(frames.size(), 21u);
  EXPECT_TRUE(frames[6].odometryAbsolute);    // 13 s: held from 12.95 s (maxExtrapolation)
  EXPECT_FALSE(frames[10].odometryAbsolute);  // 15 s: nothing near enough
  // The frames of 13 .. 18 s wait 2 s of stamps for the odometry, then come without it; those
  // of 18.5 .. 20 s come at the recording's end. Had they waited for the odometry, all 15 would.
  EXPECT_EQ(reader.stats().framesBeforeTheirSignals, 11u);
}
