// Fuzz target: a PCD file, ascii, binary or binary_compressed (LZF) (scan_import/pcd_format.h:
// readPcd), then what pointcloud_source does with the scan (scan_pipeline.h). Documented
// rejection: strata::DataError.
#include "fuzz_input.h"
#include "scan_import/pcd_format.h"
#include "scan_pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static strata::fuzz::InputFile file("cloud.pcd");
  const std::string& path = file.write(data, size);
  try {
    strata::fuzz::processScan(
        strata::scan_import::readPcd(path, strata::scan_import::CloudReadOptions{}));
  } catch (const strata::DataError&) {
  }
  return 0;
}
