#pragma once

#include <nlohmann/json.hpp>

#include "maps/map_store.h"
#include "nav/core/grid.h"
#include "nav/core/status.h"

namespace autochair::server::api {

// Applies the caregiver's edit operations to a copy of a map, in order:
//   {"shape": "cells",     "value": V, "cells": [[col, row], ...]}          grid indices
//   {"shape": "line",      "value": V, "from": [x, y], "to": [x, y], "width_m": w (optional)}
//   {"shape": "rectangle", "value": V, "min": [x, y], "max": [x, y]}
//   {"shape": "polygon",   "value": V, "points": [[x, y], ...]}              >= 3 corners
// with V "free", "occupied" or "unknown"; coordinates in the map frame, m. Any bad operation
// is invalid_argument naming its index, and nothing is applied.
nav::Result<nav::Grid> ApplyMapEdits(const nav::Grid& parent, const nlohmann::json& edits);

// A destination {name, pose: {x, y, yaw}} and a zone {name, kind, speed_limit, polygon} as the
// routes take them (map frame, m, rad, m/s); other keys are refused. Ids and map are left 0.
nav::Result<maps::DestinationRecord> DestinationFromJson(const nlohmann::json& j);
nav::Result<maps::ZoneRecord> ZoneFromJson(const nlohmann::json& j);

// The destination and zone part of an editor save, from a request body:
//   "destinations": [{"id"?, "name", "pose"}]   with an id: replaces that one; without: added
//   "zones": [{"id"?, "name", "kind", "speed_limit", "polygon"}]                  the same
//   "delete_destinations": [id, ...], "delete_zones": [id, ...]
// Absent keys change nothing. Errors are invalid_argument naming the item ("zones[1]: ...").
// The version part (parent, edits, note) is the caller's.
nav::Result<maps::MapChanges> PlaceChangesFromJson(const nlohmann::json& body);

}  // namespace autochair::server::api
