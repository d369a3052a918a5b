// Benchmark: icp_odometry's core against MRPT's own icp-slam on the same data, in one run.
//
// 1. Reads a CARMEN log with the project's reader (180° scans, odometry, exact timestamps).
// 2. Runs icp_odometry's core on the frames held in memory (per-scan time and trajectory).
// 3. Writes the same frames as an actions + sensory-frames rawlog and runs /usr/bin/icp-slam on it
//    headless with its shipped default config (icp-slam_demo_classic.ini; only the windows, the
//    3D-scene dumps and the paths are changed); reads its per-step times (log_times.txt, the time
//    of CMetricMapBuilderICP::processActionObservation) and its path (log_estimated_path.txt).
// 4. Also runs CMetricMapBuilderICP in-process with the same config and logging off, so the
//    per-scan figure of icp-slam's engine carries no console output.
// 5. Scores the three trajectories against the relations (Kümmerle et al. 2009) and prints them
//    side by side with ratios (anchor / ours: > 1 means icp_odometry is better or faster).
//
// Usage: bench_icp_odometry [--log FILE.clf[.bz2]] [--relations FILE] [--icp-slam PATH]
//                           [--config INI] [--work DIR] [--set key=value]...
#include "carmen_source/carmen_frames.h"
#include "icp_odometry/icp_odometry.h"
#include "icp_odometry/options.h"

#include <strata/errors.h>
#include <strata/evaluation.h>
#include <strata/testing.h>

#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/core/bits_math.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/slam/CMetricMapBuilderICP.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <time.h>

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using strata::StampedPose;

namespace {

struct InputFrame {
  double time = 0;
  mrpt::obs::CObservation2DRangeScan::Ptr scan;
  std::optional<mrpt::poses::CPose2D> increment;
  mrpt::obs::CActionCollection::Ptr actions;
};

struct Result {
  std::string name;
  bool ok = false;
  std::string note;
  std::vector<StampedPose> trajectory;
  std::vector<double> stepSeconds;  // per scan
  double wallSeconds = 0;           // whole run as measured here
  double cpuSeconds = 0;            // CPU time of the whole run (user + system)
  strata::RelationResult relations;
};

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// CPU time of this process so far (s).
double processCpu() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time of the terminated children so far (s).
double childrenCpu() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// The shipped icp-slam config with only the output and display keys changed.
std::string icpSlamConfig(const std::string& shipped, const std::string& rawlog,
                          const std::string& outDir) {
  std::ifstream in(shipped);
  if (!in) throw strata::Error("cannot read icp-slam config " + shipped);
  const std::map<std::string, std::string> overrides = {
      {"rawlog_file", rawlog},
      {"logOutput_dir", outDir},
      {"LOG_FREQUENCY", "1000000"},
      {"SAVE_3D_SCENE", "0"},
      {"SAVE_POSE_LOG", "0"},
      {"CAMERA_3DSCENE_FOLLOWS_ROBOT", "0"},
      {"SHOW_PROGRESS_3D_REAL_TIME", "0"},
      {"SHOW_LASER_SCANS_3D", "0"},
  };
  std::ostringstream out;
  std::string line, section;
  std::map<std::string, bool> done;
  auto flushMissing = [&]() {
    if (section != "MappingApplication") return;
    for (const auto& [k, v] : overrides)
      if (!done[k]) out << k << " = " << v << "\n";
    for (const auto& [k, v] : overrides) done[k] = true;
  };
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t");
    if (b != std::string::npos && line[b] == '[') {
      flushMissing();
      section = line.substr(b + 1, line.find(']') - b - 1);
    } else if (section == "MappingApplication" && b != std::string::npos) {
      const auto eq = line.find('=');
      if (eq != std::string::npos) {
        std::string key = line.substr(b, eq - b);
        key.erase(key.find_last_not_of(" \t") + 1);
        auto it = overrides.find(key);
        if (it != overrides.end()) {
          out << key << " = " << it->second << "\n";
          done[key] = true;
          continue;
        }
      }
    }
    out << line << "\n";
  }
  flushMissing();
  return out.str();
}

