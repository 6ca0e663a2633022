#include "zmpctl/error.hpp"

#include <algorithm>

namespace zmpctl {

std::string ConfigIssue::format() const {
  std::string s = file.empty() ? std::string("<config>") : file;
  s += ": ";
  s += pointer.empty() ? std::string("/") : pointer;
  s += ": " + message;
  if (!expected.empty() || !found.empty()) {
    s += "; expected " + (expected.empty() ? std::string("?") : expected);
    s += ", found " + (found.empty() ? std::string("?") : found);
  }
  if (!hint.empty()) s += "; " + hint;
  return s;
}

namespace {
std::string join_issues(const std::vector<ConfigIssue>& issues) {
  std::string s;
  for (const auto& i : issues) {
    if (!s.empty()) s += '\n';
    s += i.format();
  }
  return s;
}
}  // namespace

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : std::runtime_error(join_issues(issues)), issues_(std::move(issues)) {}

ConfigError::ConfigError(ConfigIssue issue) : ConfigError(std::vector<ConfigIssue>{std::move(issue)}) {}

void IssueList::throw_if_any() const {
  if (!issues_.empty()) throw ConfigError(issues_);
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  // Optimal string alignment distance: insertions, deletions, substitutions and adjacent
  // transpositions ("ankel" -> "ankle" is one edit).
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  return at(n, m);
}
}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  // Names are short; a hostile one must not cost (n+1)(m+1) memory and time.
  constexpr std::size_t kLongest = 128;
  if (word.size() > kLongest) return "";
  for (const auto& c : candidates) {
    if (c.size() > kLongest) continue;
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Close enough: at most a third of the word's length (at least 1, at most 3 edits), or
  // one is a prefix of the other.
  const std::size_t limit = std::clamp<std::size_t>(word.size() / 3, 1, 3);
  if (best.empty()) return "";
  if (best_d <= limit) return best;
  if (best.rfind(word, 0) == 0 || word.rfind(best, 0) == 0) return best;
  return "";
}

std::string did_you_mean_hint(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = did_you_mean(word, candidates);
  return best.empty() ? "" : "did you mean \"" + best + "\"?";
}

}  // namespace zmpctl
