#include "rawlog_source/rawlog_source_plugin.h"
#include "rawlog_source_test_util.h"

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/math/CMatrixD.h>
#include <mrpt/math/CMatrixF.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CObservationPointCloud.h>

#include <cstring>
#include <functional>

TEST_F(RawlogSourceTest, ObservationsOnlyGroupsByNearestTime) {
  using mrpt::serialization::CSerializable;
  // Odometry logged just before each scan (as carmen2rawlog writes), an IMU reading just after
  // it, ground truth once, and a comment.
  auto comment = mrpt::obs::CObservationComment::Create();
  comment->text = "test log";
  std::vector<CSerializable::Ptr> objs{comment};
  for (int k = 0; k < 5; ++k) {
    const double t = 100.0 + k;
    objs.push_back(makeOdometry("ODOMETRY", t - 0.01, 0.5 * k, 0.1 * k, 0.05 * k));
    objs.push_back(makeScan("LASER", t));
    auto imu = mrpt::obs::CObservationIMU::Create();
    imu->sensorLabel = "IMU";
    imu->timestamp = at(t + 0.02);
    objs.push_back(imu);
    if (k == 2) objs.push_back(makeTruth("GT", t + 0.03, 1.0, 2.0, 0.3));
  }
  writeRawlog(file("obs.rawlog"), objs);

  RawlogReader reader(file("obs.rawlog"));
  const auto frames = readAll(reader);
  EXPECT_EQ(reader.layout(), Layout::Observations);
  EXPECT_EQ(reader.frameLabel(), "LASER");
  EXPECT_EQ(reader.comment(), "test log");
  ASSERT_EQ(frames.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    const Frame& f = frames[k];
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(f.timestamp, at(100.0 + k));
    EXPECT_EQ(f.observations.size(), k == 2 ? 4u : 3u);  // odometry, scan, IMU (+ GT)
    ASSERT_TRUE(f.odometryAbsolute);
    EXPECT_NEAR(f.odometryAbsolute->x(), 0.5 * k, 1e-12);
    EXPECT_NEAR(f.odometryAbsolute->yaw(), 0.05 * k, 1e-12);
    ASSERT_EQ(f.odometryIncrement.has_value(), k > 0);
    if (k > 0) {
      const mrpt::poses::CPose2D a(0.5 * (k - 1), 0.1 * (k - 1), 0.05 * (k - 1)),
          b(0.5 * k, 0.1 * k, 0.05 * k);
      const mrpt::poses::CPose2D d = b - a;
      EXPECT_NEAR(f.odometryIncrement->mean.x(), d.x(), 1e-9);
      EXPECT_NEAR(f.odometryIncrement->mean.y(), d.y(), 1e-9);
      EXPECT_NEAR(f.odometryIncrement->mean.yaw(), d.phi(), 1e-9);
      EXPECT_GT(f.odometryIncrement->cov(0, 0), 0.0);
    }
    EXPECT_EQ(f.groundTruth.has_value(), k == 2);
    EXPECT_FALSE(f.actions);
  }
  EXPECT_NEAR(frames[2].groundTruth->x(), 1.0, 1e-12);
  EXPECT_EQ(reader.stats().framesWithIncrement, 4u);
  EXPECT_EQ(reader.stats().observationsByClass.at("mrpt::obs::CObservationIMU"), 5u);
}