void writeRawlog(const std::string& path, const std::vector<InputFrame>& frames) {
  mrpt::io::CFileOutputStream file;
  if (!file.open(path)) throw strata::OutputError(path, "cannot write the rawlog");
  auto arch = mrpt::serialization::archiveFrom(file);
  for (const auto& f : frames) {
    mrpt::obs::CActionCollection actions;
    if (f.actions) actions = *f.actions;
    mrpt::obs::CSensoryFrame sf;
    sf.insert(f.scan);
    arch << actions << sf;
  }
}

void score(Result& r, const std::vector<strata::Relation>& relations) {
  r.relations = strata::relationError(r.trajectory, relations, 1e-3);
}

Result runOurs(const std::vector<InputFrame>& frames, const strata::icp_odometry::Options& o) {
  Result r;
  r.name = "icp_odometry";
  const auto t0 = Clock::now();
  const double c0 = processCpu();
  strata::icp_odometry::IcpOdometry odo(o);
  for (const auto& f : frames) {
    const auto s = odo.process(*f.scan, f.increment);
    r.trajectory.push_back({f.time, mrpt::poses::CPose3D(s.pose)});
    r.stepSeconds.push_back(s.seconds);
  }
  r.wallSeconds = seconds(t0, Clock::now());
  r.cpuSeconds = processCpu() - c0;
  const auto& st = odo.statistics();
  r.note = std::to_string(st.keyframes) + " keyframes, " + std::to_string(st.matches) +
           " ICP matches (" + std::to_string(st.stationarySkips) +
           " scans skipped standing still), " + std::to_string(st.failed()) + " failed, goodness " +
           std::to_string(st.meanGoodness()).substr(0, 5);
  r.ok = true;
  return r;
}

Result runIcpSlamApp(const std::string& exe, const std::string& work, const std::string& config,
                     const std::string& rawlog, const std::vector<InputFrame>& frames) {
  Result r;
  r.name = "icp-slam (app)";
  if (!fs::exists(exe)) {
    r.note = exe + " not found";
    return r;
  }
  const std::string outDir = work + "/icp-slam-out";
  const std::string ini = work + "/icp-slam.ini";
  std::ofstream(ini) << icpSlamConfig(config, rawlog, outDir);
  const std::string cmd = "cd '" + work + "' && '" + exe + "' '" + ini + "' '" + rawlog + "' > '" +
                          work + "/icp-slam.log' 2>&1 < /dev/null";
  const auto t0 = Clock::now();
  const double c0 = childrenCpu();
  const int rc = std::system(cmd.c_str());
  r.wallSeconds = seconds(t0, Clock::now());
  r.cpuSeconds = childrenCpu() - c0;
  if (rc != 0) {
    r.note = "icp-slam failed (exit " + std::to_string(rc) + "), see " + work + "/icp-slam.log";
    return r;
  }
  std::ifstream path(outDir + "/log_estimated_path.txt"), times(outDir + "/log_times.txt");
  if (!path || !times) {
    r.note = "icp-slam wrote no path/times in " + outDir;
    return r;
  }
  int step;
  double x, y, phi;
  while (path >> step >> x >> y >> phi) {
    if (step < 0 || static_cast<std::size_t>(step) >= frames.size()) break;
    r.trajectory.push_back(
        {frames[static_cast<std::size_t>(step)].time, mrpt::poses::CPose3D(x, y, 0, phi, 0, 0)});
  }
  double ms;
  int mapSize;
  while (times >> ms >> mapSize) r.stepSeconds.push_back(ms / 1e3);
  r.ok = r.trajectory.size() == frames.size();
  r.note = std::to_string(r.trajectory.size()) + " steps, map of " + std::to_string(mapSize) +
           " scans; per-scan time from its log_times.txt; ICP only after its "
           "localizationLin/AngDistance of odometry, dead reckoning in between; CPU time of "
           "the whole process (rawlog reading and console log included)";
  if (!r.ok) r.note += " (expected " + std::to_string(frames.size()) + " steps)";
  return r;
}

