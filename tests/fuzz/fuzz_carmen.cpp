// Fuzz target: a CARMEN log, plain, gzip or bzip2 (carmen_source/carmen_frames.h:
// CarmenFrameReader over carmen_reader.h), read to its end as carmen_source does: every
// laser line becomes an MRPT scan and a frame. Documented rejection: strata::DataError.
#include "carmen_source/carmen_frames.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static strata::fuzz::InputFile file("log.clf");
  const std::string& path = file.write(data, size);
  using namespace strata::carmen_source;
  CarmenFrameOptions options;
  options.timestamps = size % 2 ? TimestampSource::Logger : TimestampSource::Ipc;
  try {
    CarmenFrameReader reader(path, options);
    strata::Frame frame;
    while (reader.next(frame)) (void)reader.expectedFrames();
    (void)noReturnHint(reader.stats(), options.scan.maxRange);
  } catch (const strata::DataError&) {
  }
  return 0;
}
