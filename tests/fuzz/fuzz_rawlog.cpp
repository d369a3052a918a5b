// Fuzz target: an MRPT rawlog, plain or gzip (rawlog_source/rawlog_reader.h: RawlogReader),
// read to its end as rawlog_source does, with MRPT's deserialisation behind it. The grouping
// and bad-range options vary with the input so that every path of the reader is reached.
// Documented rejection: strata::DataError.
//
// MRPT's libraries are Debian's (not instrumented): libFuzzer sees no coverage inside them
// and ASan checks their memory accesses only where they call intercepted functions (memcpy,
// ...); their allocations are ASan's, everywhere. A size field MRPT allocates from is either
// checked before MRPT reads it (2D scans, labels, comments: object_checks.h) or, when too
// large, makes the allocation fail with std::bad_alloc, which the reader reports as a
// DataError. Under ASan that needs throwing_new.cpp (ASan's own operator new aborts instead of
// throwing) and run_fuzz.sh's allocator options (allocations above 256 MiB fail, as on a small
// machine).
#include "fuzz_input.h"
#include "rawlog_source/rawlog_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static strata::fuzz::InputFile file("log.rawlog");
  const std::string& path = file.write(data, size);
  using namespace strata::rawlog_source;
  RawlogReaderOptions options;
  options.grouping = static_cast<Grouping>(size % 3);
  options.badRanges = (size / 3) % 2 ? BadRangePolicy::Reject : BadRangePolicy::Invalidate;
  options.maxPendingObservations = 200;
  try {
    RawlogReader reader(path, options);
    strata::Frame frame;
    while (reader.next(frame)) (void)reader.expectedFrames();
    (void)reader.stats();
  } catch (const strata::DataError&) {
  }
  return 0;
}
