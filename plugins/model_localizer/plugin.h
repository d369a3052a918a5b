/// @file plugin.h
/// `model_localizer`: localization against the indoor model files of a modelling run (indoor
/// omnistereo paper, Sec. VII and Table I). Per frame: the local 3D map of the last frames
/// (LRF + omnistereo points chained by odometry), geometric matching of every candidate point
/// by the distance distributions, appearance matching of the best ones by texture SAD in the
/// upper panorama; frame.pose = the best candidate with its orientation. With ground truth the
/// scores of every candidate are kept, and save() writes localization_scores.csv and Table I.
#pragma once

#include "localizer_core.h"

#include <strata/localizer.h>
#include <strata/params.h>

#include <memory>
#include <string>
#include <vector>

namespace strata::model_localizer {

class ModelLocalizer : public Localizer {
 public:
  static ParamSchema schema();

  void configure(const Params& params) override;
  void process(Frame& frame) override;
  void save() override;
  Report report() const override;

  const ModelLocalizerCore& core() const { return *core_; }
  const std::vector<CandidateScore>& scores() const { return scores_; }
  /// Table I of the frames so far (rows from the `table_rows` parameter).
  std::vector<TableRow> table() const;

 private:
  struct FrameResult {
    std::size_t frame = 0, chosen = 0;
    double x = 0, y = 0, yaw = 0;
    bool hasTruth = false;
    double error = 0, yawError = 0;  ///< m, rad
    std::size_t localPoints = 0, observedBins = 0;
  };

  std::unique_ptr<ModelLocalizerCore> core_;
  LocalMapBuilder localMap_;
  TableRowSpec own_;
  std::vector<TableRowSpec> rows_;
  double correctDistance_ = 1.5;
  std::string scanLabel_, pointsLabel_, imageLabel_;
  bool useLrf_ = true, useStereo_ = true, useTexture_ = true;
  int pointStride_ = 1;
  int yawRefineBins_ = 3;
  std::vector<CandidateScore> scores_;
  std::vector<FrameResult> results_;
  std::size_t framesWithoutScan_ = 0, framesWithoutPoints_ = 0, framesWithoutImage_ = 0,
              framesWithoutOdometry_ = 0;
  double secondsTotal_ = 0;
  bool first_ = true;
};

}  // namespace strata::model_localizer
