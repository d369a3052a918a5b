#include "rawlog_source_plugin.h"

#include <strata/errors.h>
#include <strata/file_source.h>
#include <strata/param_binding.h>
#include <strata/registry.h>

#include <algorithm>

namespace strata::rawlog_source {

namespace {

struct SourceSettings {
  std::string file;            ///< required
  RawlogReaderOptions reader;  ///< `frames` from readFrameRange()
};

// The keys before the frame range, and after it (the docs' order).
const ParamBinding<SourceSettings>& selectionBinding() {
  using S = SourceSettings;
  using R = RawlogReaderOptions;
  static const auto b =
      ParamBinding<S>()
          .path("file", &S::file)
          .required()
          .describe("MRPT rawlog to read (actions+sensory frames or observations; plain or gzip)")
          .group(&S::reader,
                 ParamBinding<R>()
                     .labels("labels", &R::labels)
                     .describe("sensor labels kept in frames (empty: all); odometry and ground "
                               "truth are used whatever their label")
                     .string("frame_label", &R::frameLabel)
                     .describe("observations-only logs: sensor whose observations make frames "
                               "(empty: the first that is not odometry, a pose, IMU or GPS)")
                     .choice("grouping", &R::grouping,
                             {{"time", Grouping::Time},
                              {"preceding", Grouping::Preceding},
                              {"following", Grouping::Following}})
                     .describe("observations-only logs: other observations join the nearest "
                               "frame in time, the next one (preceding its trigger) or the "
                               "previous one (following it)"));
  return b;
}

const ParamBinding<SourceSettings>& rangeCheckBinding() {
  using S = SourceSettings;
  using R = RawlogReaderOptions;
  static const auto b = ParamBinding<S>().group(
      &S::reader,
      ParamBinding<R>()
          .choice("bad_ranges", &R::badRanges,
                  {{"invalidate", BadRangePolicy::Invalidate}, {"reject", BadRangePolicy::Reject}})
          .describe("NaN, infinite or negative ranges of 2D scans: mark the rays "
                    "invalid (counted in the report) or stop with a data error"));
  return b;
}

}  // namespace

ParamSchema RawlogSourcePlugin::schema() {
  ParamSchema s;
  selectionBinding().declare(s);
  declareFrameRange(s, "file order");
  rangeCheckBinding().declare(s);
  return s;
}

void RawlogSourcePlugin::configure(const Params& params) {
  const std::string& section = params.instance();
  const std::string& cfg = context().configFile;
  SourceSettings settings = selectionBinding().read(params);
  rangeCheckBinding().readInto(params, settings);
  RawlogReaderOptions& o = settings.reader;
  o.frames = readFrameRange(params, cfg);
  if (!o.frameLabel.empty() && !o.labels.empty() &&
      std::find(o.labels.begin(), o.labels.end(), o.frameLabel) == o.labels.end())
    throw ConfigError(cfg, section, "frame_label",
                      "'" + o.frameLabel + "' is not among the kept labels (labels = " +
                          params.values().at("labels") + ")");
  const std::string file = existingFile(params, "file", cfg);
  reader_ = std::make_unique<RawlogReader>(file, std::move(o));
}

bool RawlogSourcePlugin::next(Frame& frame) { return reader_->next(frame); }

std::optional<std::size_t> RawlogSourcePlugin::sizeHint() const {
  return reader_->expectedFrames();
}

std::optional<double> RawlogSourcePlugin::progress() const { return reader_->progress(); }

Report RawlogSourcePlugin::report() const {
  Report r;
  const RawlogStats& s = reader_->stats();
  auto n = [&](const char* key, std::size_t v) { r.numbers[key] = static_cast<double>(v); };
  n("records", s.records);
  n("frames", s.framesProduced);
  n("frames_skipped", s.framesSkipped);
  n("observations", s.observations);
  n("observations_filtered", s.observationsFiltered);
  n("action_collections", s.actionCollections);
  n("orphan_actions", s.orphanActions);
  n("frames_with_odometry_increment", s.framesWithIncrement);
  n("frames_with_absolute_odometry", s.framesWithAbsoluteOdometry);
  n("frames_with_ground_truth", s.framesWithGroundTruth);
  n("invalidated_ranges", s.invalidatedRanges);
  n("scans_with_bad_ranges", s.scansWithBadRanges);
  n("other_objects", s.otherObjects);
  for (const auto& [cls, count] : s.observationsByClass)
    r.numbers["observations." + cls] = static_cast<double>(count);
  r.texts["file"] = reader_->path();
  r.texts["layout"] = layoutName(reader_->layout());
  r.texts["compression"] = compressionName(reader_->compression());
  if (!reader_->frameLabel().empty()) r.texts["frame_label"] = reader_->frameLabel();
  if (!s.firstOtherClass.empty()) r.texts["first_other_class"] = s.firstOtherClass;
  if (!reader_->comment().empty()) r.texts["comment"] = reader_->comment();
  return r;
}

}  // namespace strata::rawlog_source

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::rawlog_source::RawlogSourcePlugin>(
    "rawlog_source", "1.0.0",
    "Streams MRPT rawlogs (both layouts, plain or gzip) as frames, keeping odometry and ground "
    "truth"))
