// Fuzz target: a PLY file, ascii or binary of either byte order (scan_import/ply_format.h:
// readPly), then what pointcloud_source does with the scan (scan_pipeline.h). Documented
// rejection: strata::DataError.
#include "fuzz_input.h"
#include "scan_import/ply_format.h"
#include "scan_pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static strata::fuzz::InputFile file("cloud.ply");
  const std::string& path = file.write(data, size);
  try {
    strata::fuzz::processScan(
        strata::scan_import::readPly(path, strata::scan_import::CloudReadOptions{}));
  } catch (const strata::DataError&) {
  }
  return 0;
}
