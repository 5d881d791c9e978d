#include "tests/bench/bench_suite.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace autochair::bench {

std::string BenchContext::Get(const std::string& key, const std::string& fallback) const {
  auto it = options.find(key);
  return it == options.end() || it->second.empty() ? fallback : it->second.back();
}

std::vector<std::string> BenchContext::GetAll(const std::string& key) const {
  auto it = options.find(key);
  return it == options.end() ? std::vector<std::string>{} : it->second;
}

nav::Result<double> BenchContext::GetNumber(const std::string& key, double fallback, double min,
                                            double max) const {
  auto it = options.find(key);
  if (it == options.end() || it->second.empty()) return fallback;
  const std::string& text = it->second.back();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    return nav::Status::Error("bad_option", "--" + key + ": '" + text + "' is not a number");
  }
  if (v < min || v > max) {
    std::ostringstream msg;
    msg << "--" << key << ": " << v << " is outside [" << min << ", " << max << "]";
    return nav::Status::Error("bad_option", msg.str());
  }
  return v;
}

const std::vector<SuiteInfo>& AllSuites() {
  static const std::vector<SuiteInfo> suites = {RuntimeSuite(), SimSuite(), PerceptionSuite(),
                                                PlanSuite(),    NavSuite(), DoorsSuite(),
                                                ServerSuite(),  SlamSuite()};
  return suites;
}

nlohmann::json ReportToJson(const std::string& suite, const BenchReport& report) {
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [name, value] : report.metrics) metrics[name] = value;
  return {{"suite", suite}, {"metrics", metrics}, {"cases", report.cases}};
}

std::string FormatReport(const std::string& suite, const BenchReport& report) {
  std::size_t width = 6;
  for (const auto& m : report.metrics) width = std::max(width, m.first.size());
  std::ostringstream out;
  if (!report.table.empty()) out << report.table << "\n";
  out << "suite " << suite << "\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-*s  %s\n", static_cast<int>(width), "metric", "value");
  out << line;
  for (const auto& [name, value] : report.metrics) {
    std::snprintf(line, sizeof line, "  %-*s  %.6g\n", static_cast<int>(width), name.c_str(),
                  value);
    out << line;
  }
  return out.str();
}

double Median(std::vector<double> s) {
  if (s.empty()) return 0.0;
  std::sort(s.begin(), s.end());
  const std::size_t n = s.size();
  return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

double Percentile(std::vector<double> s, double p) {
  if (s.empty()) return 0.0;
  std::sort(s.begin(), s.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(s.size()));
  const std::size_t i = static_cast<std::size_t>(std::clamp(rank, 1.0, double(s.size()))) - 1;
  return s[i];
}

}  // namespace autochair::bench
