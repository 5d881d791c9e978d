#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace autochair::server::api {

// Counters and gauges with labels, rendered in the Prometheus text format. Thread-safe.
// Names follow Prometheus conventions: autochair_<what>_<unit>[_total].
class MetricsRegistry {
 public:
  using Labels = std::vector<std::pair<std::string, std::string>>;

  // Declares a metric (HELP and TYPE lines); uses of undeclared names are declared "untyped".
  void Describe(const std::string& name, const std::string& type, const std::string& help);
  void Add(const std::string& name, const Labels& labels, double delta = 1.0);
  void Set(const std::string& name, const Labels& labels, double value);
  double Get(const std::string& name, const Labels& labels) const;

  std::string Render() const;

 private:
  struct Family {
    std::string type = "untyped";
    std::string help;
    std::map<std::string, double> series;  // rendered label set -> value
  };
  static std::string LabelText(const Labels& labels);

  mutable std::mutex mutex_;
  std::map<std::string, Family> families_;
};

// A bounded set of latency samples (ms) for summaries: the newest `capacity` are kept.
class LatencyWindow {
 public:
  explicit LatencyWindow(std::size_t capacity = 1024) : capacity_(capacity) {}
  void Add(double ms);
  // Quantile 0..1 of the kept samples (0 when none).
  double Quantile(double q) const;

 private:
  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::vector<double> samples_;
  std::size_t next_ = 0;
};

}  // namespace autochair::server::api