Result runMapBuilderInProcess(const std::string& config, const std::vector<InputFrame>& frames) {
  Result r;
  r.name = "CMetricMapBuilderICP";
  std::ifstream in(config);
  std::stringstream text;
  text << in.rdbuf();
  mrpt::config::CConfigFileMemory cfg(text.str());
  mrpt::slam::CMetricMapBuilderICP builder;
  builder.setMinLoggingLevel(mrpt::system::LVL_ERROR);
  builder.ICP_options.loadFromConfigFile(cfg, "MappingApplication");
  builder.ICP_params.loadFromConfigFile(cfg, "ICP");
  builder.initialize();
  builder.setMinLoggingLevel(mrpt::system::LVL_ERROR);
  const auto t0 = Clock::now();
  const double c0 = processCpu();
  for (const auto& f : frames) {
    mrpt::obs::CActionCollection actions;
    if (f.actions) actions = *f.actions;
    mrpt::obs::CSensoryFrame sf;
    sf.insert(f.scan);
    const auto s0 = Clock::now();
    builder.processActionObservation(actions, sf);
    r.stepSeconds.push_back(seconds(s0, Clock::now()));
    r.trajectory.push_back({f.time, builder.getCurrentPoseEstimation()->getMeanVal()});
  }
  r.wallSeconds = seconds(t0, Clock::now());
  r.cpuSeconds = processCpu() - c0;
  r.ok = true;
  r.note = "icp-slam's engine, same config, logging off";
  return r;
}

