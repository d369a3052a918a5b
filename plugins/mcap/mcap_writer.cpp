#include "mcap_writer.h"

namespace strata::mcap {

const ParamBinding<McapWriterSettings>& McapWriter::settings() {
  using S = McapWriterSettings;
  using C = rosmsg::ChunkCompression;
  static const auto b = ParamBinding<S>()
                            .string("file", &S::file)
                            .describe("file to write, relative to the instance's output folder")
                            .group(&S::recording, rosmsg::recordingWriterBinding())
                            .choice("compression", &S::compression,
                                    rosmsg::compressionChoices({C::None, C::Lz4, C::Zstd}))
                            .describe("chunk compression")
                            .integer("chunk_size", &S::chunkKiB)
                            .unitIs("KiB")
                            .range(1, 1 << 20)
                            .describe("uncompressed chunk size at which a chunk is closed");
  return b;
}

}  // namespace strata::mcap
