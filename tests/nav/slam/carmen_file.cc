#include "tests/nav/slam/carmen_file.h"

#include <fstream>
#include <sstream>

namespace autochair::nav::slam::testing {

Result<CarmenLog> LoadCarmenLogFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("not_found", path + ": cannot open the log");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return Status::Error("bad_log", path + ": read error");
  return ParseCarmenLog(bytes.str(), path);
}

}  // namespace autochair::nav::slam::testing
