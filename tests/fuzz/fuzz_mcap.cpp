// Fuzz target: an MCAP file (mcap/mcap_reader.h, on the memory buffer: chunks uncompressed, lz4
// or zstd, schemas, channels, the summary and its indexes), described and read to its end
// through the recording core as mcap_source does (recording_target.h).
#include "mcap/mcap_reader.h"
#include "recording_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  strata::fuzz::readRecording(data, size, [](const std::uint8_t* d, std::size_t n) {
    return std::make_unique<strata::mcap::McapReader>(strata::rosmsg::ByteInput::memory(d, n));
  });
  return 0;
}
