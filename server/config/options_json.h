#pragma once

#include <algorithm>
#include <array>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/status.h"

namespace autochair::server {

// Fills an options struct from JSON through its VisitFields (see nav/core/options.h). Keys that
// are absent keep their defaults; unknown keys, wrong types and values out of range are errors
// whose message names the source and the JSON path: "cfg.json: runtime.control_hz: 500 is
// outside [1, 100]". Stops at the first error.
class JsonOptionsReader {
 public:
  JsonOptionsReader(const nlohmann::json& json, std::string source, std::string path)
      : json_(json), source_(std::move(source)), path_(std::move(path)) {}

  template <typename Options>
  nav::Status Read(Options& options) {
    if (!json_.is_object()) {
      Fail(path_, "expected an object");
      return status_;
    }
    options.VisitFields(*this);
    if (!status_.ok()) return status_;
    for (const auto& [key, value] : json_.items()) {
      if (!known_.count(key)) {
        std::string known;
        for (const auto& k : order_) known += (known.empty() ? "" : ", ") + k;
        Fail(Join(key), "unknown key (known keys: " + known + ")");
        return status_;
      }
    }
    if (nav::Status s = nav::ValidateIfAny(options); !s.ok()) {
      return nav::Status::Error("invalid_config", Prefix(path_) + s.message());
    }
    return nav::Status::Ok();
  }

  void Field(const char* key, double& field, const char*, nav::Range range) {
    if (const nlohmann::json* v = Take(key)) {
      if (!v->is_number()) return Fail(Join(key), "expected a number");
      CheckRange(key, v->get<double>(), range, field);
    }
  }
  void Field(const char* key, int& field, const char*, nav::Range range) {
    if (const nlohmann::json* v = Take(key)) {
      if (!v->is_number_integer()) return Fail(Join(key), "expected an integer");
      double d = static_cast<double>(v->get<long long>());
      double out = 0;
      if (CheckRange(key, d, range, out)) field = static_cast<int>(out);
    }
  }
  void Field(const char* key, bool& field, const char*) {
    if (const nlohmann::json* v = Take(key)) {
      if (!v->is_boolean()) return Fail(Join(key), "expected true or false");
      field = v->get<bool>();
    }
  }
  void Field(const char* key, std::string& field, const char*) {
    if (const nlohmann::json* v = Take(key)) {
      if (!v->is_string()) return Fail(Join(key), "expected a string");
      field = v->get<std::string>();
    }
  }
  void Field(const char* key, std::vector<double>& field, const char*) {
    if (const nlohmann::json* v = Take(key)) {
      if (!v->is_array()) return Fail(Join(key), "expected an array of numbers");
      std::vector<double> out;
      for (const auto& e : *v) {
        if (!e.is_number()) return Fail(Join(key), "expected an array of numbers");
        out.push_back(e.get<double>());
      }
      field = std::move(out);
    }
  }
  void Field(const char* key, std::vector<std::string>& field, const char*) {
    if (const nlohmann::json* v = Take(key)) {
      if (!v->is_array()) return Fail(Join(key), "expected an array of strings");
      std::vector<std::string> out;
      for (const auto& e : *v) {
        if (!e.is_string()) return Fail(Join(key), "expected an array of strings");
        out.push_back(e.get<std::string>());
      }
      field = std::move(out);
    }
  }
  void Field(const char* key, std::vector<std::array<double, 2>>& field, const char*) {
    if (const nlohmann::json* v = Take(key)) {
      std::vector<std::array<double, 2>> out;
      if (!v->is_array()) return Fail(Join(key), "expected an array of [x, y]");
      for (const auto& e : *v) {
        if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number()) {
          return Fail(Join(key), "expected an array of [x, y]");
        }
        out.push_back({e[0].get<double>(), e[1].get<double>()});
      }
      field = std::move(out);
    }
  }
  void OneOf(const char* key, int& field, const char* doc, std::initializer_list<int> allowed) {
    int value = field;
    Field(key, value, doc, nav::Range{-1e9, 1e9});
    if (!status_.ok()) return;
    if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      std::string list;
      for (int a : allowed) list += (list.empty() ? "" : ", ") + std::to_string(a);
      return Fail(Join(key), std::to_string(value) + " is not one of " + list);
    }
    field = value;
  }
  void OneOf(const char* key, std::string& field, const char* doc,
             std::initializer_list<const char*> allowed) {
    std::string value = field;
    Field(key, value, doc);
    if (!status_.ok()) return;
    std::string list;
    for (const char* a : allowed) {
      if (value == a) {
        field = value;
        return;
      }
      list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
    }
    Fail(Join(key), "\"" + value + "\" is not one of " + list);
  }
  template <typename Sub>
  void Section(const char* key, Sub& sub, const char*) {
    if (const nlohmann::json* v = Take(key)) {
      JsonOptionsReader child(*v, source_, Join(key));
      if (nav::Status s = child.Read(sub); !s.ok()) status_ = s;
    }
  }

 private:
  // Marks key as known; returns its JSON value when present and no error occurred yet.
  const nlohmann::json* Take(const char* key) {
    known_.insert(key);
    order_.push_back(key);
    if (!status_.ok()) return nullptr;
    auto it = json_.find(key);
    return it == json_.end() ? nullptr : &*it;
  }
  bool CheckRange(const char* key, double v, nav::Range range, double& out) {
    if (!(v >= range.min && v <= range.max)) {
      std::ostringstream msg;
      msg << v << " is outside [" << range.min << ", " << range.max << "]";
      Fail(Join(key), msg.str());
      return false;
    }
    out = v;
    return true;
  }
  std::string Join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string Prefix(const std::string& path) const {
    return source_ + ": " + (path.empty() ? "" : path + ": ");
  }
  // Records the first error only: later ones are usually its consequences.
  void Fail(const std::string& path, const std::string& problem) {
    if (status_.ok()) status_ = nav::Status::Error("invalid_config", Prefix(path) + problem);
  }

  const nlohmann::json& json_;
  std::string source_;
  std::string path_;
  std::set<std::string> known_;
  std::vector<std::string> order_;
  nav::Status status_;
};

// Writes every field of an options struct (the effective values, defaults included).
class JsonOptionsWriter {
 public:
  template <typename Options>
  static nlohmann::json Write(Options& options) {
    JsonOptionsWriter w;
    options.VisitFields(w);
    return w.json_;
  }

  template <typename T>
  void Field(const char* key, T& field, const char*, nav::Range = {}) {
    json_[key] = field;
  }
  template <typename T, typename A>
  void OneOf(const char* key, T& field, const char*, std::initializer_list<A>) {
    json_[key] = field;
  }
  template <typename Sub>
  void Section(const char* key, Sub& sub, const char*) {
    json_[key] = Write(sub);
  }

 private:
  nlohmann::json json_ = nlohmann::json::object();
};

// Parses JSON text; an error names `source` and the byte offset of the problem.
nav::Result<nlohmann::json> ParseJsonText(const std::string& text, const std::string& source);

// Parses options from JSON text; `source` names it in errors (a file name).
template <typename Options>
nav::Status ParseOptions(const std::string& text, const std::string& source, Options& options) {
  auto json = ParseJsonText(text, source);
  if (!json.ok()) return json.status();
  return JsonOptionsReader(*json, source, "").Read(options);
}

}  // namespace autochair::server
