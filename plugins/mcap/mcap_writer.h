/// @file mcap_writer.h
/// `mcap_writer`: frames into an MCAP file of the ros2 profile (what is written: rosmsg's
/// recording_writer.h; how: McapSink, mcap_file_writer.h). Grids are not written to MCAP (the
/// ROS 1 writer converts them with MRPT's ros1bridge, which has no ROS 2 counterpart here).
#pragma once

#include "mcap_file_writer.h"

#include <strata/param_binding.h>
#include <strata/rosmsg/recording_settings.h>
#include <strata/rosmsg/recording_writer.h>

#include <cstddef>
#include <string>

namespace strata::mcap {

/// Everything mcap_writer reads.
struct McapWriterSettings {
  std::string file = "frames.mcap";  ///< in the instance's output folder
  rosmsg::RecordingWriterSettings recording;
  rosmsg::ChunkCompression compression = rosmsg::ChunkCompression::Zstd;
  std::size_t chunkKiB = 1024;  ///< uncompressed chunk size at which a chunk is closed
};

class McapWriter : public rosmsg::RecordingWriter {
 public:
  static const ParamBinding<McapWriterSettings>& settings();
  static ParamSchema schema() {
    ParamSchema s;
    settings().declare(s);
    return s;
  }

  void configure(const Params& params) override {
    const McapWriterSettings set = settings().read(params);
    configureRecording(params.instance(), set.file, set.recording);
    compression_ = set.compression;
    chunkBytes_ = set.chunkKiB * 1024u;
  }

 protected:
  std::unique_ptr<rosmsg::MessageSink> openSink(const std::string& path) override {
    return std::make_unique<McapSink>(path, compression_, chunkBytes_);
  }

 private:
  rosmsg::ChunkCompression compression_ = rosmsg::ChunkCompression::Zstd;
  std::size_t chunkBytes_ = 1 << 20;
};

}  // namespace strata::mcap
