#pragma once
/// @file Rich set-up errors: where (file and JSON pointer), what was expected, what was
/// found, and a hint. Set-up code throws these; the command line prints them and exits 2.
#include <stdexcept>
#include <string>
#include <vector>

namespace zmpctl {

struct ConfigIssue {
  std::string file;      ///< the file the value came from (or "<--set>")
  std::string pointer;   ///< JSON pointer of the offending value, "" for the document
  std::string message;   ///< what is wrong, lowercase, no trailing period
  std::string expected;  ///< what was expected ("" if not applicable)
  std::string found;     ///< what was found ("" if not applicable)
  std::string hint;      ///< how to fix it ("" if none)

  /// "file: /pointer: message; expected X, found Y; hint"
  std::string format() const;
};

/// Thrown by set-up code (config, model, loader, plugin configure) with one or more issues.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<ConfigIssue> issues);
  explicit ConfigError(ConfigIssue issue);
  const std::vector<ConfigIssue>& issues() const noexcept { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

/// Thrown when a plugin cannot be loaded (missing file, not a plugin, ABI mismatch ...).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Collects issues so that `validate` can report all of them at once.
class IssueList {
 public:
  void add(ConfigIssue issue) { issues_.push_back(std::move(issue)); }
  void add_all(const std::vector<ConfigIssue>& more) { issues_.insert(issues_.end(), more.begin(), more.end()); }
  /// Add @p issue unless one with the same pointer and message is already there (the same
  /// mistake found again, e.g. once per backend of a comparison).
  void add_unique(const ConfigIssue& issue) {
    for (const auto& i : issues_)
      if (i.pointer == issue.pointer && i.message == issue.message) return;
    issues_.push_back(issue);
  }
  bool empty() const noexcept { return issues_.empty(); }
  const std::vector<ConfigIssue>& issues() const noexcept { return issues_; }
  std::vector<ConfigIssue>& mutable_issues() noexcept { return issues_; }
  /// Throws ConfigError if any issue was collected.
  void throw_if_any() const;

 private:
  std::vector<ConfigIssue> issues_;
};

/// The closest candidate to @p word by edit distance, or "" if none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

/// The hint "did you mean \"<closest>\"?" for @p word among @p candidates, "" if none is close.
std::string did_you_mean_hint(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace zmpctl
