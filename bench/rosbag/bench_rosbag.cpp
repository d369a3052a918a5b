// rosbag_source against the anchor, MRPT's rosbag2rawlog (Debian's mrpt-apps 2.5.8, driven by a
// YAML file) followed by rawlog_source on the rawlog it writes, on the same ROS 1 bag: the
// simulated campus, its rotating laser as sensor_msgs/PointCloud2 with ring and time fields in
// the layout of Velodyne's driver (returns only, one row), written by `strata convert`.
// rosbag2rawlog cannot read organised clouds with NaN points (ros1bridge's fromROS asserts on
// the azimuth of a NaN point) and converts no sensor_msgs/LaserScan at all in 2.5.8.
//
// Two rawlogs for rawlog_source: rosbag2rawlog's (its own scans: 1 cm ranges in 360 azimuth
// bins, no tf) and the one `strata convert` writes from the bag (the observations rosbag_source
// gives, checked equal here), so that reading the bag directly is compared with reading the
// same observations from a rawlog. mcap_source reads the same recording as an MCAP file.
//
// Prints per round the wall and CPU time of each, the ratios, and how the observations
// compare: count, stamps, sensor poses, ranges (ours at 1 mm from the points, theirs at 1 cm
// in 360 azimuth bins).
//   bench_rosbag [--rounds N]
#include "mcap/mcap_source.h"
#include "rawlog_source/rawlog_reader.h"
#include "ros1/rosbag_source.h"

#include <strata/testing.h>

#include <mrpt/obs/CObservationRotatingScan.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using strata::Frame;

namespace {

struct Timing {
  double wall = 0, cpu = 0;
};

double cpuSeconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Runs a shell command; its wall time and the CPU time of the processes it started.
Timing runTimed(const std::string& command) {
  const double cpu0 = cpuSeconds(RUSAGE_CHILDREN);
  const auto t0 = std::chrono::steady_clock::now();
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "bench_rosbag: failed: %s\n", command.c_str());
    std::exit(1);
  }
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
          cpuSeconds(RUSAGE_CHILDREN) - cpu0};
}

/// Times `read`, which reads every frame in this process, and keeps its frames.
template <class Fn>
Timing timeHere(Fn&& read) {
  const double cpu0 = cpuSeconds(RUSAGE_SELF);
  const auto t0 = std::chrono::steady_clock::now();
  read();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
          cpuSeconds(RUSAGE_SELF) - cpu0};
}

std::vector<Frame> readRawlog(const std::string& path) {
  strata::rawlog_source::RawlogReader reader(path);
  std::vector<Frame> out;
  Frame f;
  while (reader.next(f)) out.push_back(f), f = Frame();
  return out;
}

// The source parameters of the rotating scans: 1 mm (the float the simulator wrote), 181 rings.
constexpr const char* kRangeResolution = "0.0010000000474974513";
constexpr const char* kRingCount = "181";

template <class Source>
std::vector<Frame> readRecording(const std::string& path) {
  strata::testing::Harness<Source> h(
      {{"file", path}, {"range_resolution", kRangeResolution}, {"ring_count", kRingCount}});
  std::vector<Frame> out;
  Frame f;
  while (h.plugin().next(f)) out.push_back(f), f = Frame();
  return out;
}

std::vector<Frame> readBag(const std::string& path) {
  return readRecording<strata::ros1::RosbagSource>(path);
}

mrpt::obs::CObservationRotatingScan::Ptr scanOf(const Frame& f) {
  return f.find<mrpt::obs::CObservationRotatingScan>("ROTATING_LASER");
}

