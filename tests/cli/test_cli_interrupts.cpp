// A run that is interrupted (SIGINT, SIGTERM) or whose disk fills up: the frames stop at a frame
// boundary, every plugin finalises and saves, run.json says what happened, and everything
// written before stays valid. The full disk is a file size limit (RLIMIT_FSIZE, as `ulimit -f`):
// it works unprivileged, and a write beyond it fails with EFBIG as one on a full disk does with
// ENOSPC.
#include "child_process.h"
#include "strata_test_support.h"

#include <strata/utf8.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;
using strata::test::readFile;
using strata::test::StrataChild;
using strata::test::waitUntil;
using strata::test::writeFile;

namespace {

const std::string& kEnv = strata::test::kNoopPluginEnv;

const char* kConfig = R"([pipeline]
sources = src
localizer = loc
mappers = m1, m2
output = run

[src]
plugin = noop_source
frames = 100000
frame_delay_ms = 2

[loc]
plugin = noop_localizer

[m1]
plugin = noop_mapper

[m2]
plugin = noop_mapper
)";

class Interrupts : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = strata::testing::makeTempFolder("strata-signal");
    writeFile(dir_ + "/p.ini", kConfig);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::unique_ptr<StrataChild> start(const std::vector<std::string>& extra,
                                     std::optional<rlim_t> fileSizeLimit = std::nullopt) {
    std::vector<std::string> args{"run", "p.ini", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    StrataChild::Options o;
    o.env = {kEnv};
    o.workDir = dir_;
    o.fileSizeLimit = fileSizeLimit;
    o.errFile = dir_ + "/stderr.txt";
    return std::make_unique<StrataChild>(args, o);
  }
  /// run.json parsed, or null when it does not exist (yet).
  nlohmann::json runJson() const {
    const std::string text = readFile(dir_ + "/run/run.json");
    if (text.empty()) return nullptr;
    EXPECT_TRUE(strata::isValidUtf8(text));
    return nlohmann::json::parse(text);  // a file renamed into place is always complete
  }
  std::string status() const {
    const auto j = runJson();
    return j.is_null() ? std::string() : j["status"].get<std::string>();
  }
  /// frames.csv's data lines; every one has as many fields as the header.
  std::size_t csvFrames() const {
    std::istringstream csv(readFile(dir_ + "/run/frames.csv"));
    std::string line;
    std::size_t lines = 0, fields = 0;
    while (std::getline(csv, line)) {
      const std::size_t n = std::count(line.begin(), line.end(), ',');
      if (lines == 0) fields = n;
      EXPECT_EQ(n, fields) << "line " << lines << ": " << line;
      if (lines > 0) {
        EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(lines - 1));
      }
      ++lines;
    }
    EXPECT_TRUE(csv.eof());
    return lines > 0 ? lines - 1 : 0;
  }
  void expectInterruptedRun(const std::string& signalName) {
    const auto j = runJson();
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["status"], "interrupted");
    EXPECT_EQ(j["exit_code"], 130);
    EXPECT_EQ(j["signal"], signalName);
    EXPECT_EQ(j["finalized"], true);
    const std::size_t frames = j["frames"];
    EXPECT_GT(frames, 0u);
    EXPECT_LT(frames, 100000u);
    EXPECT_NE(j["message"].get<std::string>().find("interrupted by " + signalName),
              std::string::npos);
    // The frames stopped at a frame boundary: every stage saw the same frames.
    EXPECT_EQ(csvFrames(), frames);
    for (const char* m : {"m1", "m2"}) {
      EXPECT_EQ(readFile(dir_ + "/run/" + m + "/count.txt"), std::to_string(frames) + "\n");
      EXPECT_EQ(j["reports"][m]["frames"], frames);
    }
    EXPECT_EQ(j["trajectory"]["poses"], frames);
    EXPECT_TRUE(fs::exists(dir_ + "/run/trajectory.tum"));
  }
  std::string dir_;
};

TEST_F(Interrupts, SigintStopsAtAFrameBoundaryAndEveryPluginSaves) {
  auto child = start({});
  ASSERT_TRUE(waitUntil([&] { return status() == "running"; }, 20));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // some frames in
  child->signal(SIGINT);
  EXPECT_EQ(child->wait(30), 130) << readFile(dir_ + "/stderr.txt");
  expectInterruptedRun("SIGINT");
  EXPECT_NE(readFile(dir_ + "/stderr.txt").find("interrupted by SIGINT"), std::string::npos);
}

TEST_F(Interrupts, SigtermToo) {
  auto child = start({});
  ASSERT_TRUE(waitUntil([&] { return status() == "running"; }, 20));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  child->signal(SIGTERM);
  EXPECT_EQ(child->wait(30), 130) << readFile(dir_ + "/stderr.txt");
  expectInterruptedRun("SIGTERM");
}

