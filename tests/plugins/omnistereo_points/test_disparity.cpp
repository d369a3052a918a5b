// The matcher on analytic pairs: the true disparity of a textured cylinder recovered to a
// fraction of a row, on both sides of a depth step, across the azimuth seam; no matches on a
// wall without texture or between uncorrelated images; nothing matched where the lower camera
// cannot see; parameter checks.
#include "omnistereo_points/disparity.h"
#include "synthetic_pair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace strata::omnistereo_points;

namespace {

struct Score {
  long visible = 0, matched = 0, good = 0, matchedInvisible = 0;
  std::vector<double> errors;
  double fraction() const { return static_cast<double>(matched) / visible; }
  double goodFraction() const { return static_cast<double>(good) / matched; }
  void print(const char* what) {
    std::printf("%s: visible %ld matched %.4f good %.4f median %.3f invisible matched %ld\n", what,
                visible, fraction(), goodFraction(), median(), matchedInvisible);
  }
  double median() {
    auto mid = errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2);
    std::nth_element(errors.begin(), mid, errors.end());
    return *mid;
  }
};

/// Pixels seen by both cameras (v - d >= 0) whose true-disparity neighbourhood is smooth.
Score score(const synth::Pair& p, const cv::Mat& disp, int uFrom = 0, int uTo = -1) {
  Score s;
  const int W = disp.cols, H = disp.rows;
  if (uTo < 0) uTo = W;
  for (int v = 0; v < H; ++v)
    for (int u = uFrom; u < uTo; ++u) {
      const double truth = p.trueDisparity[static_cast<std::size_t>(v) * W + u];
      const float d = disp.at<float>(v, u);
      const bool has = std::isfinite(d);
      if (v - truth < -0.5) {  // outside the lower image's first pixel
        s.matchedInvisible += has;
        continue;
      }
      ++s.visible;
      if (!has) continue;
      ++s.matched;
      s.errors.push_back(std::abs(d - truth));
      s.good += std::abs(d - truth) < 1.0;
    }
  return s;
}

}  // namespace

TEST(OmniStereoDisparity, TexturedCylinderGivesItsTrueDisparity) {
  synth::PairConfig c;  // radius 2.5 m: d = f b / 2.5 = 10.4 rows
  const synth::Pair p = synth::makePair(c);
  const DisparityMatcher m{MatcherParams{}};
  MatchStats st;
  const cv::Mat disp = m.compute(p.upper, p.lower, &st);
  ASSERT_EQ(disp.rows, 100);
  ASSERT_EQ(disp.cols, 720);
  Score s = score(p, disp);
  s.print("cylinder");
  EXPECT_GT(s.fraction(), 0.95);
  EXPECT_GT(s.goodFraction(), 0.995);
  // Subpixel, but SGBM's interpolation is drawn towards whole rows: 0.14 measured at the true
  // disparity 10.39.
  EXPECT_LT(s.median(), 0.2);
  EXPECT_LT(s.matchedInvisible, 5);  // 1 measured (v = 10, true d 10.39 beyond 10.5 by noise)
  EXPECT_EQ(st.pixels, 72000u);
  EXPECT_EQ(st.matched + st.rejectedByMatcher + st.rejectedByLrCheck + st.rejectedOutside +
                st.rejectedTooSmall,
            st.pixels);
  // The seam: the columns next to u = 0 and u = W - 1 match like the others.
  Score seam = score(p, disp, 0, 4), seam2 = score(p, disp, 716, 720);
  seam.print("seam0");
  seam2.print("seam1");
  EXPECT_GT(seam.fraction(), 0.9);
  EXPECT_GT(seam2.fraction(), 0.9);
}

TEST(OmniStereoDisparity, SubpixelRefinementRemovesThePullTowardsWholeRows) {
  synth::PairConfig c;  // true disparity 10.39: SGBM alone gives a median error of 0.14 rows
  const synth::Pair p = synth::makePair(c);
  MatcherParams refine;
  refine.refineWindow = 7;
  MatchStats st;
  Score s = score(p, DisparityMatcher{refine}.compute(p.upper, p.lower, &st));
  s.print("cylinder refined");
  EXPECT_LT(s.median(), 0.07);  // 0.041 measured
  EXPECT_GT(s.goodFraction(), 0.995);
  EXPECT_GT(st.refined, st.matched / 2);
  refine.refineWindow = 6;
  EXPECT_NE(checkParams(refine).find("refine_window"), std::string::npos);
}