/// How their scans (rosbag2rawlog) compare with ours.
void compare(const std::vector<Frame>& ours, const std::vector<Frame>& theirs) {
  std::printf("\nobservations: ours %zu, rosbag2rawlog's %zu\n", ours.size(), theirs.size());
  std::size_t sameStamp = 0, ourReturns = 0, theirReturns = 0, matched = 0, unmatched = 0;
  std::size_t withinQuantum = 0;  // within half their 1 cm unit (+ float rounding)
  double sumDiff = 0, maxDiff = 0;
  double ourZ = 0, theirZ = 0;
  int theirCols = 0, theirRows = 0;
  for (std::size_t i = 0; i < std::min(ours.size(), theirs.size()); ++i) {
    const auto a = scanOf(ours[i]), b = scanOf(theirs[i]);
    if (!a || !b) continue;
    sameStamp += a->timestamp == b->timestamp;
    ourZ = a->sensorPose.z(), theirZ = b->sensorPose.z();
    theirCols = b->rangeImage.cols(), theirRows = b->rangeImage.rows();
    const double step = a->columnCount > 1 ? a->azimuthSpan / (a->columnCount - 1) : 0;
    for (int r = 0; r < a->rangeImage.rows(); ++r)
      for (int c = 0; c < a->rangeImage.cols(); ++c) {
        const auto u = a->rangeImage(r, c);
        if (!u) continue;
        ++ourReturns;
        // ros1bridge's bin of this azimuth: lround((N - 1) (az + pi) / 2 pi), N = 360.
        const double az = a->startAzimuth + step * c;
        const long bin = std::lround((theirCols - 1) * (az + M_PI) / (2 * M_PI));
        if (r >= b->rangeImage.rows() || bin < 0 || bin >= theirCols) {
          ++unmatched;
          continue;
        }
        const auto v = b->rangeImage(r, static_cast<int>(bin));
        if (!v) {
          ++unmatched;
          continue;
        }
        const double d = std::abs(u * a->rangeResolution - v * b->rangeResolution);
        sumDiff += d, maxDiff = std::max(maxDiff, d), ++matched;
        withinQuantum += d <= 0.0051;
      }
    for (int r = 0; r < b->rangeImage.rows(); ++r)
      for (int c = 0; c < b->rangeImage.cols(); ++c) theirReturns += b->rangeImage(r, c) != 0;
  }
  std::printf("stamps equal: %zu of %zu\n", sameStamp, std::min(ours.size(), theirs.size()));
  std::printf(
      "range images: ours %d x %d at %.4f m (columns from the points' azimuths), "
      "theirs %d x %d at %.2f m (360 bins over (N-1)/2pi)\n",
      ours.empty() ? 0 : scanOf(ours[0])->rangeImage.rows(),
      ours.empty() ? 0 : scanOf(ours[0])->rangeImage.cols(),
      ours.empty() ? 0.0 : scanOf(ours[0])->rangeResolution, theirRows, theirCols,
      theirs.empty() ? 0.0 : scanOf(theirs[0])->rangeResolution);
  std::printf(
      "returns: ours %zu, theirs %zu (%.2f %% fewer: returns sharing a bin keep one)\n", ourReturns,
      theirReturns,
      100.0 * (1.0 - static_cast<double>(theirReturns) / std::max<std::size_t>(1, ourReturns)));
  std::printf(
      "our returns found in their bin: %zu, range |difference| mean %.4f m, max %.4f m, "
      "%.3f %% within 5.1 mm (their 1 cm unit; the rest: a bin holding the neighbouring "
      "column's return); not found: %zu\n",
      matched, matched ? sumDiff / matched : 0.0, maxDiff,
      100.0 * static_cast<double>(withinQuantum) / std::max<std::size_t>(1, matched), unmatched);
  std::printf(
      "sensor pose z: ours %.3f m (from tf_static), theirs %.3f m (rosbag2rawlog uses no "
      "tf for clouds)\n",
      ourZ, theirZ);
}

/// Whether `a` and `b` hold the same rotating scans (stamps, poses, range images, geometry).
bool sameScans(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto x = scanOf(a[i]), y = scanOf(b[i]);
    if (!x || !y || x->timestamp != y->timestamp || x->rangeImage != y->rangeImage ||
        x->startAzimuth != y->startAzimuth || x->azimuthSpan != y->azimuthSpan ||
        x->sweepDuration != y->sweepDuration || !(x->sensorPose == y->sensorPose))
      return false;
  }
  return true;
}

