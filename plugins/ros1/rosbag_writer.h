/// @file rosbag_writer.h
/// `rosbag_writer`: frames and products into a ROS 1 bag (what is written: rosmsg's
/// recording_writer.h; how: BagSink on Debian's rosbag_storage, grids through MRPT's
/// ros1bridge).
#pragma once

#include "bag_writer.h"

#include <strata/param_binding.h>
#include <strata/rosmsg/recording_settings.h>
#include <strata/rosmsg/recording_writer.h>

#include <cstdint>
#include <string>

namespace strata::ros1 {

/// Everything rosbag_writer reads; the chunk defaults are rosbag record's.
struct RosbagWriterSettings {
  std::string file = "frames.bag";  ///< in the instance's output folder
  rosmsg::RecordingWriterSettings recording;
  rosmsg::ChunkCompression compression = rosmsg::ChunkCompression::None;
  std::uint32_t chunkKiB = 768;  ///< uncompressed chunk size at which a chunk is closed
};

class RosbagWriter : public rosmsg::RecordingWriter {
 public:
  static const ParamBinding<RosbagWriterSettings>& settings();
  static ParamSchema schema() {
    ParamSchema s;
    settings().declare(s);
    return s;
  }

  void configure(const Params& params) override {
    const RosbagWriterSettings set = settings().read(params);
    configureRecording(params.instance(), set.file, set.recording);
    compression_ = set.compression;
    chunkBytes_ = set.chunkKiB * 1024u;
  }

 protected:
  std::unique_ptr<rosmsg::MessageSink> openSink(const std::string& path) override {
    return std::make_unique<BagSink>(path, compression_, chunkBytes_);
  }

 private:
  rosmsg::ChunkCompression compression_ = rosmsg::ChunkCompression::None;
  std::uint32_t chunkBytes_ = 768 * 1024;
};

}  // namespace strata::ros1
