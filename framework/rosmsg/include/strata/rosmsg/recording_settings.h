/// @file recording_settings.h
/// The INI keys of the recording sources and writers (rosbag_source, mcap_source,
/// ros_topic_source, rosbag_writer, mcap_writer, ros_publisher), each bound once to the setting
/// it fills (strata::ParamBinding). The settings hold the keys as the schema spells them: where
/// that differs from the option structs the cores read (the tf topics, topic names without the
/// leading slash the writers add, ring elevations as degrees text), the setting is a member of
/// its own here and the conversion to the options is done in one place each
/// (readRecordingOptions(), toMessageWriterOptions(), RecordingWriter::configureRecording()).
#pragma once

#include <strata/param_binding.h>
#include <strata/rosmsg/container_io.h>
#include <strata/rosmsg/message_writer.h>
#include <strata/rosmsg/recording_reader.h>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace strata::rosmsg {

/// The keys every recording source takes but the frame range (declareFrameRange()).
struct RecordingSettings {
  RecordingOptions options;  ///< every key but the two tf topics, with the options' defaults
  /// The schema names the tf topics without the slash of RecordingOptions' defaults; the reader
  /// compares topic names with or without it.
  std::string tfTopic = "tf", tfStaticTopic = "tf_static";
};
const ParamBinding<RecordingSettings>& recordingBinding();

/// What both writers and ros_publisher share: the REP-105 frame names and how observations are
/// written.
struct MessageWriterSettings {
  MessageWriterOptions options;  ///< frames, sweep duration, organised clouds (not the tf topics)
  /// deg: one per ring, or "lowest highest" for uniform rings; empty: rotating scans not written.
  std::string rotatingElevations;
};
/// base_frame, odom_frame, map_frame.
const ParamBinding<MessageWriterSettings>& frameNamesBinding();
/// sweep_duration, organised_clouds, rotating_elevations.
const ParamBinding<MessageWriterSettings>& observationWritingBinding();

/// The keys of both recording writers but `file` (bound by each writer with its default name)
/// and their chunk keys. Topic names as the schema shows them: the writer roots them (rootTopic()).
struct RecordingWriterSettings {
  std::vector<std::string> labels;  ///< observations written (empty: all)
  MessageWriterSettings messages;
  std::string odometryTopic = "odom", groundTruthTopic = "ground_truth";
  std::string pathTopic = "trajectory";  ///< empty: not written
  bool trajectory = true;
  std::vector<std::string> grids, plans;  ///< product names
};
const ParamBinding<RecordingWriterSettings>& recordingWriterBinding();

/// A writer's `compression` choices, named by compressionName() (in the order given).
std::vector<std::pair<std::string, ChunkCompression>> compressionChoices(
    std::initializer_list<ChunkCompression> offered);

}  // namespace strata::rosmsg
