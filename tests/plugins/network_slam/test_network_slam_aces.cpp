// network_slam on the real ACES log (Radish CARMEN log + aces.relations), through the plugin,
// scored with strata::relationError. Skipped when ../shared/datasets is absent.
//
// Issue 4's goal is a mean translational relation error under 0.05 m. The local loop-closure
// matcher alone reached 0.113 m: the relations between scans less than 30 s apart are matched to
// 0.034 m, but three revisits after long excursions (heading drift of 5-14°, position drift of
// 2-4 m) were outside its basin, so their 90 relations averaged 1.16 m. The wide-basin search
// (correlative search over ±4 m, ±16° against a submap, distinct peaks only, confirmed by a
// second one) closes them: 0.0425 m in all, the 90 revisit relations 0.15 m; with ridge closures
// (peaks ambiguous only along a corridor, used across it) 0.0355 m, the revisits 0.051 m. The
// assertions hold what is reached (a little above it) so that a regression fails.
#include "carmen_source/carmen_frames.h"
#include "network_slam/plugin.h"

#include <strata/evaluation.h>
#include <strata/testing.h>

#include <gtest/gtest.h>
#include <mrpt/core/bits_math.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>

using namespace strata;

namespace {

const std::string kDir = std::string(STRATA_SHARED_DATASETS) + "/radish";
const std::string kLog = kDir + "/aces.clf.bz2";
const std::string kRelations = kDir + "/aces.relations";
constexpr double kGoal = 0.05;  // m, issue 4

bool haveAces() { return access(kLog.c_str(), R_OK) == 0 && access(kRelations.c_str(), R_OK) == 0; }

}  // namespace

TEST(NetworkSlamAces, RelationErrorAndSpeed) {
  if (!haveAces()) GTEST_SKIP() << "no " << kLog << " (../shared/datasets is not here)";
  carmen_source::CarmenFrameOptions o;
  // ACES's 180 beams span 180°, 180/179° apart (IDC's rotations agree with the relations then,
  // and are 0.56 % short with the reader's default of 1° per beam); ACES writes no return as
  // 50 m.
  o.scan.fov = mrpt::DEG2RAD(180.0 * 180.0 / 179.0);
  o.scan.maxRange = 49.99;
  carmen_source::CarmenFrameReader reader(kLog, o);
  strata::testing::Harness<network_slam::NetworkSlamLocalizer> h(
      std::map<std::string, std::string>{{"scan_label", "LASER"}});
  Frame f;
  std::size_t n = 0;
  while (reader.next(f)) {
    f.index = n++;
    h.plugin().process(f);
    f = Frame();
  }
  h.finish();
  const auto relations = loadRelations(kRelations);
  const RelationResult r = relationError(stampedPoses(h.plugin().trajectory()), relations);
  double local = 0;
  std::size_t nLocal = 0;
  for (std::size_t i = 0; i < relations.size() && i < r.translationErrors.size(); ++i)
    if (std::abs(relations[i].t2 - relations[i].t1) < 30) {
      local += r.translationErrors[i];
      ++nLocal;
    }
  local /= static_cast<double>(nLocal);
  const Report rep = h.plugin().report();
  std::cout << "ACES network_slam: relation error translation mean " << r.translation.mean
            << " m (std " << r.translation.stddev << ", goal " << kGoal << "), rotation mean "
            << mrpt::RAD2DEG(r.rotation.mean) << " deg; relations < 30 s apart " << local
            << " m; nodes " << rep.numbers.at("nodes") << ", loop closures "
            << rep.numbers.at("loop_closures") << " (" << rep.numbers.at("wide_loop_closures")
            << " by " << rep.numbers.at("wide_searches") << " wide searches, mean "
            << rep.numbers.at("wide_search_time_mean_ms") << " ms, max "
            << rep.numbers.at("wide_search_time_max_ms") << " ms), node update mean "
            << rep.numbers.at("node_update_time_mean_ms") << " ms, max "
            << rep.numbers.at("node_update_time_max_ms") << " ms (CPU)\n";
  RecordProperty("relation_error_mean_m", std::to_string(r.translation.mean));
  RecordProperty("relation_error_std_m", std::to_string(r.translation.stddev));
  EXPECT_EQ(r.used, relations.size());
  EXPECT_EQ(n, 7374u);
  EXPECT_LT(local, 0.04);                // scan matching between nearby scans
  EXPECT_LT(r.translation.mean, kGoal);  // all relations: 0.0355 m reached
  EXPECT_LT(r.translation.mean, 0.04);
  EXPECT_LT(r.translation.stddev, 0.05);  // 0.033: no revisit left far off
  EXPECT_LT(mrpt::RAD2DEG(r.rotation.mean), 0.4);
  EXPECT_GT(rep.numbers.at("loop_closures"), 300);
  EXPECT_GE(rep.numbers.at("wide_loop_closures"), 6);
  EXPECT_GT(h.plugin().trajectory().revision(), 10u);
  EXPECT_LT(rep.numbers.at("node_update_time_mean_ms"), 20);  // 10 ms on an idle machine
  std::filesystem::remove_all(h.outputDir());
}
