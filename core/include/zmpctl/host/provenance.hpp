#pragma once
/// @file Where an output came from: the provenance block of summary.json, sweep.json and
/// comparison.json (docs/outputs.md): the zmpctl version, the git commit the binary was built
/// from, the command line, the host and a hash of the resolved config, so that a result found
/// later can be traced to the build and the exact input that made it. Setup code (allocates).
#include <nlohmann/json.hpp>

#include <string>

namespace zmpctl {

/// Remember the process's command line (main() calls it once, before any output is written).
void set_command_line(int argc, const char* const* argv);
/// The command line as given to set_command_line, arguments joined by spaces (quoted where
/// they hold a space or a quote); "" if never set.
const std::string& command_line();

/// "fnv1a64:<16 hex digits>": the 64-bit FNV-1a hash of @p resolved's compact dump (keys
/// sorted, as nlohmann::json always dumps them). Equal configs give equal hashes.
std::string config_hash(const nlohmann::json& resolved);

/// {"zmpctl_version", "git_commit", "command_line", "host", "config_hash"}; config_hash is left
/// out when @p resolved is null (an output made from several configs).
nlohmann::json provenance(const nlohmann::json& resolved);

}  // namespace zmpctl
