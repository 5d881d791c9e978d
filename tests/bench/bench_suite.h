#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "nav/core/status.h"
#include "server/config/config.h"

namespace autochair::bench {

// What a suite is given: the effective config, the seed and its own options
// (`--world W --world W2 --frames 100` arrive as {"world": [W, W2], "frames": ["100"]}).
struct BenchContext {
  server::Config config;
  std::uint64_t seed = 1;
  std::map<std::string, std::vector<std::string>> options;

  // The single value of an option, or `fallback` when absent.
  std::string Get(const std::string& key, const std::string& fallback) const;
  std::vector<std::string> GetAll(const std::string& key) const;
  // A number option; an unparsable or out-of-range value is an error naming the flag.
  nav::Result<double> GetNumber(const std::string& key, double fallback, double min,
                                double max) const;
};

// What a suite measured. Metric names are contracts fixed by the issue that adds the suite.
struct BenchReport {
  std::vector<std::pair<std::string, double>> metrics;  // in print order
  nlohmann::json cases = nlohmann::json::array();       // one object per case, suite-defined
  std::string table;  // extra human-readable output printed before the metrics (may be empty)

  void Add(const std::string& name, double value) { metrics.emplace_back(name, value); }
};

struct SuiteInfo {
  std::string name;
  std::string summary;
  // The options the suite accepts beyond --json/--config/--seed, with help text.
  std::vector<std::pair<std::string, std::string>> options;
  std::function<nav::Result<BenchReport>(const BenchContext&)> run;
};

// Every suite, in the order `--help` lists them.
const std::vector<SuiteInfo>& AllSuites();

// {"suite": NAME, "metrics": {NAME: NUMBER, ...}, "cases": [...]}.
nlohmann::json ReportToJson(const std::string& suite, const BenchReport& report);
// A readable table of the metrics.
std::string FormatReport(const std::string& suite, const BenchReport& report);

// Median of the samples (the mean of the middle two for an even count); 0 for none.
double Median(std::vector<double> samples);
// The p-th percentile (0..100) by nearest rank; 0 for none.
double Percentile(std::vector<double> samples, double p);

// Suites, one per file (tests/bench/*_suite.cc).
SuiteInfo RuntimeSuite();
SuiteInfo SimSuite();
SuiteInfo PerceptionSuite();
SuiteInfo PlanSuite();
SuiteInfo NavSuite();
SuiteInfo DoorsSuite();
SuiteInfo ServerSuite();
SuiteInfo SlamSuite();

}  // namespace autochair::bench
