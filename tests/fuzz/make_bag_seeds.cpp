// Seeds of fuzz_bag: the seed recording (recording_seeds.h) written by rosbag_writer's sink
// (rosbag_storage) with each chunk compression, and a cut slice of every bag the generated
// worlds have (datasets/worlds/generated/*.bag, when generate_rawlogs.sh made them).
//   strata_fuzz_bag_seeds <generated dir> <output dir>
#include "recording_seeds.h"
#include "ros1/bag_writer.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: strata_fuzz_bag_seeds <generated dir> <output dir>\n";
    return 2;
  }
  const fs::path generated = argv[1], out = argv[2];
  try {
    fs::remove_all(out);
    fs::create_directories(out);
    using strata::rosmsg::ChunkCompression;
    for (const auto c : {ChunkCompression::None, ChunkCompression::Bz2, ChunkCompression::Lz4}) {
      strata::ros1::BagSink sink(
          (out / (std::string("drive_") + strata::rosmsg::compressionName(c) + ".bag")).string(), c,
          8192);
      strata::fuzz::writeSeedRecording(sink, 4);
    }
    std::size_t slices = 0;
    if (fs::is_directory(generated))
      for (const auto& f : fs::directory_iterator(generated))
        if (f.path().extension() == ".bag")
          slices += strata::fuzz::writeSlice(
              f.path(), out / (f.path().stem().string() + "_head.bag"), 64 * 1024);
    if (slices == 0)
      std::cout << "strata_fuzz_bag_seeds: no bag in " << generated.string()
                << " (generate_rawlogs.sh makes them), no slice of one\n";
  } catch (const std::exception& e) {
    std::cerr << "strata_fuzz_bag_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
