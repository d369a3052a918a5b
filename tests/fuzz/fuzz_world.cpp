// Fuzz target: a `.world` file (sim_world/world_parser.h: parseWorld, on the buffer), then what
// sim_robot does with a world it accepted: sample every route's positions and build the ray
// casting scene. Documented rejection: sim_world::WorldFormatError (a strata::DataError).
#include "sim_world/route.h"
#include "sim_world/scene.h"
#include "sim_world/world_parser.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace strata::sim_world;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    World world = parseWorld(text, "fuzz.world");
    for (const auto& route : world.routes) (void)samplePositions(route);
    const Scene scene(std::move(world));
  } catch (const WorldFormatError&) {
  }
  return 0;
}
