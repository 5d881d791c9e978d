#include "server/config/config.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "server/config/options_json.h"

namespace autochair::server {

nav::Result<Config> ParseConfig(const std::string& text, const std::string& source) {
  Config config;
  if (nav::Status s = ParseOptions(text, source, config); !s.ok()) return s;
  return config;
}

namespace {

nav::Result<std::string> ReadConfigText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return nav::Status::Error("invalid_config",
                              "cannot read config '" + path + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

nav::Result<Config> LoadConfigFile(const std::string& path) {
  auto text = ReadConfigText(path);
  if (!text.ok()) return text.status();
  return ParseConfig(*text, path);
}

nav::Result<Config> LoadConfig(const std::string& path, const nlohmann::json& overrides) {
  nlohmann::json merged = nlohmann::json::object();
  if (!path.empty()) {
    auto text = ReadConfigText(path);
    if (!text.ok()) return text.status();
    auto json = ParseJsonText(*text, path);
    if (!json.ok()) return json.status();
    Config file_config;  // checked alone first, so its errors name the file
    if (auto s = JsonOptionsReader(*json, path, "").Read(file_config); !s.ok()) return s;
    merged = std::move(json).value();
  }
  Config override_config;
  if (auto s = JsonOptionsReader(overrides, "command line", "").Read(override_config); !s.ok()) {
    return s;
  }
  merged.merge_patch(overrides);
  Config config;
  const std::string source = path.empty() ? "command line" : path + " with command-line flags";
  if (auto s = JsonOptionsReader(merged, source, "").Read(config); !s.ok()) return s;
  return config;
}

std::string ConfigToJson(const Config& config) {
  Config copy = config;  // the visitor takes fields by reference
  return JsonOptionsWriter::Write(copy).dump(2) + "\n";
}

}  // namespace autochair::server