void printComparison(const std::vector<Result>& results) {
  const Result& ours = results.front();
  auto stats = [](const std::vector<double>& v) { return strata::errorStats(v); };
  struct Row {
    std::string label;
    std::function<double(const Result&)> value;
  };
  const std::vector<Row> rows = {
      {"trans. error mean [m]", [](const Result& r) { return r.relations.translation.mean; }},
      {"trans. error std [m]", [](const Result& r) { return r.relations.translation.stddev; }},
      {"trans. error rmse [m]", [](const Result& r) { return r.relations.translation.rmse; }},
      {"trans. error max [m]", [](const Result& r) { return r.relations.translation.max; }},
      {"rot. error mean [deg]",
       [](const Result& r) { return mrpt::RAD2DEG(r.relations.rotation.mean); }},
      {"rot. error std [deg]",
       [](const Result& r) { return mrpt::RAD2DEG(r.relations.rotation.stddev); }},
      {"per-scan time mean [ms]", [&](const Result& r) { return 1e3 * stats(r.stepSeconds).mean; }},
      {"per-scan time median [ms]",
       [&](const Result& r) { return 1e3 * stats(r.stepSeconds).median; }},
      {"per-scan time max [ms]", [&](const Result& r) { return 1e3 * stats(r.stepSeconds).max; }},
      {"wall time [s]", [](const Result& r) { return r.wallSeconds; }},
      {"CPU time [s]", [](const Result& r) { return r.cpuSeconds; }},
      {"CPU time per scan [ms]",
       [](const Result& r) {
         return r.trajectory.empty() ? 0.0 : 1e3 * r.cpuSeconds / double(r.trajectory.size());
       }},
  };
  std::printf("\n%-27s", "");
  for (const auto& r : results) std::printf(" %22s", r.name.c_str());
  for (std::size_t i = 1; i < results.size(); ++i)
    std::printf(" %14s", ("ratio " + std::to_string(i)).c_str());
  std::printf("\n");
  for (const auto& row : rows) {
    std::printf("%-27s", row.label.c_str());
    for (const auto& r : results) {
      if (r.ok)
        std::printf(" %22.4f", row.value(r));
      else
        std::printf(" %22s", "n/a");
    }
    for (std::size_t i = 1; i < results.size(); ++i) {
      const double a = results[i].ok ? row.value(results[i]) : 0, b = row.value(ours);
      if (results[i].ok && b > 0)
        std::printf(" %14.2f", a / b);
      else
        std::printf(" %14s", "n/a");
    }
    std::printf("\n");
  }
  std::printf("relations used             ");
  for (const auto& r : results) std::printf(" %22zu", r.relations.used);
  std::printf("\n\n");
  for (std::size_t i = 0; i < results.size(); ++i)
    std::printf("%s: %s\n", results[i].name.c_str(), results[i].note.c_str());
  for (std::size_t i = 1; i < results.size(); ++i)
    std::printf("ratio %zu = %s / %s (> 1: icp_odometry lower error or faster)\n", i,
                results[i].name.c_str(), ours.name.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string shared = BENCH_SHARED_DATASETS;
    std::string log = shared + "/radish/aces.clf.bz2",
                relationsFile = shared + "/radish/aces.relations";
    std::string exe = "/usr/bin/icp-slam";
    std::string config = "/usr/share/mrpt/config_files/icp-slam/icp-slam_demo_classic.ini";
    std::string work;
    std::map<std::string, std::string> overrides;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw strata::Error("missing value after " + a);
        return argv[++i];
      };
      if (a == "--log")
        log = value();
      else if (a == "--relations")
        relationsFile = value();
      else if (a == "--icp-slam")
        exe = value();
      else if (a == "--config")
        config = value();
      else if (a == "--work")
        work = value();
      else if (a == "--set") {
        const std::string kv = value();
        const auto eq = kv.find('=');
        if (eq == std::string::npos) throw strata::Error("--set expects key=value, got " + kv);
        overrides[kv.substr(0, eq)] = kv.substr(eq + 1);
      } else {
        std::cerr << "usage: " << argv[0]
                  << " [--log CLF] [--relations FILE] [--icp-slam PATH] [--config INI]"
                     " [--work DIR] [--set key=value]...\n";
        return 2;
      }
    }
    if (!fs::exists(log) || !fs::exists(relationsFile)) {
      std::cout << "bench_icp_odometry: " << log << " or " << relationsFile
                << " not found (../shared/datasets is optional); nothing to measure\n";
      return 0;
    }
    if (work.empty()) work = strata::testing::makeTempFolder("bench-icp-odometry");
    fs::create_directories(work);

    // 1. Frames, in memory.
    const auto tRead = Clock::now();
    strata::carmen_source::CarmenFrameOptions fo;
    fo.rearLasers = false;
    fo.odometryLabel.clear();  // the rawlog's actions carry the odometry
    strata::carmen_source::CarmenFrameReader reader(log, fo);
    std::vector<InputFrame> frames;
    strata::Frame f;
    while (reader.next(f)) {
      InputFrame in;
      in.time = reader.lastRecord().timestamp;
      in.scan = f.find<mrpt::obs::CObservation2DRangeScan>();
      if (!in.scan) continue;
      if (f.odometryIncrement) in.increment = mrpt::poses::CPose2D(f.odometryIncrement->mean);
      in.actions = f.actions;
      frames.push_back(std::move(in));
      f = strata::Frame{};
    }
    const double readSeconds = seconds(tRead, Clock::now());
    const auto relations = strata::loadRelations(relationsFile);
    std::printf("data: %s, %zu scans (%.0f° FOV), read in %.2f s; %zu relations\n", log.c_str(),
                frames.size(), frames.empty() ? 0.0 : mrpt::RAD2DEG(frames[0].scan->aperture),
                readSeconds, relations.size());

    std::vector<Result> results;
    // 2. Ours.
    results.push_back(runOurs(frames, strata::icp_odometry::defaultOptions(overrides)));
    // 3. icp-slam, headless, on a rawlog of the same frames.
    const std::string rawlog = work + "/input_180deg.rawlog";
    writeRawlog(rawlog, frames);
    results.push_back(runIcpSlamApp(exe, work, config, rawlog, frames));
    // 4. Its engine in-process.
    results.push_back(runMapBuilderInProcess(config, frames));
    for (auto& r : results)
      if (r.ok) score(r, relations);

    std::printf("icp-slam config: %s (display/output keys overridden; rawlog and outputs in %s)\n",
                config.c_str(), work.c_str());
    printComparison(results);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_icp_odometry: " << e.what() << "\n";
    return 1;
  }
}
