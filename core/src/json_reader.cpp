#include "json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace zmpctl::detail {

std::string describe_json(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return std::string("boolean ") + (v.get<bool>() ? "true" : "false");
    case nlohmann::json::value_t::string: {
      std::string s = v.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "string \"" + s + "\"";
    }
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return "number " + v.dump();
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array of " + std::to_string(v.size());
    default:
      return "a value";
  }
}

std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

JsonReader::JsonReader(const nlohmann::json& value, std::string file, std::string pointer, IssueList& issues,
                       bool must_be_object)
    : value_(value), file_(std::move(file)), pointer_(std::move(pointer)), issues_(issues) {
  if (must_be_object && !value_.is_object()) {
    valid_ = false;
    issues_.add({file_, pointer_, "wrong type", "an object", describe_json(value_), ""});
  }
}

bool JsonReader::has(const std::string& key) const { return valid_ && value_.is_object() && value_.contains(key); }

const nlohmann::json* JsonReader::find(const std::string& key) {
  known_.push_back(key);
  if (!valid_ || !value_.is_object()) return nullptr;
  auto it = value_.find(key);
  return it == value_.end() ? nullptr : &*it;
}

void JsonReader::error(const std::string& key, std::string message, std::string expected, std::string found,
                       std::string hint) {
  issues_.add({file_, key.empty() ? pointer_ : pointer_of(key), std::move(message), std::move(expected),
               std::move(found), std::move(hint)});
}

namespace {
std::string range_text(const Range& r) {
  auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return std::string(buf);
  };
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi) return "a number in [" + num(r.min) + ", " + num(r.max) + "]";
  if (lo) return std::string("a number ") + (r.min_exclusive ? "> " : ">= ") + num(r.min);
  if (hi) return "a number <= " + num(r.max);
  return "a finite number";
}
}  // namespace

double JsonReader::number(const std::string& key, std::optional<double> fallback, Range range,
                          const std::string& unit_hint) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (!fallback && valid_) error(key, "missing required key", range_text(range), "nothing", unit_hint);
    return fallback.value_or(0.0);
  }
  // NaN and infinity cannot be written in JSON; strings such as "nan" are rejected here too.
  if (!v->is_number()) {
    error(key, "wrong type", range_text(range), describe_json(*v), unit_hint);
    return fallback.value_or(0.0);
  }
  const double x = v->get<double>();
  const bool below = range.min_exclusive ? !(x > range.min) : !(x >= range.min);
  if (!std::isfinite(x) || below || x > range.max) {
    error(key, "out of range", range_text(range), describe_json(*v), unit_hint);
    return fallback.value_or(std::clamp(x, range.min, range.max));
  }
  return x;
}

std::string JsonReader::string(const std::string& key, std::optional<std::string> fallback,
                               const std::vector<std::string>& allowed) {
  const nlohmann::json* v = find(key);
  auto expected = [&] {
    if (allowed.empty()) return std::string("a string");
    std::string s = "one of";
    for (const auto& a : allowed) s += " \"" + a + "\"";
    return s;
  };
  if (!v) {
    if (!fallback && valid_) error(key, "missing required key", expected(), "nothing");
    return fallback.value_or("");
  }
  if (!v->is_string()) {
    error(key, "wrong type", expected(), describe_json(*v));
    return fallback.value_or("");
  }
  std::string s = v->get<std::string>();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    const std::string near = did_you_mean_hint(s, allowed);
    error(key, "invalid value", expected(), describe_json(*v), near);
    return fallback.value_or(allowed.front());
  }
  return s;
}

bool JsonReader::boolean(const std::string& key, std::optional<bool> fallback) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (!fallback && valid_) error(key, "missing required key", "true or false", "nothing");
    return fallback.value_or(false);
  }
  if (!v->is_boolean()) {
    error(key, "wrong type", "true or false", describe_json(*v));
    return fallback.value_or(false);
  }
  return v->get<bool>();
}

Vec2 JsonReader::vec2(const std::string& key, std::optional<Vec2> fallback) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (!fallback && valid_) error(key, "missing required key", "an array [x, y] of numbers", "nothing");
    return fallback.value_or(Vec2{});
  }
  if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number()) {
    error(key, "wrong type", "an array [x, y] of two numbers", describe_json(*v));
    return fallback.value_or(Vec2{});
  }
  return {(*v)[0].get<double>(), (*v)[1].get<double>()};
}

std::vector<std::string> JsonReader::string_list(const std::string& key,
                                                 std::optional<std::vector<std::string>> fallback) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (!fallback && valid_) error(key, "missing required key", "an array of strings", "nothing");
    return fallback.value_or(std::vector<std::string>{});
  }
  std::vector<std::string> out;
  if (!v->is_array()) {
    error(key, "wrong type", "an array of strings", describe_json(*v));
    return out;
  }
  for (std::size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string()) {
      issues_.add(
          {file_, pointer_of(key) + "/" + std::to_string(i), "wrong type", "a string", describe_json((*v)[i]), ""});
      continue;
    }
    out.push_back((*v)[i].get<std::string>());
  }
  return out;
}

const nlohmann::json* JsonReader::raw(const std::string& key) { return find(key); }

std::optional<JsonReader> JsonReader::object(const std::string& key, bool required) {
  const nlohmann::json* v = find(key);
  if (!v) {
    if (required && valid_) error(key, "missing required key", "an object", "nothing");
    return std::nullopt;
  }
  return JsonReader(*v, file_, pointer_of(key), issues_);
}

void JsonReader::finish() {
  if (!valid_ || !value_.is_object()) return;
  for (auto it = value_.begin(); it != value_.end(); ++it) {
    if (std::find(known_.begin(), known_.end(), it.key()) != known_.end()) continue;
    const std::string near = did_you_mean(it.key(), known_);
    std::string known;
    for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
    issues_.add({file_, pointer_of(it.key()), "unknown key", "", "",
                 near.empty() ? (known.empty() ? "remove it; no keys are allowed here"
                                               : "remove it; keys allowed here: " + known)
                              : "did you mean \"" + near + "\"?"});
  }
}

}  // namespace zmpctl::detail
