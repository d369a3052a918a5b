// virtual_scans on the urban paper's own data, Hannover1 (../shared/datasets/hannover1; skipped
// when absent): scans taken while driving, whose raw scans neither share one axis nor sit on
// even azimuths. Regression: scan 002 once stopped the run with "the scan's aperture
// (6.283712 rad) is not within [0, 2 pi]" (the column azimuths fitted as an even grid of more
// than a turn).
#include "virtual_scans/perception.h"
#include "virtual_scans/scan_adapter.h"
#include "virtual_scans/scan_output.h"
#include "virtual_scans/surface_check.h"

#include "scan_import/observations.h"
#include "scan_import/uos_sequence.h"

#include <strata_test_support.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace sv = strata::virtual_scans;
namespace si = strata::scan_import;

TEST(Hannover1, TwoDScansOfAScanTakenWhileDriving) {
  const std::string folder = std::string(STRATA_SHARED_DATASETS) + "/hannover1";
  if (!std::filesystem::exists(folder + "/scan000.3d"))
    GTEST_SKIP() << "../shared/datasets/hannover1 is absent";
  for (long n : {2L, 46L}) {
    si::UosSequenceOptions o;  // as uos_source's defaults (cm, 0.25 m self-hits)
    o.folder = folder;
    o.firstScan = n;
    o.lastScan = n;
    o.filter.minRange = 0.25;
    // The scanner's constants as uos_source measures them on five scans of the folder (one
    // fast scan alone does not tell its centre from its motion along the raw scans).
    o.profiles.scannerHeight = 1.099;
    o.profiles.scannerOffset = 0.042;
    o.profiles.beamStepDeg = 1.0;
    si::UosSequence seq(o);
    si::UosScan s;
    ASSERT_TRUE(seq.next(s));
    ASSERT_TRUE(s.organised.image.has_value());
    const auto obs = si::makeRangeScan(s.data, s.kinds, *s.organised.image, {});

    sv::ScanAdapter adapter;
    sv::RangeImage image;
    sv::AdapterInfo info;
    adapter.convert(*obs, image, info);
    EXPECT_FALSE(image.uniformColumns) << "scan " << n;
    EXPECT_FALSE(image.fullTurn);
    EXPECT_GT(info.shiftedColumnPairs * 2, image.cols) << "interlaced raw scans";
    sv::Perception perception;
    sv::PerceptionResult result;
    perception.run(image, result);

    for (const sv::VirtualScan* vs : {&result.landmarks, &result.obstacles}) {
      sv::ScanOutputOptions so;
      so.keepNearest = vs == &result.obstacles;
      sv::RayGrid grid;
      const auto scan = sv::toRangeScan(image, *vs, so, &grid);
      EXPECT_GE(scan->aperture, 0.0f);
      EXPECT_LE(scan->aperture, static_cast<float>(2 * M_PI));
      // Every point lies where its ray says: within half a ray of its own azimuth.
      std::size_t valid = 0;
      for (std::size_t r = 0; r < scan->getScanSize(); ++r) {
        if (!scan->getScanRangeValidity(r)) continue;
        ++valid;
      }
      EXPECT_GE(valid + grid.merged, vs->count());
      EXPECT_GT(valid, 20u);
      for (std::size_t i = 0; i < vs->pixel.size(); ++i) {
        if (!vs->has(i)) continue;
        const auto k = static_cast<std::size_t>(vs->pixel[i]);
        const double az = std::atan2(image.y[k] - image.sensorY, image.x[k] - image.sensorX);
        const double offset = std::remainder(az - grid.first, 2 * M_PI);
        const double rays = (offset < -0.5 * grid.step ? offset + 2 * M_PI : offset) / grid.step;
        EXPECT_LT(std::abs(rays - std::round(rays)), 0.5 + 1e-6);
      }
    }
    // The independent check: landmark rays on flat, vertical surfaces (67 % over the 66 scans;
    // 47 % on scan 046 under the canopy, where few facades are in view).
    const sv::SurfaceCheck check = sv::checkSurfaces(image, result.landmarks);
    ASSERT_GT(check.measured, 20u);
    EXPECT_GT(static_cast<double>(check.flatVertical) / static_cast<double>(check.measured), 0.4);
  }
}
