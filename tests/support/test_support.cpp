#include "test_support.hpp"

#include <array>
#include <cstdio>
#include <sys/wait.h>
#include <unistd.h>

namespace zmpctl::test {

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(ZMPCTL_SOURCE_DIR) / relative;
}

std::filesystem::path binary_path(const std::string& relative) {
  return std::filesystem::path(ZMPCTL_BINARY_DIR) / relative;
}

const PluginRegistry& registry() {
  static const PluginRegistry r({binary_path("lib/zmpctl")});
  return r;
}

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = binary_path("test-output") / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

int run_command(const std::string& command, std::string* output) {
  std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace zmpctl::test
