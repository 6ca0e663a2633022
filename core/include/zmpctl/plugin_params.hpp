#pragma once
/// @file Helpers for a plugin's constructor to read its (already schema-validated) parameter
/// object into a plain Params struct. Errors are ConfigErrors with the pointer
/// relative to the params object; the host prefixes the file and the block.
///
/// A parameter's default lives in one place, the plugin's schema: the host fills every
/// "default" of the schema (nested objects included) before it calls the constructor, so a
/// plugin reads each key with the read_* forms below, which refuse a missing key. The forms
/// with a fallback are for parameters whose schema gives no default.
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

/// The value at @p at/@p key; a missing key is an error (the host fills schema defaults).
inline const nlohmann::json& required(const nlohmann::json& j, const char* key, const std::string& at = "") {
  if (!j.is_object()) bad(at, "parameters must be an object", "object", j);
  const auto it = j.find(key);
  if (it == j.end())
    throw ConfigError(ConfigIssue{"", at + "/" + key, "missing parameter (the host fills it from the schema's default)",
                                  "a value", "none", "create the plugin through the plugin loader"});
  return *it;
}

/// A finite number >= 0 at @p at/@p key (required).
inline double read_number(const nlohmann::json& j, const char* key, const std::string& at = "") {
  const auto& v = required(j, key, at);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0)
    bad(at + "/" + key, "bad value", "a finite number >= 0", v);
  return v.get<double>();
}

/// A boolean at @p at/@p key (required).
inline bool read_boolean(const nlohmann::json& j, const char* key, const std::string& at = "") {
  const auto& v = required(j, key, at);
  if (!v.is_boolean()) bad(at + "/" + key, "bad value", "true or false", v);
  return v.get<bool>();
}

/// A string at @p at/@p key (required; a name: a load cell, a foot, a link, "" for none).
inline std::string read_text(const nlohmann::json& j, const char* key, const std::string& at = "") {
  const auto& v = required(j, key, at);
  if (!v.is_string()) bad(at + "/" + key, "bad value", "a name (string)", v);
  return v.get<std::string>();
}

/// The object at @p at/@p key (required).
inline const nlohmann::json& read_object(const nlohmann::json& j, const char* key, const std::string& at = "") {
  const auto& v = required(j, key, at);
  if (!v.is_object()) bad(at + "/" + key, "bad value", "an object", v);
  return v;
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

/// A number for a message ("%.6g").
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace zmpctl::params
