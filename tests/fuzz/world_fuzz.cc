// Fuzzes the simulator's world loader (hw/sim/world_loader.h): a world file is JSON someone
// wrote by hand or a script generated. A world that parses is also turned into its solids and
// its people placed, the steps every simulated run takes right after loading.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hw/sim/scene.h"
#include "hw/sim/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto world = autochair::hw::sim::ParseWorld(text, "fuzz.json");
  if (!world.ok()) return 0;
  const autochair::hw::sim::Scene scene = autochair::hw::sim::BuildScene(*world);
  (void)scene;
  for (double t : {0.0, 1.5, 60.0}) (void)autochair::hw::sim::PeopleAt(*world, t);
  return 0;
}