// A second signal during finalisation ends the process at once; run.json is the checkpoint
// written when the frames stopped: valid, "interrupted", not finalised.
TEST_F(Interrupts, SecondSignalQuitsAtOnceAndLeavesRunJsonValid) {
  auto child = start({"--set", "m1.finalize_delay_ms=20000"});
  ASSERT_TRUE(waitUntil([&] { return status() == "running"; }, 20));
  child->signal(SIGINT);
  ASSERT_TRUE(waitUntil([&] { return status() == "interrupted"; }, 20));
  const auto t0 = std::chrono::steady_clock::now();
  child->signal(SIGINT);
  EXPECT_EQ(child->wait(10), 130);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0)
      << "the second signal must not wait for the 20 s finalize";
  const auto j = runJson();
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_EQ(j["exit_code"], 130);
  EXPECT_EQ(j["finalized"], false);
  EXPECT_EQ(csvFrames(), j["frames"].get<std::size_t>());  // frames.csv was closed before
}

// The first signal arrives while the plugins finalise: they still finish and save.
TEST_F(Interrupts, SignalDuringFinalisationStillSavesEverything) {
  auto child = start({"--set", "src.frames=20", "--set", "m1.finalize_delay_ms=1500"});
  ASSERT_TRUE(waitUntil(
      [&] {
        const auto j = runJson();
        return !j.is_null() && j.contains("finalized") && j["finalized"] == false;
      },
      20));
  child->signal(SIGINT);
  EXPECT_EQ(child->wait(30), 130);
  const auto j = runJson();
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_EQ(j["finalized"], true);
  EXPECT_EQ(j["frames"], 20);
  EXPECT_NE(j["message"].get<std::string>().find("while finalising"), std::string::npos);
  EXPECT_EQ(readFile(dir_ + "/run/m1/count.txt"), "20\n");
  EXPECT_EQ(readFile(dir_ + "/run/m2/count.txt"), "20\n");
}

// frames.csv outgrows the disk mid-run: an OutputError naming it stops the frames, frames.csv
// keeps every complete line written before, and the small records are still written.
TEST_F(Interrupts, FullDiskMidRunNamesTheFileAndKeepsWhatWasWritten) {
  auto child = start({"--set", "src.frames=20000", "--set", "src.frame_delay_ms=0"}, 256 * 1024);
  EXPECT_EQ(child->wait(60), 2) << readFile(dir_ + "/stderr.txt");
  const std::string err = readFile(dir_ + "/stderr.txt");
  EXPECT_NE(err.find("frames.csv: cannot write the frame log: File too large"), std::string::npos)
      << err;
  const auto j = runJson();
  EXPECT_EQ(j["status"], "output_error");
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_EQ(j["finalized"], true);
  const std::size_t frames = j["frames"];
  EXPECT_LT(frames, 20000u) << "the frames stop at the failure";
  const std::size_t lines = csvFrames();
  EXPECT_GT(lines, 1000u);
  EXPECT_LE(lines, frames);
  EXPECT_LE(fs::file_size(dir_ + "/run/frames.csv"), 256u * 1024u);
  EXPECT_EQ(readFile(dir_ + "/run/m1/count.txt"), std::to_string(frames) + "\n");
  for (const auto& e : fs::recursive_directory_iterator(dir_ + "/run"))
    EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
}

// A plugin's save() outgrows the disk: the error names its file, nothing half-written stays
// under that name, and the other outputs are complete.
TEST_F(Interrupts, FullDiskInSaveNamesTheFile) {
  auto child = start({"--set", "src.frames=50", "--set", "m1.save_bytes=1000000"}, 256 * 1024);
  EXPECT_EQ(child->wait(60), 2) << readFile(dir_ + "/stderr.txt");
  const auto j = runJson();
  EXPECT_EQ(j["status"], "output_error");
  EXPECT_EQ(j["frames"], 50);
  const std::string message = j["message"];
  EXPECT_NE(message.find("[m1] save: "), std::string::npos) << message;
  EXPECT_NE(message.find("m1/filler.bin: write failed: File too large"), std::string::npos)
      << message;
  EXPECT_FALSE(fs::exists(dir_ + "/run/m1/filler.bin"));
  EXPECT_EQ(readFile(dir_ + "/run/m1/count.txt"), "50\n");
  EXPECT_EQ(readFile(dir_ + "/run/m2/count.txt"), "50\n");
  EXPECT_EQ(csvFrames(), 50u);
  for (const auto& e : fs::recursive_directory_iterator(dir_ + "/run"))
    EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
}

}  // namespace
