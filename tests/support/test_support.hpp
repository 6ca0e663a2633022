#pragma once
// Helpers shared by the test suites.
#include <atomic>
#include <filesystem>
#include <string>

#include "zmpctl/host/plugin_loader.hpp"

namespace zmpctl::test {

extern std::atomic<long> g_allocations;

/// Counts global operator new calls made while it is alive.
class AllocationCounter {
 public:
  AllocationCounter() : start_(g_allocations.load()) {}
  long count() const { return g_allocations.load() - start_; }

 private:
  long start_;
};

/// Path inside the source tree, e.g. source_path("configs/robots/single_link.json").
std::filesystem::path source_path(const std::string& relative);
/// Path inside the build tree.
std::filesystem::path binary_path(const std::string& relative);
/// The plugins built by this build (build/lib/zmpctl), loaded through the real loader.
const PluginRegistry& registry();
/// A fresh empty temporary directory for one test.
std::filesystem::path temp_dir(const std::string& name);
/// Run a shell command, return its exit code; stdout+stderr go to @p output.
int run_command(const std::string& command, std::string* output = nullptr);

}  // namespace zmpctl::test
