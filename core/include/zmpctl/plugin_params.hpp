#pragma once
/// @file Helpers for a plugin's constructor to read its (already schema-validated) parameter
/// object into a plain Params struct with defaults (STYLE.md #11). Errors are ConfigErrors with
/// the pointer relative to the params object; the host prefixes the file and the block.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "zmpctl/error.hpp"

namespace zmpctl::params {

[[noreturn]] inline void bad(const std::string& pointer, const std::string& message, const std::string& expected,
                             const nlohmann::json& found) {
  throw ConfigError(ConfigIssue{"", pointer, message, expected, found.dump(), ""});
}

/// A finite number >= 0 at @p at/@p key, or @p fallback when absent.
inline double number(const nlohmann::json& j, const char* key, double fallback, const std::string& at = "") {
  if (!j.contains(key)) return fallback;
  const auto& v = j.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0)
    bad(at + "/" + key, "bad value", "a finite number >= 0", v);
  return v.get<double>();
}

/// A boolean at @p at/@p key, or @p fallback when absent.
inline bool boolean(const nlohmann::json& j, const char* key, bool fallback, const std::string& at = "") {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_boolean()) bad(at + "/" + key, "bad value", "true or false", j.at(key));
  return j.at(key).get<bool>();
}

/// A string at @p at/@p key, or "" when absent (a name: a load cell, a foot, a link).
inline std::string text(const nlohmann::json& j, const char* key, const std::string& at = "") {
  if (!j.contains(key)) return "";
  const auto& v = j.at(key);
  if (!v.is_string()) bad(at + "/" + key, "bad value", "a name (string)", v);
  return v.get<std::string>();
}

/// A number for a message ("%.6g").
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace zmpctl::params
