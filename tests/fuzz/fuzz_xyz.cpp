// Fuzz target: an xyz text / OctoMap scan-graph file (scan_import/xyz_format.h: XyzReader),
// then what pointcloud_source does with each scan (scan_pipeline.h). Documented rejection:
// strata::DataError.
#include "fuzz_input.h"
#include "scan_import/xyz_format.h"
#include "scan_pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static strata::fuzz::InputFile file("scan.xyz");
  const std::string& path = file.write(data, size);
  strata::scan_import::XyzOptions options;
  options.intensityColumn = size % 2 ? 4 : 0;
  try {
    strata::scan_import::XyzReader reader(path, options);
    strata::scan_import::XyzChunk chunk;
    while (reader.next(chunk)) strata::fuzz::processScan(chunk.data);
  } catch (const strata::DataError&) {
  }
  return 0;
}
