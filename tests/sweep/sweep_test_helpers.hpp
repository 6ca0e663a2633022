#pragma once
// Helpers of the sweep tests: spec files written into a test's temporary directory, and the
// zmpctl / zmpctl-sweep-mpi command lines (with the fake backend of tests/plugins_fake on the path).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace zmpctl::test::sweep {

inline std::string scenario(const std::string& name) { return source_path("configs/scenarios/" + name).string(); }

inline std::filesystem::path write_spec(const std::filesystem::path& dir, const nlohmann::json& spec,
                                        const std::string& name = "spec.json") {
  const auto p = dir / name;
  std::ofstream(p) << spec.dump(2);
  return p;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string zmpctl_bin() {
  const char* b = std::getenv("ZMPCTL_BIN");
  return b ? b : binary_path("bin/zmpctl").string();
}

/// "ZMPCTL_PLUGIN_PATH=<fake>:<plugins> zmpctl"
inline std::string with_fake(const std::string& bin) {
  const char* f = std::getenv("ZMPCTL_FAKE_PLUGIN_DIR");
  const std::string fake = f ? f : binary_path("tests/fake_plugins").string();
  return "ZMPCTL_PLUGIN_PATH='" + fake + ":" + binary_path("lib/zmpctl").string() + "' " + bin;
}

/// results.csv without its last two columns (wall_time_s, ticks_per_s: the only ones that
/// depend on the machine's load), line by line.
inline std::vector<std::string> results_without_wall_time(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    auto cut = line.rfind(',');
    if (cut != std::string::npos) cut = line.rfind(',', cut - 1);
    lines.push_back(cut == std::string::npos ? line : line.substr(0, cut));
  }
  return lines;
}

/// The cells of a CSV line without quoted commas (the rows of these tests have no quoted cells
/// before their error column).
inline std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> c;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) c.push_back(x);
  return c;
}

inline bool c_str_contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace zmpctl::test::sweep
