#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "nav/core/embedded_file.h"
#include "nav/core/status.h"

namespace autochair::maps {

// One numbered SQL migration, e.g. migrations/0003_zones.sql is version 3.
struct Migration {
  int version = 0;
  std::string name;  // file name
  std::string sql;
};

// Orders the files by the number in their name and checks that they run 1, 2, ... N with no
// gap or duplicate; an error names the offending file.
nav::Result<std::vector<Migration>> MigrationsFromFiles(
    const std::vector<embedded::EmbeddedFile>& files);

// The migrations compiled into this binary from migrations/.
const std::vector<Migration>& BundledMigrations();

}  // namespace autochair::maps
