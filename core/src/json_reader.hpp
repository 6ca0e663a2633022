#pragma once
// Strict reading of a JSON object into plain values: every error becomes a ConfigIssue
// with file, JSON pointer, expected vs found and a hint; unknown keys are reported (with
// "did you mean") by finish(). Internal to the core (plugins use JSON Schema instead).
#include <nlohmann/json.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "zmpctl/error.hpp"
#include "zmpctl/types/vec2.hpp"

namespace zmpctl::detail {

/// Short description of a JSON value for "found ..." ("string \"abc\"", "number -1", ...).
std::string describe_json(const nlohmann::json& v);
/// Escape a key for use in a JSON pointer (RFC 6901).
std::string pointer_token(const std::string& key);

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range any() { return {}; }
  static Range between(double a, double b) { return {a, b, false}; }
};

class JsonReader {
 public:
  /// @p value must outlive the reader.
  JsonReader(const nlohmann::json& value, std::string file, std::string pointer, IssueList& issues,
             bool must_be_object = true);

  bool ok() const noexcept { return valid_; }
  bool has(const std::string& key) const;
  const std::string& pointer() const noexcept { return pointer_; }
  const std::string& file() const noexcept { return file_; }
  std::string pointer_of(const std::string& key) const { return pointer_ + "/" + pointer_token(key); }
  IssueList& issues() noexcept { return issues_; }

  double number(const std::string& key, std::optional<double> fallback, Range range = Range::any(),
                const std::string& unit_hint = "");
  std::string string(const std::string& key, std::optional<std::string> fallback,
                     const std::vector<std::string>& allowed = {});
  bool boolean(const std::string& key, std::optional<bool> fallback);
  Vec2 vec2(const std::string& key, std::optional<Vec2> fallback);
  std::vector<std::string> string_list(const std::string& key, std::optional<std::vector<std::string>> fallback);
  /// The raw JSON of a key (marked as known), or nullptr if absent.
  const nlohmann::json* raw(const std::string& key);
  /// A reader for a nested object; if @p required and absent, an issue is recorded.
  std::optional<JsonReader> object(const std::string& key, bool required);

  /// Mark a key as known without reading it (e.g. "description").
  void allow(const std::string& key) { known_.push_back(key); }
  /// Report every key that was not read/allowed as "unknown key" with did-you-mean.
  void finish();

  void error(const std::string& key, std::string message, std::string expected = "", std::string found = "",
             std::string hint = "");

 private:
  const nlohmann::json* find(const std::string& key);
  const nlohmann::json& value_;
  std::string file_;
  std::string pointer_;
  IssueList& issues_;
  bool valid_ = true;
  std::vector<std::string> known_;
};

}  // namespace zmpctl::detail
