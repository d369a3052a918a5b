// Seeds of fuzz_mcap: the seed recording (recording_seeds.h) written by mcap_writer's sink (what
// `strata convert` writes) with each chunk compression.
//   strata_fuzz_mcap_seeds <output dir>
#include "mcap/mcap_file_writer.h"
#include "recording_seeds.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: strata_fuzz_mcap_seeds <output dir>\n";
    return 2;
  }
  const fs::path out = argv[1];
  try {
    fs::remove_all(out);
    fs::create_directories(out);
    using strata::rosmsg::ChunkCompression;
    for (const auto c : {ChunkCompression::None, ChunkCompression::Lz4, ChunkCompression::Zstd}) {
      strata::mcap::McapSink sink(
          (out / (std::string("drive_") + strata::rosmsg::compressionName(c) + ".mcap")).string(),
          c, 8192);
      strata::fuzz::writeSeedRecording(sink, 4);
    }
  } catch (const std::exception& e) {
    std::cerr << "strata_fuzz_mcap_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
