// libFuzzer target for the config loader: scenario and robot JSON through the code `zmpctl
// validate` and `run` use (detail::parse_strict, then load_scenario_json with the issues
// collected, as validate does), with `--set` overrides. Any input must load or be refused with
// ConfigError issues that name a source; anything else (another exception, a crash, a stack
// overflow, undefined behaviour, a timeout) is a finding.
//
// Input: zero or more lines "--set KEY=VALUE" first, then the scenario text. A relative robot
// path resolves against configs/scenarios/ (the file name given to the loader is there).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "json_text.hpp"
#include "zmpctl/host/scenario.hpp"

#ifndef ZMPCTL_FUZZ_SCENARIO_FILE
#error "ZMPCTL_FUZZ_SCENARIO_FILE: a path under configs/scenarios/ (fuzz/CMakeLists.txt)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view in(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> set;
  constexpr std::string_view kSet = "--set ";
  while (in.substr(0, kSet.size()) == kSet) {
    const std::size_t nl = in.find('\n');
    set.emplace_back(in.substr(kSet.size(), nl == std::string_view::npos ? std::string_view::npos : nl - kSet.size()));
    in.remove_prefix(nl == std::string_view::npos ? in.size() : nl + 1);
  }
  const std::string file = ZMPCTL_FUZZ_SCENARIO_FILE;
  zmpctl::IssueList collected;
  zmpctl::LoadOptions options;
  options.set = set;
  options.collect = &collected;
  try {
    const zmpctl::Scenario s = zmpctl::load_scenario_json(zmpctl::detail::parse_strict(in, file), file, options);
    for (const auto& issue : collected.issues())
      if (issue.file.empty() || issue.message.empty()) std::abort();  // every issue says where and what
    if (collected.empty() && !s.robot_loaded) std::abort();           // no error, yet no robot
    (void)s.resolved.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const zmpctl::ConfigError& e) {
    if (e.issues().empty()) std::abort();
    for (const auto& issue : e.issues())
      if (issue.file.empty() || issue.message.empty()) std::abort();
  }
  // Any other exception escapes: libFuzzer reports it as a crash.
  return 0;
}
