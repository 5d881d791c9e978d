#pragma once

#include <string>

#include "nav/core/status.h"
#include "nav/slam/carmen_log.h"

namespace autochair::nav::slam::testing {

// Reads a CARMEN log file (gzip or plain) and parses it; errors name the path.
Result<CarmenLog> LoadCarmenLogFile(const std::string& path);

}  // namespace autochair::nav::slam::testing
