#include "maps/migration.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace autochair::embedded {
const std::vector<EmbeddedFile>& migrations();
}

namespace autochair::maps {

nav::Result<std::vector<Migration>> MigrationsFromFiles(
    const std::vector<embedded::EmbeddedFile>& files) {
  std::vector<Migration> out;
  for (const auto& f : files) {
    const std::string name(f.name);
    std::size_t digits = 0;
    while (digits < name.size() && std::isdigit(static_cast<unsigned char>(name[digits]))) {
      ++digits;
    }
    if (digits == 0 || digits > 6 || name.size() < 4 || name.substr(name.size() - 4) != ".sql") {
      return nav::Status::Error("bad_migration",
                                "migration '" + name + "': name must be NNNN_description.sql");
    }
    out.push_back({std::atoi(name.substr(0, digits).c_str()), name, std::string(f.contents)});
  }
  std::sort(out.begin(), out.end(),
            [](const Migration& a, const Migration& b) { return a.version < b.version; });
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i].version != static_cast<int>(i) + 1) {
      return nav::Status::Error("bad_migration", "migration '" + out[i].name +
                                                     "': expected number " + std::to_string(i + 1));
    }
  }
  return out;
}

const std::vector<Migration>& BundledMigrations() {
  static const std::vector<Migration> migrations = [] {
    auto r = MigrationsFromFiles(embedded::migrations());
    // The build embeds migrations/ as it is; a bad file name is a build mistake.
    if (!r.ok()) std::abort();
    return std::move(r).value();
  }();
  return migrations;
}

}  // namespace autochair::maps
