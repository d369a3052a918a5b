// Fuzz target: a slam6D `.frames` file (scan_import/uos_format.h: readUosFramesLast) and the
// pose made of its last matrix (frame_conversion.h: poseFromTdtkMatrix). Documented rejection:
// strata::DataError.
#include "fuzz_input.h"
#include "scan_import/frame_conversion.h"
#include "scan_import/uos_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static strata::fuzz::InputFile file("scan000.frames");
  const std::string& path = file.write(data, size);
  try {
    const auto matrix = strata::scan_import::readUosFramesLast(path);
    (void)strata::scan_import::poseFromTdtkMatrix(matrix, 0.01);
  } catch (const strata::DataError&) {
  }
  return 0;
}
