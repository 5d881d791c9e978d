#include "server/api/metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace autochair::server::api {
namespace {

std::string Escape(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

std::string Number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

}  // namespace

std::string MetricsRegistry::LabelText(const Labels& labels) {
  if (labels.empty()) return "";
  std::string out = "{";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    out += (i ? "," : "") + labels[i].first + "=\"" + Escape(labels[i].second) + "\"";
  }
  return out + "}";
}

void MetricsRegistry::Describe(const std::string& name, const std::string& type,
                               const std::string& help) {
  std::lock_guard<std::mutex> lock(mutex_);
  Family& f = families_[name];
  f.type = type;
  f.help = help;
}

void MetricsRegistry::Add(const std::string& name, const Labels& labels, double delta) {
  const std::string key = LabelText(labels);
  std::lock_guard<std::mutex> lock(mutex_);
  families_[name].series[key] += delta;
}

void MetricsRegistry::Set(const std::string& name, const Labels& labels, double value) {
  const std::string key = LabelText(labels);
  std::lock_guard<std::mutex> lock(mutex_);
  families_[name].series[key] = value;
}

double MetricsRegistry::Get(const std::string& name, const Labels& labels) const {
  const std::string key = LabelText(labels);
  std::lock_guard<std::mutex> lock(mutex_);
  auto f = families_.find(name);
  if (f == families_.end()) return 0.0;
  auto s = f->second.series.find(key);
  return s == f->second.series.end() ? 0.0 : s->second;
}

std::string MetricsRegistry::Render() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out;
  for (const auto& [name, f] : families_) {
    if (!f.help.empty()) out += "# HELP " + name + " " + f.help + "\n";
    out += "# TYPE " + name + " " + f.type + "\n";
    for (const auto& [labels, value] : f.series) out += name + labels + " " + Number(value) + "\n";
  }
  return out;
}

void LatencyWindow::Add(double ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (samples_.size() < capacity_) {
    samples_.push_back(ms);
  } else {
    samples_[next_] = ms;
    next_ = (next_ + 1) % capacity_;
  }
}

double LatencyWindow::Quantile(double q) const {
  std::vector<double> copy;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    copy = samples_;
  }
  if (copy.empty()) return 0.0;
  const std::size_t k = std::min(copy.size() - 1, static_cast<std::size_t>(q * copy.size()));
  std::nth_element(copy.begin(), copy.begin() + static_cast<long>(k), copy.end());
  return copy[k];
}

}  // namespace autochair::server::api
