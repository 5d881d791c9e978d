#pragma once

#include <string>

#include "nav/core/status.h"

namespace autochair::server {

// Makes sure the data folder exists and can be written: creates it (and its parents) when
// absent, and checks writability by creating and removing a probe file. An error says which
// folder and why; on error nothing is left behind that was not there before.
nav::Status PrepareDataDir(const std::string& path);

}  // namespace autochair::server
