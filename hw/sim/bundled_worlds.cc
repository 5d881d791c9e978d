#include "hw/sim/bundled_worlds.h"

#include <algorithm>
#include <filesystem>
#include <string_view>

#include "hw/sim/world_loader.h"
#include "nav/core/embedded_file.h"

namespace autochair::embedded {
const std::vector<EmbeddedFile>& worlds();
}

namespace autochair::hw::sim {
namespace {

constexpr std::string_view kExtension = ".json";

// The embedded file of the bundled world `name`, or nullptr.
const embedded::EmbeddedFile* FindBundled(const std::string& name) {
  for (const embedded::EmbeddedFile& f : embedded::worlds()) {
    if (f.name.size() == name.size() + kExtension.size() && f.name.starts_with(name) &&
        f.name.ends_with(kExtension)) {
      return &f;
    }
  }
  return nullptr;
}

std::string NameList() {
  std::string list;
  for (const std::string& n : BundledWorldNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

}  // namespace

std::vector<std::string> BundledWorldNames() {
  std::vector<std::string> names;
  for (const embedded::EmbeddedFile& f : embedded::worlds()) {
    if (f.name.ends_with(kExtension)) {
      names.emplace_back(f.name.substr(0, f.name.size() - kExtension.size()));
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

nav::Result<World> LoadBundledWorld(const std::string& name) {
  const embedded::EmbeddedFile* f = FindBundled(name);
  if (f == nullptr) {
    return nav::Status::Error("world_not_found", "no bundled world named \"" + name +
                                                     "\" (bundled worlds: " + NameList() + ")");
  }
  return ParseWorld(std::string(f->contents), "worlds/" + std::string(f->name));
}

nav::Result<World> LoadWorld(const std::string& name_or_path) {
  if (FindBundled(name_or_path) != nullptr) return LoadBundledWorld(name_or_path);
  std::error_code ec;
  if (!std::filesystem::exists(name_or_path, ec)) {
    return nav::Status::Error("world_not_found", "\"" + name_or_path +
                                                     "\" is neither a bundled world (" +
                                                     NameList() + ") nor a world file");
  }
  return LoadWorldFile(name_or_path);
}

}  // namespace autochair::hw::sim
