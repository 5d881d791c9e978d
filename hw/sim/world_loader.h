#pragma once

#include <string>

#include "hw/sim/world.h"
#include "nav/core/status.h"

namespace autochair::hw::sim {

// Reads a world in format autochair-world/1 (../shared/specs/world-format.md), the whole format
// and nothing else. Keys that are absent take the spec's defaults: a wall's thickness, height
// and material and every primitive's material come from "defaults"; a wall's z0 is 0; a door's
// header_height is 2.03; a leaf is hinged left, open 90 degrees into side "+", 0.04 m thick and
// wood; jambs are 0.14 m deep and 0.04 m wide.
//
// Any problem is a Status with code "invalid_world" and a message naming the source, the JSON
// path and the problem: "worlds/x.json: doors[2].left: expected [x, y]". Unknown keys, wrong
// types, non-finite numbers and values no world could mean (a negative thickness, a z range
// upside down, a door trial for a missing door) are all refused; the first one found is reported.
// Malformed JSON is reported with its byte offset.
//
// `source` only names the text in messages (a file path, "worlds/office.json").
nav::Result<World> ParseWorld(const std::string& json_text, const std::string& source);

// Reads and parses the file at `path`. A file that cannot be read is a Status with code
// "world_not_found"; one that can but is not a valid world is "invalid_world".
nav::Result<World> LoadWorldFile(const std::string& path);

}  // namespace autochair::hw::sim