void printRow(const char* round, const char* what, const Timing& t) {
  std::printf("%-5s  %-44s  %8.3f  %8.3f\n", round, what, t.wall, t.cpu);
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 3;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--rounds") rounds = std::atoi(argv[i + 1]);
  const std::string rawlog = std::string(STRATA_BENCH_GENERATED) + "/campus_acquisition.rawlog.gz";
  if (!fs::exists(rawlog)) {
    std::fprintf(stderr, "bench_rosbag: no %s (datasets/worlds/generate_rawlogs.sh)\n",
                 rawlog.c_str());
    return 1;
  }
  const std::string dir = strata::testing::makeTempFolder("bench-rosbag");
  const std::string bag = dir + "/campus_returns.bag", mcap = dir + "/campus_mcap.mcap",
                    yml = dir + "/rosbag2rawlog.yml", converted = dir + "/converted.rawlog",
                    ourRawlog = dir + "/strata_convert.rawlog",
                    ourRawlogGz = dir + "/strata_convert_gz.rawlog.gz";
  const std::string writer =
      " --set writer.sweep_duration=4.8 --set writer.organised_clouds=false --quiet";
  runTimed(std::string(STRATA_CLI) + " convert " + rawlog + " -o " + bag + writer);
  runTimed(std::string(STRATA_CLI) + " convert " + rawlog + " -o " + mcap + writer +
           " --set writer.compression=none");
  // The observations rosbag_source gives, as a rawlog (the same source parameters).
  for (const std::string& out : {ourRawlog, ourRawlogGz})
    runTimed(std::string(STRATA_CLI) + " convert " + bag + " -o " + out +
             " --set source.range_resolution=" + kRangeResolution +
             " --set source.ring_count=" + kRingCount + " --quiet");
  std::ofstream(yml) << "sensors:\n  ROTATING_LASER:\n    type: CObservationRotatingScan\n"
                        "    topic: /ROTATING_LASER\n";
  const auto mb = [](const std::string& f) { return static_cast<double>(fs::file_size(f)) / 1e6; };
  std::printf(
      "bag: %s, %.1f MB, 63 PointCloud2 (x y z ring time; returns only, uncompressed "
      "chunks); the same as MCAP (uncompressed chunks) %.1f MB\n",
      bag.c_str(), mb(bag), mb(mcap));
  std::printf("strata convert's rawlog of the bag: %.1f MB, gzip-compressed %.1f MB\n\n",
              mb(ourRawlog), mb(ourRawlogGz));
  std::printf("%-5s  %-44s  %8s  %8s\n", "round", "", "wall s", "cpu s");
  std::vector<Frame> ours, theirs, oursFromRawlog, oursFromGz, oursFromMcap;
  for (int round = 1; round <= rounds; ++round) {
    const Timing anchor = runTimed(std::string(STRATA_ROSBAG2RAWLOG) + " -c " + yml + " -o " +
                                   converted + " -f map -w " + bag + " >/dev/null 2>&1");
    const Timing readConverted = timeHere([&] { theirs = readRawlog(converted); });
    const Timing readOurs = timeHere([&] { oursFromRawlog = readRawlog(ourRawlog); });
    const Timing readOursGz = timeHere([&] { oursFromGz = readRawlog(ourRawlogGz); });
    const Timing direct = timeHere([&] { ours = readBag(bag); });
    const Timing directMcap =
        timeHere([&] { oursFromMcap = readRecording<strata::mcap::McapSource>(mcap); });
    const std::string n = std::to_string(round);
    printRow(n.c_str(), "rosbag2rawlog (anchor)", anchor);
    printRow("", "rawlog_source on its rawlog", readConverted);
    printRow("", "rawlog_source on strata convert's rawlog", readOurs);
    printRow("", "rawlog_source on it gzip-compressed", readOursGz);
    printRow("", "rosbag_source on the bag (ours)", direct);
    printRow("", "mcap_source on the MCAP file (ours)", directMcap);
    std::printf(
        "%-5s  conversion / rosbag_source: wall %.2fx; conversion + read / rosbag_source: wall "
        "%.2fx\n",
        "", anchor.wall / direct.wall, (anchor.wall + readConverted.wall) / direct.wall);
    std::printf(
        "%-5s  rawlog_source on the same observations / ours: rosbag_source wall %.2fx cpu %.2fx, "
        "mcap_source wall %.2fx cpu %.2fx\n",
        "", readOurs.wall / direct.wall, readOurs.cpu / direct.cpu, readOurs.wall / directMcap.wall,
        readOurs.cpu / directMcap.cpu);
    std::printf(
        "%-5s  rawlog_source on the same observations gzip-compressed / ours: rosbag_source "
        "wall %.2fx cpu %.2fx\n",
        "", readOursGz.wall / direct.wall, readOursGz.cpu / direct.cpu);
    std::printf(
        "%-5s  rawlog_source on rosbag2rawlog's rawlog / ours: rosbag_source wall %.2fx cpu "
        "%.2fx, mcap_source wall %.2fx cpu %.2fx\n",
        "", readConverted.wall / direct.wall, readConverted.cpu / direct.cpu,
        readConverted.wall / directMcap.wall, readConverted.cpu / directMcap.cpu);
  }
  std::printf("\nrosbag2rawlog's rawlog: %.1f MB (gzip-compressed)\n", mb(converted));
  std::printf(
      "strata convert's rawlog holds the observations rosbag_source gives: %s; mcap_source "
      "gives them too: %s\n",
      sameScans(ours, oursFromRawlog) && sameScans(ours, oursFromGz) ? "yes" : "NO",
      sameScans(ours, oursFromMcap) ? "yes" : "NO");
  compare(ours, theirs);

  const std::string real =
      std::string(STRATA_SHARED_DATASETS) + "/rosbag/obstacle_detector_scans_demo.bag";
  if (fs::exists(real)) {
    std::ofstream(yml) << "sensors:\n  front_scan:\n    type: CObservation2DRangeScan\n"
                          "    topic: /front_scan\n";
    runTimed(std::string(STRATA_ROSBAG2RAWLOG) + " -c " + yml + " -o " + converted + " -f map -w " +
             real + " >/dev/null 2>&1");
    std::printf(
        "\nthe real two-laser bag: rosbag2rawlog writes %zu observations (it has no "
        "LaserScan conversion), rosbag_source %zu frames\n",
        readRawlog(converted).size(), [&] {
          strata::testing::Harness<strata::ros1::RosbagSource> h({{"file", real}});
          std::size_t n = 0;
          Frame f;
          while (h.plugin().next(f)) ++n, f = Frame();
          return n;
        }());
  }
  fs::remove_all(dir);
  return 0;
}
