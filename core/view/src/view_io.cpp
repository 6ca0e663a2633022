#include "view_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "zmpctl/error.hpp"

namespace zmpctl::view {

nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw ConfigError(ConfigIssue{file.string(), "", "missing file", what, "no such file",
                                  "give a directory written by zmpctl run or zmpctl compare"});
  std::ifstream in(file);
  if (!in)
    throw ConfigError(
        ConfigIssue{file.string(), "", "cannot open the file", what, std::strerror(errno), "check its permissions"});
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw ConfigError(ConfigIssue{file.string(), "", "not valid JSON", what, e.what(),
                                  "the file was cut short or edited; write it again with zmpctl"});
  }
}

nlohmann::json lenient_field(const nlohmann::json& object, const char* key, const nlohmann::json& fallback) {
  if (!object.is_object() || !object.contains(key)) return fallback;
  const nlohmann::json& v = object[key];
  return v.type() == fallback.type() || (v.is_number() && fallback.is_number()) ? v : fallback;
}

std::string shown_path(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return path;
  fs::path p = fs::path(path).lexically_normal();
  if (p.is_absolute()) {
    std::error_code ec;
    const fs::path cwd = fs::current_path(ec);
    // Both sides canonical (a symlinked checkout would otherwise climb to the root and back).
    const fs::path real = fs::weakly_canonical(p, ec);
    const fs::path rel = ec ? fs::path() : real.lexically_relative(fs::weakly_canonical(cwd, ec));
    if (!ec && !rel.empty()) p = rel;
  }
  int up = 0;
  std::vector<fs::path> parts;
  for (const auto& part : p) {
    if (part == "..") ++up;
    if (!part.empty() && part != "/" && part != "..") parts.push_back(part);
  }
  if (!p.is_absolute() && up <= kMaxShownUpLevels) return p.string();
  std::string tail = "\u2026";  // "…": the leading components are left out
  for (std::size_t i = parts.size() >= 2 ? parts.size() - 2 : 0; i < parts.size(); ++i) tail += "/" + parts[i].string();
  return tail;
}

nlohmann::json page_number(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

}  // namespace zmpctl::view