TEST_F(RawlogSourceTest, ObservationsOnlyGroupingRules) {
  using mrpt::serialization::CSerializable;
  // Scan, then odometry 0.4 s later, next scan 1 s after the first: the odometry is nearer the
  // first scan in time but precedes the second in the file.
  std::vector<CSerializable::Ptr> objs;
  for (int k = 0; k < 3; ++k) {
    objs.push_back(makeScan("LASER", 10.0 + k));
    objs.push_back(makeOdometry("ODO", 10.4 + k, k, 0, 0));
  }
  writeRawlog(file("g.rawlog"), objs);
  auto framesWith = [&](Grouping g) {
    RawlogReaderOptions o;
    o.grouping = g;
    RawlogReader r(file("g.rawlog"), o);
    return readAll(r);
  };
  const auto byTime = framesWith(Grouping::Time);
  ASSERT_EQ(byTime.size(), 3u);
  for (const auto& f : byTime) EXPECT_EQ(f.observations.size(), 2u);
  EXPECT_NEAR(byTime[1].odometryAbsolute->x(), 1.0, 1e-12);

  const auto following = framesWith(Grouping::Following);
  ASSERT_EQ(following.size(), 3u);
  EXPECT_NEAR(following[1].odometryAbsolute->x(), 1.0, 1e-12);

  const auto preceding = framesWith(Grouping::Preceding);
  ASSERT_EQ(preceding.size(), 3u);
  EXPECT_FALSE(preceding[0].odometryAbsolute);                  // no odometry before scan 0
  EXPECT_NEAR(preceding[1].odometryAbsolute->x(), 0.0, 1e-12);  // odometry 0 precedes scan 1
  EXPECT_EQ(preceding[2].observations.size(), 3u);              // the last frame takes the rest
}

// Timestamps near the ends of MRPT's 64-bit tick range (a corrupt record's): their difference
// overflowed int64 while grouping by time (undefined behaviour, a fuzz finding).
TEST_F(RawlogSourceTest, ExtremeTimestampsGroupWithoutOverflow) {
  using mrpt::serialization::CSerializable;
  auto farPast = makeScan("LASER", 0.0);
  farPast->timestamp = mrpt::Clock::time_point(mrpt::Clock::duration(-9187201950435737472));
  std::vector<CSerializable::Ptr> objs{farPast, makeOdometry("ODO", 2.0, 0, 0, 0),
                                       makeScan("LASER", 2.1)};
  writeRawlog(file("extreme.rawlog"), objs);
  RawlogReader r(file("extreme.rawlog"));
  const auto frames = readAll(r);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_FALSE(frames[0].odometryAbsolute);  // the odometry is nearest the second scan
  EXPECT_TRUE(frames[1].odometryAbsolute);
}

TEST_F(RawlogSourceTest, LabelFilterKeepsOdometry) {
  using mrpt::serialization::CSerializable;
  std::vector<CSerializable::Ptr> objs;
  for (int k = 0; k < 4; ++k) {
    objs.push_back(makeOdometry("ODOMETRY", 1.0 + k, 0.2 * k, 0, 0));
    objs.push_back(makeScan("FRONT", 1.0 + k));
    objs.push_back(makeScan("REAR", 1.0 + k + 0.001));
  }
  writeRawlog(file("f.rawlog"), objs);
  RawlogReaderOptions o;
  o.labels = {"REAR"};
  o.frameLabel = "REAR";
  RawlogReader r(file("f.rawlog"), o);
  const auto frames = readAll(r);
  ASSERT_EQ(frames.size(), 4u);
  for (const auto& f : frames) {
    ASSERT_EQ(f.observations.size(), 1u);
    EXPECT_EQ(f.observations.getObservationByIndex(0)->sensorLabel, "REAR");
    EXPECT_TRUE(f.odometryAbsolute);
  }
  EXPECT_TRUE(frames[3].odometryIncrement);
  EXPECT_NEAR(frames[3].odometryIncrement->mean.x(), 0.2, 1e-9);
  EXPECT_EQ(r.stats().observationsFiltered, 8u);
}

TEST_F(RawlogSourceTest, GzipAndPlainGiveTheSameFrames) {
  using mrpt::serialization::CSerializable;
  std::vector<CSerializable::Ptr> objs;
  for (int k = 0; k < 30; ++k) {
    if (k > 0) objs.push_back(strata::test::makeMove(5.0 + k, 0.1, 0.0, 0.01));
    auto sf = mrpt::obs::CSensoryFrame::Create();
    sf->insert(makeScan("LASER", 5.0 + k));
    objs.push_back(sf);
  }
  writeRawlog(file("a.rawlog"), objs, false);
  writeRawlog(file("a.rawlog.gz"), objs, true);
  ASSERT_LT(fs::file_size(file("a.rawlog.gz")), fs::file_size(file("a.rawlog")));
  RawlogReader plain(file("a.rawlog")), gz(file("a.rawlog.gz"));
  EXPECT_EQ(plain.compression(), Compression::None);
  EXPECT_EQ(gz.compression(), Compression::Gzip);
  Frame a, b;
  std::size_t n = 0;
  double lastProgress = 0;
  while (plain.next(a)) {
    ASSERT_TRUE(gz.next(b));
    EXPECT_EQ(a.timestamp, b.timestamp);
    EXPECT_EQ(a.odometryIncrement.has_value(), b.odometryIncrement.has_value());
    EXPECT_GE(gz.progress(), lastProgress);
    lastProgress = gz.progress();
    ++n;
  }
  EXPECT_FALSE(gz.next(b));
  EXPECT_EQ(n, 30u);
  EXPECT_DOUBLE_EQ(gz.progress(), 1.0);
  EXPECT_EQ(plain.stats().framesWithIncrement, 29u);
}