TEST(OmniStereoDisparity, BothSidesOfADepthStep) {
  synth::PairConfig c;
  // A near sector (1.0 m: d = 26 rows) in front, a far wall (4 m: 6.5 rows) elsewhere.
  c.radius = [](double az) { return std::abs(az) < 0.8 ? 1.0 : 4.0; };
  const synth::Pair p = synth::makePair(c);
  const cv::Mat disp = DisparityMatcher{MatcherParams{}}.compute(p.upper, p.lower);
  // Forward is u = 360; the sector spans 0.8 rad = 92 columns on each side.
  Score nearS = score(p, disp, 290, 430), farS = score(p, disp, 20, 250);
  nearS.print("near");
  farS.print("far");
  EXPECT_GT(nearS.fraction(), 0.85);
  EXPECT_GT(farS.fraction(), 0.95);
  EXPECT_LT(nearS.median(), 0.1);  // 0.02 measured at the true disparity 25.98
  EXPECT_LT(farS.median(), 0.25);  // 0.18 measured at the true disparity 6.50
  EXPECT_GT(nearS.goodFraction(), 0.99);
  EXPECT_LT(nearS.matchedInvisible, 10);  // 1 measured
}

TEST(OmniStereoDisparity, NoTextureOrNoCorrespondenceGivesNoMatches) {
  synth::PairConfig flat;
  flat.textured = false;
  const synth::Pair pf = synth::makePair(flat);
  MatchStats st;
  DisparityMatcher{MatcherParams{}}.compute(pf.upper, pf.lower, &st);
  EXPECT_LT(static_cast<double>(st.matched) / st.pixels, 0.02);

  synth::PairConfig other;
  other.uncorrelated = true;
  const synth::Pair po = synth::makePair(other);
  MatcherParams withLr, without;
  without.lrCheckTolerance = -1;
  MatchStats a, b;
  DisparityMatcher{withLr}.compute(po.upper, po.lower, &a);
  DisparityMatcher{without}.compute(po.upper, po.lower, &b);
  const double fa = static_cast<double>(a.matched) / a.pixels;
  const double fb = static_cast<double>(b.matched) / b.pixels;
  std::printf("flat %.4f uncorrelated lr %.4f nolr %.4f\n", double(st.matched) / st.pixels, fa, fb);
  EXPECT_LT(fa, 0.10) << "left-right check on uncorrelated images";
  EXPECT_LT(fa, 0.5 * fb) << "the explicit left-right check rejects most false matches";
  EXPECT_GT(a.rejectedByLrCheck, 0u);
}

TEST(OmniStereoDisparity, StereoBmAlsoRecoversTheCylinder) {
  synth::PairConfig c;
  const synth::Pair p = synth::makePair(c);
  MatcherParams bm;
  bm.kind = MatcherKind::Bm;
  bm.blockSize = 9;
  bm.preFilterCap = 31;
  Score s = score(p, DisparityMatcher{bm}.compute(p.upper, p.lower));
  s.print("bm");
  EXPECT_GT(s.fraction(), 0.5);
  EXPECT_GT(s.goodFraction(), 0.99);
  EXPECT_LT(s.median(), 0.2);
}

TEST(OmniStereoDisparity, ParameterAndInputChecks) {
  MatcherParams p;
  p.numDisparities = 70;
  EXPECT_NE(checkParams(p).find("num_disparities"), std::string::npos);
  EXPECT_THROW(DisparityMatcher{p}, MatcherError);
  p = MatcherParams{};
  p.blockSize = 4;
  EXPECT_NE(checkParams(p).find("block_size"), std::string::npos);
  p = MatcherParams{};
  p.kind = MatcherKind::Bm;
  p.blockSize = 3;
  EXPECT_NE(checkParams(p).find("StereoBM"), std::string::npos);
  p = MatcherParams{};
  p.p1 = 500;
  p.p2 = 100;
  EXPECT_NE(checkParams(p).find("p2"), std::string::npos);
  EXPECT_EQ(checkParams(MatcherParams{}), "");

  const DisparityMatcher m{MatcherParams{}};
  const cv::Mat a(100, 720, CV_8U, cv::Scalar(1)), b(90, 720, CV_8U, cv::Scalar(1));
  EXPECT_THROW(m.compute(a, b), MatcherError);
  EXPECT_THROW(m.compute(a, cv::Mat(100, 720, CV_8UC3)), MatcherError);
  EXPECT_THROW(m.compute(cv::Mat(), cv::Mat()), MatcherError);
}
