#include "server/app/data_dir.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace autochair::server {

namespace fs = std::filesystem;

nav::Status PrepareDataDir(const std::string& path) {
  auto fail = [&](const std::string& why) {
    return nav::Status::Error("storage_error", "data folder '" + path + "' " + why);
  };
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) return fail("exists but is not a folder");
  } else {
    fs::create_directories(path, ec);
    if (ec) return fail("cannot be created: " + ec.message());
  }
  // Root passes access(2) checks even on folders it may not write (read-only mounts), so probe.
  const std::string probe = (fs::path(path) / ".autochair-write-probe").string();
  ::unlink(probe.c_str());  // a probe left by a crash in a previous start
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return fail(std::string("is not writable: ") + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
  return nav::Status::Ok();
}

}  // namespace autochair::server
