// Read throughput and peak memory of rawlog_source's streaming reader against the anchor,
// mrpt::obs::CRawlog::loadFromRawLogFile, on the same files, measured in one run.
//
// Each measurement runs in its own forked child (so neither reader inherits the other's heap),
// after a warm-up read that puts the file in the page cache. A child resets its peak-RSS counter
// (/proc/self/clear_refs), reads the whole file as many times as needed to take at least
// 0.3 s, and reports the best time per pass and the growth of VmHWM over its starting VmRSS.
// Three children per reader, alternating; the table shows the median time and the largest
// memory growth.
//
//   bench_rawlog_read [rawlog files...]   (default: the SENA rawlog of mrpt-common, and
//                                          ../shared/datasets/radish/{intel,fr079,aces}.rawlog)
//   bench_rawlog_read --only anchor|ours FILE [passes]   in-process passes, for profilers

#include "rawlog_source/rawlog_reader.h"

#include <mrpt/obs/CRawlog.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

struct Measure {
  double seconds = 0;       // best wall time for one full read
  double cpuSeconds = 0;    // best CPU time (user + system) for one full read
  double rssGrowthKb = 0;   // VmHWM - VmRSS at start
  double objects = 0;       // objects (anchor) or frames (ours) per pass
  double observations = 0;  // observations per pass
  double bytes = 0;         // decompressed bytes per pass (ours only)
  bool ok = false;
};

long statusKb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n + 1);
  return -1;
}

void resetPeak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
}

using Clock = std::chrono::steady_clock;

double cpuNow() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

Measure anchorPass(const std::string& path) {
  Measure m;
  mrpt::obs::CRawlog raw;
  if (!raw.loadFromRawLogFile(path)) return m;
  m.objects = static_cast<double>(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw.getType(i) == mrpt::obs::CRawlog::etSensoryFrame)
      m.observations += static_cast<double>(raw.getAsObservations(i)->size());
    else if (raw.getType(i) == mrpt::obs::CRawlog::etObservation)
      m.observations += 1;
  }
  m.ok = true;
  return m;
}

Measure oursPass(const std::string& path) {
  Measure m;
  strata::rawlog_source::RawlogReader reader(path);
  strata::Frame f;
  while (reader.next(f)) {
    m.objects += 1;
    m.observations += static_cast<double>(f.observations.size());
  }
  m.ok = true;
  return m;
}

/// Run `pass` repeatedly in a forked child; the child writes its Measure into a pipe.
template <class Pass>
Measure inChild(const std::string& path, Pass pass) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    resetPeak();
    const long rss0 = statusKb("VmRSS:");
    Measure best;
    best.seconds = best.cpuSeconds = 1e30;
    double total = 0;
    int passes = 0;
    while (passes < 3 || (total < 0.3 && passes < 200)) {
      const auto t0 = Clock::now();
      const double c0 = cpuNow();
      Measure m;
      try {
        m = pass(path);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
        m.ok = false;
      }
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      const double c = cpuNow() - c0;
      if (!m.ok) break;
      total += s;
      ++passes;
      m.seconds = std::min(best.seconds, s);
      m.cpuSeconds = std::min(best.cpuSeconds, c);
      best = m;
    }
    best.rssGrowthKb = static_cast<double>(statusKb("VmHWM:") - rss0);
    if (write(fds[1], &best, sizeof(best)) != static_cast<ssize_t>(sizeof(best))) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  Measure m;
  if (read(fds[0], &m, sizeof(m)) != static_cast<ssize_t>(sizeof(m))) m.ok = false;
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return m;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string baseName(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && std::string(argv[1]) == "--only") {
    const bool anchor = std::string(argv[2]) == "anchor";
    const int passes = argc > 4 ? std::atoi(argv[4]) : 10;
    const auto t0 = Clock::now();
    for (int i = 0; i < passes; ++i) anchor ? anchorPass(argv[3]) : oursPass(argv[3]);
    std::printf("%s: %.2f ms per pass\n", anchor ? "anchor" : "ours",
                std::chrono::duration<double>(Clock::now() - t0).count() * 1e3 / passes);
    return 0;
  }
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) files.emplace_back(argv[i]);
  if (files.empty()) {
    files.push_back(std::string(BENCH_MRPT_DATASETS) +
                    "/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog");
    for (const char* name : {"intel", "fr079", "aces"}) {
      const std::string p = std::string(BENCH_SHARED_DATASETS) + "/radish/" + name + ".rawlog";
      if (access(p.c_str(), R_OK) == 0) files.push_back(p);
    }
  }
  std::printf(
      "rawlog read: CRawlog::loadFromRawLogFile (anchor) vs rawlog_source RawlogReader "
      "(ours)\n");
  std::printf(
      "time = median over 3 child processes of the best full read (wall, and CPU = user + "
      "system); memory = peak RSS growth (VmHWM - VmRSS at start)\n\n");
  std::printf("%-36s %6s %7s | %9s %9s %6s | %9s %9s %6s | %9s %9s | %10s %10s\n", "file", "MB",
              "objects", "anchor ms", "ours ms", "ratio", "anch cpu", "ours cpu", "ratio",
              "anch MB/s", "ours MB/s", "anch RSS+", "ours RSS+");
  int failures = 0;
  for (const auto& path : files) {
    oursPass(path);  // warm the page cache (and fail early on unreadable files)
    std::vector<double> ta, to, ca, co;
    Measure a, o;
    double rssA = 0, rssO = 0;
    for (int rep = 0; rep < 3; ++rep) {
      // Alternate which reader goes first.
      if (rep % 2 == 0) {
        a = inChild(path, anchorPass);
        o = inChild(path, oursPass);
      } else {
        o = inChild(path, oursPass);
        a = inChild(path, anchorPass);
      }
      if (!a.ok || !o.ok) break;
      ta.push_back(a.seconds);
      to.push_back(o.seconds);
      ca.push_back(a.cpuSeconds);
      co.push_back(o.cpuSeconds);
      rssA = std::max(rssA, a.rssGrowthKb);
      rssO = std::max(rssO, o.rssGrowthKb);
    }
    if (ta.size() != 3) {
      std::printf("%-44s  failed to read\n", baseName(path).c_str());
      ++failures;
      continue;
    }
    // Decompressed size, for MB/s.
    strata::rawlog_source::RawlogInputStream s(path);
    char buf[1 << 16];
    double bytes = 0;
    for (std::size_t n; (n = s.Read(buf, sizeof(buf))) > 0;) bytes += static_cast<double>(n);
    const double ma = median(ta), mo = median(to), mca = median(ca), mco = median(co);
    std::printf(
        "%-36s %6.2f %7.0f | %9.2f %9.2f %5.2fx | %9.2f %9.2f %5.2fx | %9.1f %9.1f | %7.1f MB "
        "%7.1f MB\n",
        baseName(path).substr(0, 36).c_str(), bytes / 1e6, a.objects, ma * 1e3, mo * 1e3, ma / mo,
        mca * 1e3, mco * 1e3, mca / mco, bytes / 1e6 / ma, bytes / 1e6 / mo, rssA / 1024.0,
        rssO / 1024.0);
    if (a.observations != o.observations)
      std::printf("  note: observation counts differ: anchor %.0f, ours %.0f\n", a.observations,
                  o.observations);
  }
  std::printf(
      "\nratio = anchor time / ours (>1: ours faster). MB = decompressed size; MB/s from "
      "wall time. The anchor keeps every object in memory (what loadFromRawLogFile "
      "does); ours hands out one frame at a time.\n");
  return failures == 0 ? 0 : 1;
}
