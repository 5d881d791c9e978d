#pragma once

#include <string>
#include <vector>

namespace autochair::lint {

struct SourceFile {
  std::string path;  // relative to the source root, e.g. "nav/costmap/layer.cc"
  std::string contents;
};

// Checks every #include against the design's dependency table (../shared/DESIGN.md):
// which folders a folder may include, and which outside headers nav/ must never see
// (Beast, Asio, SQLite, devices, threads, files). Returns one line per violation,
// "nav/core/x.h:3: includes <sqlite3.h>: nav/ must not use SQLite"; empty when clean.
std::vector<std::string> CheckLayering(const std::vector<SourceFile>& files);

// Reads every C++ source under root's code folders.
std::vector<SourceFile> ReadSourceTree(const std::string& root);

}  // namespace autochair::lint
