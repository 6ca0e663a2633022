#include "view_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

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

nlohmann::json page_number(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

}  // namespace zmpctl::view
