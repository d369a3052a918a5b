// Fuzz target: a ROS bag 2.0 (ros1/bag_reader.h, on the memory buffer: chunks uncompressed, bz2
// or lz4, the index section, connection records), described and read to its end through the
// recording core as rosbag_source does (recording_target.h).
#include "recording_target.h"
#include "ros1/bag_reader.h"
#include "ros1/ros1_types.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::readRecording(data, size, [](const std::uint8_t* d, std::size_t n) {
    return std::make_unique<strata::ros1::BagReader>(strata::rosmsg::ByteInput::memory(d, n),
                                                     strata::ros1::decodedMd5);
  });
  return 0;
}
