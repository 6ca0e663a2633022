// The provenance block of every output (host/provenance.hpp).
#include "zmpctl/host/provenance.hpp"

#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>

#include "zmpctl/build_info.hpp"
#include "zmpctl/version.hpp"

namespace zmpctl {

namespace {

std::string& stored_command_line() {
  static std::string line;
  return line;
}

std::string quoted(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\"'\\") == std::string::npos) return arg;
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string host_name() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0) return "unknown";
  return buf.data();
}

}  // namespace

void set_command_line(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    if (i) line += ' ';
    line += quoted(argv[i] ? argv[i] : "");
  }
  stored_command_line() = std::move(line);
}

const std::string& command_line() { return stored_command_line(); }

std::string config_hash(const nlohmann::json& resolved) {
  const std::string text = resolved.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64: offset basis and prime
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  std::array<char, 17> hex{};
  std::snprintf(hex.data(), hex.size(), "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex.data();
}

nlohmann::json provenance(const nlohmann::json& resolved) {
  nlohmann::json p = {{"zmpctl_version", kSdkVersion},
                      {"git_commit", ZMPCTL_GIT_COMMIT},
                      {"command_line", command_line()},
                      {"host", host_name()}};
  if (!resolved.is_null()) p["config_hash"] = config_hash(resolved);
  return p;
}

}  // namespace zmpctl
