/// @file recording_source.h
/// The Source plugin shared by rosbag_source and mcap_source: one parameter schema, one
/// RecordingReader (recording_reader.h), one report and `strata info` answer; the subclass only
/// opens its container.
#pragma once

#include <strata/input_summary.h>
#include <strata/log.h>
#include <strata/params.h>
#include <strata/rosmsg/message_source.h>
#include <strata/rosmsg/recording_reader.h>
#include <strata/sensor.h>

#include <memory>
#include <string>

namespace strata::rosmsg {

/// The parameters every recording source takes (topics, frames, tf, clouds, frame range): the
/// file sources' and the live ROS source's (ros_topic_source) alike (recording_settings.h binds
/// them).
void declareRecordingParams(ParamSchema& s);
/// Those parameters as options; ConfigError (in `configFile`) for combinations that do not fit.
RecordingOptions readRecordingOptions(const Params& params, const std::string& configFile);
/// The run.json report of a recording source: messages per topic, frames, late messages, cloud
/// figures, observations without a transform (per sensor frame), ring elevations.
Report recordingReport(const RecordingReader& reader);
/// Warns (log) of each sensor frame tf never connected to the base: its observations' sensor
/// pose is the robot's origin. Sources call it in finalize().
void warnMissingTransforms(const RecordingReader& reader, const Logger& log);

class RecordingSource : public Source, public InputDescriber {
 public:
  ~RecordingSource() override;

  /// The schema of both sources; `fileDescription` says what `file` is.
  static ParamSchema recordingSchema(const std::string& fileDescription);

  void configure(const Params& params) override;
  bool next(Frame& frame) override;
  std::optional<std::size_t> sizeHint() const override;
  std::optional<double> progress() const override;
  /// Warns (log) of sensor frames tf never connected to the base (their sensor pose is the
  /// robot's origin).
  void finalize() override;
  Report report() const override;
  InputSummary describeInput() override;

  const RecordingReader& reader() const { return *reader_; }

 protected:
  /// Opens the container at `path` (DataError when it is not one).
  virtual std::unique_ptr<MessageSource> open(const std::string& path) = 0;

 private:
  /// ConfigError (naming `section` and the key) for a topic `o` names that the indexed file lacks.
  void checkNamedTopics(const RecordingOptions& o, const std::string& section) const;
  std::unique_ptr<RecordingReader> reader_;
};

}  // namespace strata::rosmsg
