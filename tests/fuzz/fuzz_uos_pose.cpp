// Fuzz target: a uos `.pose` file (scan_import/uos_format.h: readUosPose) and the pose made of
// it (frame_conversion.h: poseFromTdtk). Documented rejection: strata::DataError.
#include "fuzz_input.h"
#include "scan_import/frame_conversion.h"
#include "scan_import/uos_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static strata::fuzz::InputFile file("scan000.pose");
  const std::string& path = file.write(data, size);
  try {
    const auto pose = strata::scan_import::readUosPose(path);
    (void)strata::scan_import::poseFromTdtk(pose.position, pose.anglesDeg, 0.01);
  } catch (const strata::DataError&) {
  }
  return 0;
}
