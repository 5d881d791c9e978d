#pragma once

#include <concepts>

#include "nav/core/status.h"

namespace autochair::nav {

// Every module's options are a plain struct with defaults and a `VisitFields` template that
// names each key once, with a one-line comment (units included) and its limits. Visitors
// outside nav/ turn that into JSON parsing with precise errors, `--print-config`, and docs:
//
//   struct FooOptions {
//     double max_speed = 1.0;
//     int decimation = 4;
//     template <class V> void VisitFields(V& v) {
//       v.Field("max_speed", max_speed, "top speed, m/s", Range{0.1, 2.0});
//       v.OneOf("decimation", decimation, "image decimation factor", {1, 2, 4});
//     }
//     Status Validate() const;  // optional: combinations of fields, checked after parsing
//   };
//
// The visitor interface (duck typed):
//   Field(key, double|int&, doc, Range)   numbers, inclusive limits
//   Field(key, bool|std::string&, doc)
//   OneOf(key, int&, doc, {allowed...}); OneOf(key, std::string&, doc, {allowed...})
//   Field(key, std::vector<double>&, doc) and Field(key, std::vector<std::array<double,2>>&, doc)
//   Section(key, SubOptions&, doc)       a nested options struct

// Inclusive numeric limits of a field.
struct Range {
  double min;
  double max;
};

template <typename T>
concept HasValidate = requires(const T& t) {
  { t.Validate() } -> std::same_as<Status>;
};

// Runs Validate() when the options struct has one.
template <typename T>
Status ValidateIfAny(const T& options) {
  if constexpr (HasValidate<T>) {
    return options.Validate();
  } else {
    return Status::Ok();
  }
}

}  // namespace autochair::nav