TEST_F(RawlogSourceTest, BadRangesAreInvalidatedOrRejected) {
  using mrpt::serialization::CSerializable;
  auto bad = makeScan("LASER", 2.0, 10);
  bad->setScanRange(1, std::numeric_limits<float>::quiet_NaN());
  bad->setScanRange(4, std::numeric_limits<float>::infinity());
  bad->setScanRange(7, -1.0f);
  std::vector<CSerializable::Ptr> objs{makeScan("LASER", 1.0, 10), bad, makeScan("LASER", 3.0, 10)};
  writeRawlog(file("nan.rawlog"), objs);

  RawlogReader r(file("nan.rawlog"));
  const auto frames = readAll(r);
  ASSERT_EQ(frames.size(), 3u);
  auto scan = frames[1].find<mrpt::obs::CObservation2DRangeScan>();
  ASSERT_TRUE(scan);
  std::size_t invalid = 0;
  for (std::size_t i = 0; i < scan->getScanSize(); ++i) {
    EXPECT_TRUE(std::isfinite(scan->getScanRange(i)));
    EXPECT_GE(scan->getScanRange(i), 0.0f);
    if (!scan->getScanRangeValidity(i)) ++invalid;
  }
  EXPECT_EQ(invalid, 3u);
  EXPECT_FALSE(scan->getScanRangeValidity(1));
  EXPECT_FALSE(scan->getScanRangeValidity(4));
  EXPECT_FALSE(scan->getScanRangeValidity(7));
  EXPECT_EQ(r.stats().invalidatedRanges, 3u);
  EXPECT_EQ(r.stats().scansWithBadRanges, 1u);

  RawlogReaderOptions o;
  o.badRanges = BadRangePolicy::Reject;
  RawlogReader strict(file("nan.rawlog"), o);
  Frame f;
  ASSERT_TRUE(strict.next(f));
  try {
    strict.next(f);
    FAIL() << "bad_ranges = reject must raise a DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.record(), 1u);
    EXPECT_NE(std::string(e.what()).find("ray 1"), std::string::npos) << e.what();
  }
}

TEST_F(RawlogSourceTest, UnknownTopLevelClassNamesTheRecord) {
  using mrpt::serialization::CSerializable;
  std::vector<CSerializable::Ptr> objs;
  for (int k = 0; k < 4; ++k) {
    auto sf = mrpt::obs::CSensoryFrame::Create();
    sf->insert(makeScan("LASER", 1.0 + k));
    objs.push_back(sf);
  }
  writeRawlog(file("ok.rawlog"), objs);
  std::string bytes = strata::test::readBytes(file("ok.rawlog"));
  // Rename the third top-level object's class (same length, so the rest stays aligned).
  const std::string name = "mrpt::obs::CSensoryFrame";
  std::size_t pos = 0;
  for (int k = 0; k < 3; ++k) pos = bytes.find(name, k == 0 ? 0 : pos + 1);
  ASSERT_NE(pos, std::string::npos);
  bytes.replace(pos, name.size(), "mrpt::obs::CSensoryFrXme");
  strata::test::writeBytes(file("unknown.rawlog"), bytes);

  RawlogReader r(file("unknown.rawlog"));
  Frame f;
  std::size_t frames = 0;
  try {
    while (r.next(f)) ++frames;
    FAIL() << "an unknown class must raise a DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.record(), 2u);
    const std::string what = e.what();
    EXPECT_NE(what.find("mrpt::obs::CSensoryFrXme"), std::string::npos) << what;
    EXPECT_NE(what.find("unknown class"), std::string::npos) << what;
    EXPECT_NE(what.find(file("unknown.rawlog")), std::string::npos) << what;
  }
  EXPECT_EQ(frames, 2u);
}

