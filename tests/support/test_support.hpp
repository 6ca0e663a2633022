#pragma once
// Helpers shared by the test suites.
#include <atomic>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/model.hpp"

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

/// Mark the running case as skipped for @p why: prints "zmpctl-skip: <why>" on stdout, which
/// ctest's SKIP_REGULAR_EXPRESSION (cmake/ZmpctlDiscoverTestsScript.cmake) reports as skipped.
/// The case must then check nothing more.
void skip_case(const std::string& why);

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
/// One row of a reference table: the values by column name.
struct ReferenceRow {
  std::map<std::string, std::string> fields;
  /// The value of @p column as a number; throws naming the column if absent or not a number.
  double num(const std::string& column) const;
  const std::string& text(const std::string& column) const;
};
/// A reference table made by tools/reference/ (tests/data/reference/<name>, CSV with a header
/// row). Throws, failing the test, if the file is missing, empty or malformed: a reference that
/// is not there never lets a test pass.
std::vector<ReferenceRow> read_reference(const std::string& name);

/// A UDP port on 127.0.0.1 that was free a moment ago (bound to port 0 and released), for a test
/// that must pass a port to a child process; tests running in parallel never share a fixed one.
int free_udp_port();
/// Run @p argv (argv[0] a path) without a shell, so that hostile strings reach the program as
/// they are; exit code (-1 if killed by a signal), stdout+stderr into @p output.
int run_argv(const std::vector<std::string>& argv, std::string* output = nullptr);

/// A rod ("bob", @p mass_kg, CoM @p dist_m below the pivot, @p inertia_com_kgm2 about its CoM)
/// hanging from a foot (the conformance pendulum: weld the foot and lift it off the ground), with
/// @p actuator as the pivot's "actuator" block (null: an empty block, every field at its default;
/// no motor_class, so only physical consistency is checked). @p source names it in errors.
RobotModel actuated_pendulum(double mass_kg, double dist_m, double inertia_com_kgm2, nlohmann::json actuator,
                             const std::string& source);

/// A shipped scenario: configs/scenarios/<name> in the source tree, as a string for a command line.
std::string scenario_path(const std::string& name);
/// The zmpctl executable under test: $ZMPCTL_BIN, else build/bin/zmpctl.
std::string zmpctl_bin();
/// The whole content of a file ("" if it cannot be opened: the caller's CHECK then fails on it).
std::string read_text(const std::filesystem::path& p);
/// Write @p text to @p p (replaced if present).
void write_text(const std::filesystem::path& p, const std::string& text);
/// A JSON file, parsed; throws (failing the test) if missing or malformed.
nlohmann::json read_json(const std::filesystem::path& p);

/// A CSV file of numbers under a header row (log.csv, frames.csv): every cell read by strtod (a
/// text cell reads as 0, "nan" as NaN); rows as they are, ragged or not.
struct NumericCsv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// Index of column @p name; throws std::runtime_error (failing the test) if there is none.
  std::size_t col(const std::string& name) const;
  bool has(const std::string& name) const;
  /// The cell of column @p name in row @p row; throws if either is missing.
  double at(std::size_t row, const std::string& name) const { return rows.at(row).at(col(name)); }
};
/// @p p as a NumericCsv (empty if the file cannot be opened).
NumericCsv read_numeric_csv(const std::filesystem::path& p);

}  // namespace zmpctl::test
