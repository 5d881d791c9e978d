#pragma once

#include <string>
#include <vector>

namespace autochair::server {

// autochaird's command line, parsed. Exit codes: 0 ok, 1 the server could not start or failed,
// 2 bad command line or config.
int RunAutochaird(const std::vector<std::string>& args);

}  // namespace autochair::server