TEST_F(RawlogSourceTest, UnknownNestedClassNamesTheRecord) {
  using mrpt::serialization::CSerializable;
  std::vector<CSerializable::Ptr> objs;
  for (int k = 0; k < 3; ++k) {
    auto sf = mrpt::obs::CSensoryFrame::Create();
    sf->insert(makeScan("LASER", 1.0 + k));
    objs.push_back(sf);
  }
  writeRawlog(file("ok.rawlog"), objs);
  std::string bytes = strata::test::readBytes(file("ok.rawlog"));
  const std::string name = "CObservation2DRangeScan";
  std::size_t pos = bytes.find(name);
  pos = bytes.find(name, pos + 1);  // the scan inside the second sensory frame
  ASSERT_NE(pos, std::string::npos);
  bytes.replace(pos, name.size(), "CObservation2DRangeScXn");
  strata::test::writeBytes(file("nested.rawlog"), bytes);

  RawlogReader r(file("nested.rawlog"));
  Frame f;
  ASSERT_TRUE(r.next(f));
  try {
    r.next(f);
    FAIL() << "an unknown nested class must raise a DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.record(), 1u);
    EXPECT_NE(std::string(e.what()).find("CObservation2DRangeScXn"), std::string::npos) << e.what();
  }
}

TEST_F(RawlogSourceTest, CorruptObjectIsADataError) {
  using mrpt::serialization::CSerializable;
  std::vector<CSerializable::Ptr> objs;
  for (int k = 0; k < 3; ++k) objs.push_back(makeScan("LASER", 1.0 + k, 50));
  writeRawlog(file("ok.rawlog"), objs);
  std::string bytes = strata::test::readBytes(file("ok.rawlog"));
  // Each object ends with the end flag 0x88 followed by the next object's header: break the
  // first object's end flag.
  const std::string name = "mrpt::obs::CObservation2DRangeScan";
  const std::size_t first = bytes.find(name);
  const std::size_t nextHeader = bytes.find(name, first + 1) - 1;  // length byte of object 1
  ASSERT_EQ(static_cast<unsigned char>(bytes[nextHeader - 1]), 0x88u);
  bytes[nextHeader - 1] = 0x11;
  strata::test::writeBytes(file("corrupt.rawlog"), bytes);
  RawlogReader r(file("corrupt.rawlog"));
  Frame f;
  try {
    while (r.next(f)) {
    }
    FAIL() << "a corrupt object must raise a DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.record(), 0u);
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
}

// MRPT resizes a 2D scan's arrays (aligned vectors, whose allocator returns null instead of
// throwing) to its ray count before it reads the rays: a corrupt count crashed inside MRPT or
// zero-filled GBs. The count and the label length are checked first (object_checks.h).
class RangeScanSizeFields : public RawlogSourceTest {
 protected:
  /// A rawlog of a 20-ray scan, then a sensory frame with a 4711-ray scan (labelled, with
  /// intensities), whose bytes `patch` may change; returns the file.
  std::string write(const std::function<void(std::string&, std::size_t)>& patch) {
    auto scan = makeScan("LASER_WITH_A_LABEL", 2.0, 4711);
    scan->setScanHasIntensity(true);
    for (std::size_t i = 0; i < 4711; ++i) scan->setScanIntensity(i, static_cast<int>(i % 100));
    auto sf = mrpt::obs::CSensoryFrame::Create();
    sf->insert(scan);
    writeRawlog(file("ok.rawlog"), {makeScan("LASER", 1.0, 20), sf});
    std::string bytes = strata::test::readBytes(file("ok.rawlog"));
    const std::string count("\x67\x12\x00\x00", 4);  // 4711, little-endian
    const std::size_t at = bytes.find(count);
    EXPECT_NE(at, std::string::npos);
    EXPECT_EQ(bytes.find(count, at + 1), std::string::npos);
    patch(bytes, at);
    strata::test::writeBytes(file("scan.rawlog"), bytes);
    return file("scan.rawlog");
  }
  /// The DataError reading `path` raises after the first frame.
  std::string errorOf(const std::string& path) {
    RawlogReader r(path);
    Frame f;
    EXPECT_TRUE(r.next(f));
    try {
      while (r.next(f)) {
      }
    } catch (const DataError& e) {
      EXPECT_EQ(e.record(), 1u);
      return e.what();
    }
    ADD_FAILURE() << "no DataError";
    return {};
  }
};

TEST_F(RangeScanSizeFields, IntactScansPass) {
  RawlogReader r(write([](std::string&, std::size_t) {}));
  const auto frames = readAll(r);
  ASSERT_EQ(frames.size(), 2u);
  auto scan = frames[1].observations.getObservationByClass<mrpt::obs::CObservation2DRangeScan>();
  ASSERT_TRUE(scan);
  EXPECT_EQ(scan->getScanSize(), 4711u);
  EXPECT_EQ(scan->getScanIntensity(4710), 10);
}

TEST_F(RangeScanSizeFields, RayCountBeyondTheLimitIsADataError) {
  const std::string what = errorOf(write([](std::string& b, std::size_t at) {
    b.replace(at, 4, std::string("\x00\x00\x00\xF0", 4));  // 4026531840 rays
  }));
  EXPECT_NE(what.find("CObservation2DRangeScan at byte"), std::string::npos) << what;
  EXPECT_NE(what.find("declares 4026531840 rays (18 GiB), more than the 64 MiB a record may take"),
            std::string::npos)
      << what;
}

TEST_F(RangeScanSizeFields, RayCountBeyondTheDataIsADataError) {
  const std::string what = errorOf(write([](std::string& b, std::size_t at) {
    b.replace(at, 4, std::string("\xA0\x86\x01\x00", 4));  // 100000 rays
  }));
  EXPECT_NE(what.find("declares 100000 rays, but the file ends"), std::string::npos) << what;
}

TEST_F(RangeScanSizeFields, LabelLengthBeyondTheDataIsADataError) {
  const std::string what = errorOf(write([](std::string& b, std::size_t) {
    const std::size_t label = b.find("LASER_WITH_A_LABEL");
    ASSERT_NE(label, std::string::npos);
    b.replace(label - 4, 4, std::string("\xFF\xFF\xFF\x7F", 4));
  }));
  EXPECT_NE(what.find("declares a 2147483647-byte sensor label"), std::string::npos) << what;
}

// A comment's text and an odometry reading's label, whose lengths MRPT zero-fills a string to
// before it reads it, are checked the same way.
TEST_F(RawlogSourceTest, StringLengthsBeyondTheDataAreDataErrors) {
  auto comment = mrpt::obs::CObservationComment::Create();
  comment->text = "a comment of the log";
  writeRawlog(file("ok.rawlog"),
              {comment, makeOdometry("ODOMETRY_LABEL", 1.0, 0, 0, 0), makeScan("LASER", 1.0)});
  const std::string bytes = strata::test::readBytes(file("ok.rawlog"));
  const std::string gib("\x00\x00\x00\x40", 4);  // a length of 1 GiB
  auto [what, record] = dataErrorOfPatched(bytes, bytes.find("a comment of the log") - 4, gib);
  EXPECT_EQ(record, 0u);
  EXPECT_NE(what.find("CObservationComment at byte 0 declares a 1073741824-byte text (1 GiB)"),
            std::string::npos)
      << what;
  std::tie(what, record) = dataErrorOfPatched(bytes, bytes.find("ODOMETRY_LABEL") - 4, gib);
  EXPECT_EQ(record, 1u);
  EXPECT_NE(what.find("declares a 1073741824-byte sensor label"), std::string::npos) << what;
}

// A corrupt estimation method made MRPT read the odometry as the pose PDF, which it then
// dereferenced: a null pointer, a crash inside MRPT (a fuzz finding). A motion model or a
// particle count out of range made it draw billions of particles. All are DataErrors.
TEST_F(RawlogSourceTest, RobotMovementFieldsMrptTrustsAreChecked) {
  auto sf = mrpt::obs::CSensoryFrame::Create();
  sf->insert(makeScan("LASER", 1.0));
  writeRawlog(file("ok.rawlog"), {sf, strata::test::makeMove(1.9, 0.1, 0, 0), sf});
  const std::string bytes = strata::test::readBytes(file("ok.rawlog"));
  const std::string name = "mrpt::obs::CActionRobotMovement2D";
  const std::size_t version = bytes.find(name) + name.size();
  ASSERT_EQ(bytes[version], 7);  // method at +1, the odometry CPose2D object at +5
  const std::size_t pose = version + 5, model = pose + 1 + 20 + 1 + 24 + 1;
  ASSERT_EQ(bytes.compare(pose + 1, 20, "mrpt::poses::CPose2D"), 0);
  auto errorOf = [&](std::size_t at, const std::string& value) {
    const auto [what, record] = dataErrorOfPatched(bytes, at, value);
    EXPECT_EQ(record, 1u);
    return what;
  };
  const std::string le10("\x0a\x00\x00\x00", 4), le1("\x01\x00\x00\x00", 4);
  std::string what = errorOf(version + 1, le10);
  EXPECT_NE(what.find("has estimation method 10 (expected 0"), std::string::npos) << what;
  what = errorOf(version + 1, le1);
  EXPECT_NE(what.find("the pose change is a 'mrpt::poses::CPose2D' object, not a pose PDF"),
            std::string::npos)
      << what;
  what = errorOf(model, std::string("\x05\x00\x00\x00", 4));
  EXPECT_NE(what.find("has motion model 5"), std::string::npos) << what;
  what = errorOf(model, le1 + std::string(24, '\0') + std::string("\x00\x00\x00\xF0", 4));
  EXPECT_NE(what.find("a motion model of 4026531840 particles"), std::string::npos) << what;
}

// A 3D scan's point count, range image and layer sizes, a points map's count: MRPT resizes
// aligned arrays to them (a null pointer on failure: fuzz_rawlog crashed inside MRPT on a range
// image of 65535 x 1e9 pixels). Checked as the 2D scan's.
TEST_F(RawlogSourceTest, RangeScan3DAndPointsMapSizesAreChecked) {
  auto scan = strata::test::makeRangeScan3D("SCAN3D", 1.0, 7, 11, 13);
  auto cloud = strata::test::makePointCloud("CLOUD", 17);
  writeRawlog(file("ok.rawlog"), {scan, cloud});
  const std::string bytes = strata::test::readBytes(file("ok.rawlog"));
  {
    RawlogReader r(file("ok.rawlog"));
    EXPECT_EQ(readAll(r).size(), 1u);  // intact: no error
  }
  auto u32At = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  // Version byte at 35; maxRange, the CPose3D (v3: 119 bytes), hasPoints3D, then N at 160.
  const std::size_t points3D = 160, rows = points3D + 4 + 16 * 13 + 1 + 4;
  ASSERT_EQ(u32At(points3D), 13u);
  ASSERT_EQ(u32At(rows), 7u);
  ASSERT_EQ(u32At(rows + 4), 11u);
  const std::size_t layer = bytes.find("sigma") + 5, map = bytes.find("CSimplePointsMap") + 17;
  ASSERT_EQ(u32At(layer), 11u);  // cols, then rows (as MRPT writes layers)
  ASSERT_EQ(u32At(map), 17u);
  auto errorOf = [&](std::size_t at) {
    return dataErrorOfPatched(bytes, at, std::string("\x00\x00\x00\x40", 4)).first;  // 2^30
  };
  std::string what = errorOf(points3D);
  EXPECT_NE(what.find("declares 1073741824 points (16 GiB)"), std::string::npos) << what;
  what = errorOf(rows);
  EXPECT_NE(what.find("declares a 1073741824 x 11 range image"), std::string::npos) << what;
  what = errorOf(layer);
  EXPECT_NE(what.find("declares a 1073741824 x 7 range image layer"), std::string::npos) << what;
  what = errorOf(map);
  EXPECT_NE(what.find("CSimplePointsMap at byte"), std::string::npos) << what;
  EXPECT_NE(what.find("declares 1073741824 points (12 GiB)"), std::string::npos) << what;
}

// A sensory frame's or an action collection's count: MRPT grows a deque to it (GBs in small
// blocks: a timeout of fuzz_rawlog) before it reads the objects.
TEST_F(RawlogSourceTest, CollectionCountsAreChecked) {
  auto sf = mrpt::obs::CSensoryFrame::Create();
  sf->insert(makeScan("LASER", 1.0));
  writeRawlog(file("ok.rawlog"), {strata::test::makeMove(0.9, 0.1, 0, 0), sf});
  const std::string bytes = strata::test::readBytes(file("ok.rawlog"));
  for (const std::string name : {"CActionCollection", "CSensoryFrame"}) {
    const std::size_t count = bytes.find(name) + name.size() + 1;  // after the version byte
    ASSERT_EQ(bytes[count], 1);
    const std::string what =
        dataErrorOfPatched(bytes, count, std::string("\x00\x00\x00\x40", 4)).first;
    EXPECT_NE(what.find("declares 1073741824 "), std::string::npos) << what;
  }
}

TEST_F(RawlogSourceTest, MatrixSizesAreChecked) {
  auto f = std::make_shared<mrpt::math::CMatrixF>(3, 5);
  auto d = std::make_shared<mrpt::math::CMatrixD>(2, 9);
  writeRawlog(file("ok.rawlog"), {f, d, makeScan("LASER", 1.0)});
  {
    RawlogReader r(file("ok.rawlog"));
    EXPECT_EQ(readAll(r).size(), 1u);  // the matrices are no rawlog entries: skipped
    EXPECT_EQ(r.stats().otherObjects, 2u);
    const std::string b = strata::test::readBytes(file("ok.rawlog"));
    const std::size_t fAt = b.find("CMatrixF") + 8;                            // the version byte
    EXPECT_EQ(static_cast<unsigned char>(b[fAt + 1 + 8 + 3 * 5 * 4]), 0x88u);  // floats, end
  }
  const std::string bytes = strata::test::readBytes(file("ok.rawlog"));
  const std::size_t cols = bytes.find("CMatrixD") + 8 + 1 + 4;  // version, rows, then cols
  ASSERT_EQ(bytes[cols], 9);
  const auto [what, record] = dataErrorOfPatched(bytes, cols, std::string("\x00\x00\x00\x40", 4));
  EXPECT_EQ(record, 1u);
  EXPECT_NE(what.find("declares a 2 x 1073741824 matrix"), std::string::npos) << what;
}

TEST_F(RawlogSourceTest, ObservationsWithoutTriggerAreADataError) {
  using mrpt::serialization::CSerializable;
  std::vector<CSerializable::Ptr> objs{makeOdometry("ODO", 1, 0, 0, 0),
                                       makeOdometry("ODO", 2, 1, 0, 0)};
  writeRawlog(file("odo.rawlog"), objs);
  {
    RawlogReader r(file("odo.rawlog"));
    Frame f;
    EXPECT_THROW(r.next(f), DataError);
  }
  RawlogReaderOptions o;
  o.frameLabel = "ODO";
  RawlogReader r(file("odo.rawlog"), o);
  const auto frames = readAll(r);
  ASSERT_EQ(frames.size(), 2u);
  ASSERT_TRUE(frames[1].odometryIncrement);
  EXPECT_NEAR(frames[1].odometryIncrement->mean.x(), 1.0, 1e-12);
}

TEST(RawlogSourceOdometry, GaussianIncrementIsMrptsDefaultModel) {
  for (const auto& d : {mrpt::poses::CPose2D(0.3, 0.02, 0.1), mrpt::poses::CPose2D(0, 0, -1.2),
                        mrpt::poses::CPose2D(-0.5, 0.4, 2.9), mrpt::poses::CPose2D(0, 0, 0)}) {
    mrpt::obs::CActionRobotMovement2D m;
    m.computeFromOdometry(d, mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());
    mrpt::poses::CPose3DPDFGaussian expected;
    expected.copyFrom(*m.poseChange);
    const auto got = gaussianOdometryIncrement(d);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(got.mean[i], expected.mean[i], 1e-12);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) EXPECT_NEAR(got.cov(r, c), expected.cov(r, c), 1e-15);
  }
}
