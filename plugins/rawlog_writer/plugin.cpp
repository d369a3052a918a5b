#include "rawlog_writer_plugin.h"

#include <strata/errors.h>
#include <strata/param_binding.h>
#include <strata/registry.h>

namespace strata::rawlog_writer {

namespace {

enum class Compression { Auto, Gzip, None };

struct WriterSettings {
  std::string file = "frames.rawlog";  ///< inside the output folder (checked by the schema)
  Compression compress = Compression::Auto;
  RawlogWriterOptions writer;  ///< `gzip` follows from `compress` and the file name
};

const ParamBinding<WriterSettings>& writerBinding() {
  using S = WriterSettings;
  using W = RawlogWriterOptions;
  static const auto b =
      ParamBinding<S>()
          .outputName("file", &S::file)
          .describe("rawlog to write, relative to the instance's output folder")
          .choice("compress", &S::compress,
                  {{"auto", Compression::Auto},
                   {"gzip", Compression::Gzip},
                   {"none", Compression::None}})
          .describe("gzip the rawlog: auto = when the file name ends in .gz")
          .group(&S::writer,
                 ParamBinding<W>()
                     .integer("compression_level", &W::compressionLevel)
                     .range(1, 9)
                     .describe("gzip level: 1 fastest .. 9 smallest")
                     .labels("labels", &W::labels)
                     .describe("sensor labels of the observations written (empty: all); "
                               "odometry actions are always kept")
                     .string("ground_truth_label", &W::groundTruthLabel)
                     .describe("label of the CObservationRobotPose written for a frame's ground "
                               "truth when it has none (empty: never)"));
  return b;
}

}  // namespace

ParamSchema RawlogWriterPlugin::schema() {
  ParamSchema s;
  writerBinding().declare(s);
  return s;
}

void RawlogWriterPlugin::configure(const Params& params) {
  const WriterSettings settings = writerBinding().read(params);
  fileName_ = settings.file;
  const bool gzName =
      fileName_.size() > 3 && fileName_.compare(fileName_.size() - 3, 3, ".gz") == 0;
  options_ = settings.writer;
  options_.gzip =
      settings.compress == Compression::Gzip || (settings.compress == Compression::Auto && gzName);
}

std::string RawlogWriterPlugin::outputPath() const {
  return joinPath(context().outputDir, fileName_);
}

void RawlogWriterPlugin::open() {
  if (!writer_) writer_ = std::make_unique<RawlogFileWriter>(outputPath(), options_);
}

void RawlogWriterPlugin::process(const Frame& frame, const Trajectory& /*trajectory*/) {
  open();
  writer_->write(frame);
}

void RawlogWriterPlugin::save() {
  // Also reached after a data error upstream: the frames seen so far make a valid rawlog.
  open();
  writer_->commit();
}

Report RawlogWriterPlugin::report() const {
  Report r;
  if (!writer_) return r;
  const RawlogWriterStats& s = writer_->stats();
  auto n = [&](const char* key, double v) { r.numbers[key] = v; };
  n("frames", static_cast<double>(s.frames));
  n("observations", static_cast<double>(s.observations));
  n("observations_filtered", static_cast<double>(s.filtered));
  n("actions_as_read", static_cast<double>(s.actionsAsRead));
  n("actions_from_increment", static_cast<double>(s.actionsFromIncrement));
  n("actions_with_custom_covariance", static_cast<double>(s.customCovariance));
  n("ground_truth_added", static_cast<double>(s.groundTruthAdded));
  n("bytes_uncompressed", static_cast<double>(s.bytes));
  r.texts["file"] = writer_->path();
  r.texts["compression"] = options_.gzip ? "gzip" : "none";
  return r;
}

}  // namespace strata::rawlog_writer

STRATA_EXPORT_PLUGINS(strata::pluginEntry<strata::rawlog_writer::RawlogWriterPlugin>(
    "rawlog_writer", "1.0.0",
    "Streams every frame (observations, odometry actions, ground truth) into an MRPT rawlog"))
