// Fuzz target: a uos `.3d` scan file (scan_import/uos_format.h: readUosScan), then what
// uos_source does with the scan (scan_pipeline.h). Documented rejection: strata::DataError.
#include "fuzz_input.h"
#include "scan_import/uos_format.h"
#include "scan_pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static strata::fuzz::InputFile file("scan000.3d");
  const std::string& path = file.write(data, size);
  strata::scan_import::UosReadOptions options;
  options.intensityColumn = size % 2 ? 4 : 0;  // both layouts: x y z, and x y z intensity
  try {
    strata::fuzz::processScan(strata::scan_import::readUosScan(path, options));
  } catch (const strata::DataError&) {
  }
  return 0;
}
