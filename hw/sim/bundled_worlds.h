#pragma once

#include <string>
#include <vector>

#include "hw/sim/world.h"
#include "nav/core/status.h"

namespace autochair::hw::sim {

// The worlds compiled into the binary from hw/sim/worlds/*.json, by file name without ".json",
// sorted: "apartment", "doors", "office".
std::vector<std::string> BundledWorldNames();

// Parses the bundled world `name` ("office"). An unknown name is a Status with code
// "world_not_found" that lists the bundled names; errors inside a world name it as
// "worlds/office.json".
nav::Result<World> LoadBundledWorld(const std::string& name);

// What a command line or config accepts: a bundled world's name first, else a path to a world
// file. Neither is "world_not_found".
nav::Result<World> LoadWorld(const std::string& name_or_path);

}  // namespace autochair::hw::sim
