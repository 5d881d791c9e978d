#pragma once

#include <string_view>
#include <vector>

namespace autochair::embedded {

// A file compiled into the binary by cmake/Embed.cmake.
struct EmbeddedFile {
  std::string_view name;      // file name without folders, e.g. "office.json"
  std::string_view contents;  // the bytes, exactly as in the source tree
};

}  // namespace autochair::embedded
