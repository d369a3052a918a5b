#include "rosbag_writer.h"

namespace strata::ros1 {

const ParamBinding<RosbagWriterSettings>& RosbagWriter::settings() {
  using S = RosbagWriterSettings;
  using C = rosmsg::ChunkCompression;
  static const auto b =
      ParamBinding<S>()
          .string("file", &S::file)
          .describe("file to write, relative to the instance's output folder")
          .group(&S::recording, rosmsg::recordingWriterBinding())
          .choice("compression", &S::compression,
                  rosmsg::compressionChoices({C::None, C::Bz2, C::Lz4}))
          .describe("chunk compression (rosbag record's default is none)")
          .integer("chunk_size", &S::chunkKiB)
          .unitIs("KiB")
          .range(1, 1 << 20)
          .describe("uncompressed chunk size at which a chunk is closed (rosbag's default: 768)");
  return b;
}

}  // namespace strata::ros1
