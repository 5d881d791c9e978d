#include "tests/lint/layering.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace autochair::lint {
namespace {

// The module a path belongs to: "nav/<sub>" inside nav/, else the top folder.
std::string ModuleOf(const std::string& path) {
  const auto slash = path.find('/');
  const std::string top = path.substr(0, slash);
  if (top != "nav" || slash == std::string::npos) return top;
  const auto next = path.find('/', slash + 1);
  return next == std::string::npos ? top : path.substr(0, next);
}

// Internal modules each module may include (itself always). "*" = anything.
const std::map<std::string, std::set<std::string>>& AllowedInternal() {
  static const std::map<std::string, std::set<std::string>> table = {
      {"nav/core", {}},
      {"nav/perception", {"nav/core"}},
      {"nav/slam", {"nav/core"}},
      {"nav/costmap", {"nav/core"}},
      {"nav/planning", {"nav/core", "nav/costmap"}},
      {"nav/doors", {"nav/core", "nav/perception"}},
      {"nav/executive",
       {"nav/core", "nav/perception", "nav/slam", "nav/costmap", "nav/planning", "nav/doors"}},
      {"hw", {"nav/core"}},
      {"maps", {"nav/core"}},
      {"server", {"*"}},
      {"tests", {"*"}},
  };
  return table;
}

struct ForbiddenHeader {
  std::string prefix;  // matched against the start of the include path
  std::string what;
};

// Headers nav/ never includes: the stack is pure functions and plain classes.
const std::vector<ForbiddenHeader>& ForbiddenInNav() {
  static const std::vector<ForbiddenHeader> list = {
      {"boost/beast", "Beast"},
      {"boost/asio", "Asio"},
      {"sqlite3.h", "SQLite"},
      {"linux/", "device headers"},
      {"termios.h", "device headers"},
      {"pty.h", "device headers"},
      {"sys/ioctl.h", "device headers"},
      {"libusb", "device headers"},
      {"OpenNI", "device headers"},
      {"libfreenect", "device headers"},
      {"sys/socket.h", "sockets"},
      {"netinet/", "sockets"},
      {"thread", "threads"},
      {"fstream", "files"},
  };
  return list;
}

// Outside libraries each nav module may not use (the table's "may use" column).
const std::map<std::string, std::vector<ForbiddenHeader>>& ForbiddenLibraries() {
  static const ForbiddenHeader pcl{"pcl/", "PCL"}, cv{"opencv", "OpenCV"},
      octomap{"octomap/", "OctoMap"};
  static const std::map<std::string, std::vector<ForbiddenHeader>> table = {
      {"nav/core", {pcl, cv, octomap}},
      {"nav/perception", {cv}},
      {"nav/slam", {pcl, octomap}},
      {"nav/costmap", {pcl, cv, octomap}},
      {"nav/planning", {pcl, cv, octomap}},
      {"nav/doors", {cv, octomap}},
      {"maps", {{"boost/beast", "Beast"}, {"boost/asio", "Asio"}}},
  };
  return table;
}

bool IsInternal(const std::string& include) {
  for (const char* top : {"nav/", "hw/", "maps/", "server/", "tests/"}) {
    if (include.rfind(top, 0) == 0) return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> CheckLayering(const std::vector<SourceFile>& files) {
  static const std::regex include_re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<std::string> problems;
  for (const SourceFile& file : files) {
    const std::string module = ModuleOf(file.path);
    const bool in_nav = module.rfind("nav", 0) == 0;
    std::istringstream lines(file.contents);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string header = m[2];
      const std::string where = file.path + ":" + std::to_string(number) + ": includes " +
                                (m[1] == "<" ? "<" + header + ">" : "\"" + header + "\"") + ": ";
      if (IsInternal(header)) {
        const std::string target = ModuleOf(header);
        auto it = AllowedInternal().find(module);
        if (target == module || (it != AllowedInternal().end() &&
                                 (it->second.count("*") || it->second.count(target)))) {
          continue;
        }
        problems.push_back(where + module + "/ may not depend on " + target + "/");
        continue;
      }
      if (in_nav) {
        for (const auto& f : ForbiddenInNav()) {
          if (header.rfind(f.prefix, 0) == 0) {
            problems.push_back(where + "nav/ must not use " + f.what);
          }
        }
      }
      if (auto it = ForbiddenLibraries().find(module); it != ForbiddenLibraries().end()) {
        for (const auto& f : it->second) {
          if (header.rfind(f.prefix, 0) == 0) {
            problems.push_back(where + module + "/ may not use " + f.what);
          }
        }
      }
    }
  }
  return problems;
}

std::vector<SourceFile> ReadSourceTree(const std::string& root) {
  namespace fs = std::filesystem;
  std::vector<SourceFile> files;
  for (const char* top : {"nav", "hw", "maps", "server", "tests"}) {
    const fs::path dir = fs::path(root) / top;
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cc" && ext != ".hpp")) continue;
      std::ifstream in(entry.path());
      std::ostringstream text;
      text << in.rdbuf();
      files.push_back({fs::relative(entry.path(), root).string(), text.str()});
    }
  }
  return files;
}

}  // namespace autochair::lint
