#include "view_io.hpp"

#include <cerrno>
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

}  // namespace zmpctl::view
