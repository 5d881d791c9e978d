// autochair-bench SUITE [--json FILE] [--config FILE] [--seed N] [suite options]
// Runs one benchmark suite, prints a readable table and optionally writes the JSON report.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "nav/core/log.h"
#include "server/config/config.h"
#include "tests/bench/bench_suite.h"

namespace autochair::bench {
namespace {

void PrintUsage(std::ostream& out) {
  out << "Usage: autochair-bench SUITE [--json FILE] [--config FILE] [--seed N] [options]\n\n"
         "Suites:\n";
  for (const auto& s : AllSuites()) {
    out << "  " << s.name << ": " << s.summary << "\n";
    for (const auto& [key, help] : s.options) out << "      --" << key << "  " << help << "\n";
  }
}

int Fail(const std::string& message) {
  std::cerr << "autochair-bench: " << message << "\n";
  return 2;
}

// Writes the report next to its final name and renames it, so a reader never sees half a file.
bool WriteAtomically(const std::string& path, const std::string& text, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out || !(out << text) || !out.flush()) {
      *error = "cannot write '" + tmp + "': " + std::strerror(errno);
      std::remove(tmp.c_str());
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    *error = "cannot write '" + path + "': " + ec.message();
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

int Main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    PrintUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  const SuiteInfo* suite = nullptr;
  for (const auto& s : AllSuites()) {
    if (s.name == name) suite = &s;
  }
  if (!suite) return Fail("unknown suite '" + name + "' (see --help)");

  std::set<std::string> allowed;
  for (const auto& o : suite->options) allowed.insert(o.first);
  std::string json_path, config_path;
  BenchContext ctx;
  for (int i = 2; i < argc; ++i) {
    std::string flag = argv[i];
    if (flag.rfind("--", 0) != 0) return Fail("expected a --flag, got '" + flag + "'");
    flag = flag.substr(2);
    if (i + 1 >= argc) return Fail("--" + flag + " needs a value");
    const std::string value = argv[++i];
    if (flag == "json") {
      json_path = value;
    } else if (flag == "config") {
      config_path = value;
    } else if (flag == "seed") {
      char* end = nullptr;
      ctx.seed = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || *end) return Fail("--seed: '" + value + "' is not a whole number");
    } else if (allowed.count(flag)) {
      ctx.options[flag].push_back(value);
    } else {
      return Fail("suite " + name + " has no option --" + flag + " (see --help)");
    }
  }
  auto config = server::LoadConfig(config_path, nlohmann::json::object());
  if (!config.ok()) return Fail(config.status().message());
  ctx.config = *config;
  nav::SetMinLogLevel(nav::LogLevel::kWarning);  // suites are quiet; the table is the output

  auto report = suite->run(ctx);
  if (!report.ok()) return Fail(report.status().message());
  std::cout << FormatReport(name, *report);
  if (!json_path.empty()) {
    std::string error;
    if (!WriteAtomically(json_path, ReportToJson(name, *report).dump(2) + "\n", &error)) {
      return Fail(error);
    }
  }
  return 0;
}

}  // namespace
}  // namespace autochair::bench

int main(int argc, char** argv) { return autochair::bench::Main(argc, argv); }
