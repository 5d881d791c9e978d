#pragma once

#include <nlohmann/json.hpp>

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

}  // namespace autochair::server::api
