#pragma once

#include <cmath>
#include <initializer_list>
#include <string>

#include "nav/core/options.h"
#include "nav/core/status.h"

namespace autochair::nav {

// Checks every number an options struct declares in VisitFields against its Range, so that
// options built in code (not parsed from JSON, where the reader checks ranges) are refused too.
// Used by Validate() of options that must never run with nonsense (the safety gate, the local
// controller). Returns the first field out of range or not finite.
class OptionRangeChecker {
 public:
  void Field(const char* key, double& value, const char*, Range range) {
    if (!status_.ok()) return;
    if (!std::isfinite(value) || value < range.min || value > range.max) {
      status_ = Status::Error("invalid_config", std::string(key) + ": " + std::to_string(value) +
                                                    " is outside [" + std::to_string(range.min) +
                                                    ", " + std::to_string(range.max) + "]");
    }
  }
  void Field(const char* key, int& value, const char* doc, Range range) {
    double d = value;
    Field(key, d, doc, range);
  }
  // Other field kinds (bool, strings, lists, sections) carry no numeric range.
  template <class T>
  void Field(const char*, T&, const char*) {}
  template <class T, class A>
  void OneOf(const char*, T&, const char*, std::initializer_list<A>) {}
  template <class Sub>
  void Section(const char*, Sub&, const char*) {}

  const Status& status() const { return status_; }

 private:
  Status status_;
};

template <class Options>
Status CheckOptionRanges(Options options) {  // by value: VisitFields takes non-const refs
  OptionRangeChecker checker;
  options.VisitFields(checker);
  return checker.status();
}

}  // namespace autochair::nav
