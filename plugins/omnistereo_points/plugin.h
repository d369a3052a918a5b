/// @file plugin.h
/// `omnistereo_points`: the indoor paper's omnidirectional stereo (Sec. II-A) as a virtual
/// sensor. Each frame's CObservationStereoImages (upper panorama = leftImage, lower =
/// rightImage, rig encoded as in strata/camera_models.h) is matched (OpenCV SGBM or BM on the
/// transposed pair), triangulated with the cylindrical camera model, and added to the frame as
/// a CObservation3DRangeScan organised like the upper panorama, with per-pixel range and
/// direction uncertainty (README.md describes the output exactly).
#pragma once

#include "disparity.h"
#include "triangulation.h"

#include <strata/params.h>
#include <strata/sensor.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace strata::omnistereo_points {

class OmniStereoPointsSensor : public VirtualSensor {
 public:
  static ParamSchema schema();
  void configure(const Params& params) override;
  void process(Frame& frame) override;
  void save() override;
  Report report() const override;

 private:
  struct DebugFrame {
    std::size_t index = 0;
    cv::Mat upperGray, disparity;
  };
  bool debugWanted(std::size_t frameIndex) const;

  std::string inputLabel_, outputLabel_;
  bool missingIsError_ = false;
  std::unique_ptr<DisparityMatcher> matcher_;
  TriangulationParams triangulation_;
  float rangeUnits_ = 0.001f;
  bool debugAll_ = false;
  std::set<std::size_t> debugFrames_;
  std::vector<DebugFrame> debug_;

  std::size_t frames_ = 0, skipped_ = 0;
  std::map<std::string, double> sums_;
  double maxTotalMs_ = 0;
};

}  // namespace strata::omnistereo_points
