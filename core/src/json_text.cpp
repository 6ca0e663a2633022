#include "json_text.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <system_error>
#include <vector>

#include "json_reader.hpp"
#include "zmpctl/error.hpp"

namespace zmpctl::detail {

namespace fs = std::filesystem;

std::string line_column(std::string_view text, std::size_t offset) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

std::string read_config_file(const std::string& path, const std::string& hint) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    throw ConfigError(ConfigIssue{path, "", "cannot open file", "a readable JSON file", "no such file", hint});
  if (fs::is_directory(st))
    throw ConfigError(ConfigIssue{path, "", "is a directory", "a JSON file", "a directory",
                                  "give the path of a .json file inside it"});
  if (!fs::is_regular_file(st))
    throw ConfigError(ConfigIssue{path, "", "not a regular file", "a JSON file", "a device, pipe or socket",
                                  "give the path of a .json file"});
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxConfigFileBytes)
    throw ConfigError(ConfigIssue{path, "", "file too large",
                                  "at most " + std::to_string(kMaxConfigFileBytes >> 20) + " MiB",
                                  std::to_string(size) + " bytes", "a scenario or robot file is a few kB"});
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ConfigError(
        ConfigIssue{path, "", "cannot open file", "a readable JSON file", "no permission to read it", hint});
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxConfigFileBytes)
      throw ConfigError(ConfigIssue{path, "", "file too large",
                                    "at most " + std::to_string(kMaxConfigFileBytes >> 20) + " MiB", "more",
                                    "a scenario or robot file is a few kB"});
  }
  if (in.bad())
    throw ConfigError(ConfigIssue{path, "", "cannot read file", "a readable JSON file", "a read error", hint});
  return text;
}

namespace {

// One open array or object while scanning.
struct Frame {
  bool object = false;
  bool expect_key = false;                  // object: the next string is a key
  std::size_t index = 0;                    // array: index of the current element
  std::string key;                          // object: key of the current member
  std::map<std::string, std::size_t> keys;  // object: key -> byte offset where it was written
};

std::string pointer_of(const std::vector<Frame>& stack, const std::string& prefix, std::size_t levels) {
  std::string p = prefix;
  for (std::size_t i = 0; i < levels && i < stack.size(); ++i)
    p += "/" + (stack[i].object ? pointer_token(stack[i].key) : std::to_string(stack[i].index));
  return p;
}

std::string tidy(std::string what) {
  // "[json.exception.parse_error.101] parse error at line 1, column 5: ..." -> "parse error at ..."
  if (what.rfind("[json.exception.", 0) == 0) {
    const auto close = what.find("] ");
    if (close != std::string::npos) what.erase(0, close + 2);
  }
  return what;
}

// A structural pass over the text, before and beside nlohmann's parser: nesting depth,
// duplicate keys and number overflow, each with its JSON pointer and line. Syntax errors are
// left to the parser (the scan stops at the first thing it does not understand).
void scan(std::string_view text, const std::string& source, const std::string& prefix, IssueList& issues) {
  std::vector<Frame> stack;
  const std::size_t n = text.size();
  std::size_t i = 0;
  auto at = [&](std::size_t offset) { return line_column(text, offset); };
  while (i < n) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ':') {
      ++i;
    } else if (c == '{' || c == '[') {
      if (stack.size() >= kMaxJsonDepth) {
        // The pointer of the outer levels is enough to find the place (and stays short).
        constexpr std::size_t kShown = 8;
        issues.add({source,
                    pointer_of(stack, prefix, std::min(stack.size(), kShown)) + (stack.size() > kShown ? "/..." : ""),
                    "nesting too deep", "at most " + std::to_string(kMaxJsonDepth) + " levels of arrays and objects",
                    "more at " + at(i), "a scenario or robot file needs about 10 levels"});
        throw ConfigError(issues.issues());
      }
      Frame f;
      f.object = c == '{';
      f.expect_key = f.object;
      stack.push_back(std::move(f));
      ++i;
    } else if (c == '}' || c == ']') {
      if (stack.empty() || stack.back().object != (c == '}')) return;  // syntax error: the parser says where
      stack.pop_back();
      ++i;
    } else if (c == ',') {
      if (stack.empty()) return;
      if (stack.back().object) stack.back().expect_key = true;
      else ++stack.back().index;
      ++i;
    } else if (c == '"') {
      const std::size_t start = i++;
      bool escaped = false;
      while (i < n && text[i] != '"') {
        if (text[i] == '\\') {
          escaped = true;
          ++i;
        }
        ++i;
      }
      if (i >= n) return;  // unterminated string: the parser reports it
      ++i;
      if (!stack.empty() && stack.back().object && stack.back().expect_key) {
        Frame& f = stack.back();
        std::string key(text.substr(start + 1, i - start - 2));
        if (escaped) {
          try {
            key = nlohmann::json::parse(text.substr(start, i - start)).get<std::string>();
          } catch (const nlohmann::json::exception&) {
            return;  // a bad escape: the parser reports it
          }
        }
        f.key = key;
        f.expect_key = false;
        const auto [it, inserted] = f.keys.emplace(key, start);
        if (!inserted)
          issues.add({source, pointer_of(stack, prefix, stack.size()), "duplicate key \"" + key + "\"",
                      "each key once in an object", "at " + at(it->second) + " and again at " + at(start),
                      "remove one of them (a plain JSON reader would silently keep the last)"});
      }
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      const std::size_t start = i;
      while (i < n && (text[i] == '-' || text[i] == '+' || text[i] == '.' || text[i] == 'e' || text[i] == 'E' ||
                       (text[i] >= '0' && text[i] <= '9')))
        ++i;
      const std::string token(text.substr(start, i - start));
      errno = 0;
      char* end = nullptr;
      const double x = std::strtod(token.c_str(), &end);
      if (end == token.c_str() + token.size() && !std::isfinite(x))
        issues.add({source, pointer_of(stack, prefix, stack.size()), "number out of range",
                    "a finite number (magnitude below 1.8e308)", token + " at " + at(start), ""});
    } else if (c == 't' || c == 'f' || c == 'n') {
      while (i < n && text[i] >= 'a' && text[i] <= 'z') ++i;
    } else {
      return;  // not JSON: the parser reports it
    }
  }
}

}  // namespace

nlohmann::json parse_strict(std::string_view text, const std::string& source, const std::string& pointer_prefix) {
  IssueList issues;
  scan(text, source, pointer_prefix, issues);  // throws at once for too deep a nesting
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(ConfigIssue{source, pointer_prefix, "invalid JSON", "a JSON document", tidy(e.what()),
                                  "fix the syntax at the place given"});
  } catch (const nlohmann::json::exception& e) {
    if (!issues.empty()) issues.throw_if_any();  // e.g. a number overflow, already placed by the scan
    throw ConfigError(ConfigIssue{source, pointer_prefix, "invalid JSON", "a JSON document", tidy(e.what()), ""});
  }
  issues.throw_if_any();
  return doc;
}

}  // namespace zmpctl::detail
