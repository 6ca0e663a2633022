#pragma once
/// @file Expansion of a sweep spec into runs: the grid's Cartesian product × the random samples,
/// each on every backend. A run's random draws depend on (sweep seed, point index) only, never on
/// the order or place the runs are executed in, so any number of workers or MPI ranks gives the
/// same runs.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "zmpctl/sweep/spec.hpp"

namespace zmpctl::sweep {

/// SplitMix64 (Steele, Lea, Flood 2014): a small generator with a fixed, portable output
/// sequence (the standard library's distributions are not portable across implementations).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform on [0, 1) with 53 random bits.
  double uniform01();
  /// Standard normal (Box–Muller, both values of a pair used).
  double normal01();

 private:
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// The generator of parameter point @p index of a sweep seeded @p seed.
Rng point_rng(std::uint64_t seed, std::uint64_t index);
/// One draw of @p d.
double draw(const Distribution& d, Rng& rng);

struct RunPoint {
  std::size_t index = 0;  ///< the run's place in the sweep: point × backends + backend
  std::size_t point = 0;  ///< grid point × samples + sample
  std::size_t grid_point = 0;
  std::size_t sample = 0;
  std::string backend;
  std::vector<nlohmann::json> values;  ///< one per Plan::value_columns
  std::vector<std::string> set;        ///< the --set arguments of the run, in order
  std::string id;                      ///< run_id(): a short hash of scenario, backend and set
};

struct Plan {
  std::vector<std::string> value_columns;  ///< every swept key (grid axes, then random keys, "*" expanded)
  std::size_t grid_columns = 0;            ///< the first grid_columns of value_columns are the grid axes
  std::vector<RunPoint> runs;
};

/// The scenario document with its robot file read in place of the path (so that robot.* keys can be
/// set and scaled); @p scenario_file names errors. Throws ConfigError.
nlohmann::json scenario_document(const std::string& scenario_file);

/// Expand @p spec over @p scenario_doc (from scenario_document(), with the fixed "set" not yet
/// applied). Throws ConfigError (spec file, pointer) when a "*" key matches nothing or a "scale"
/// key has no numeric value in the scenario.
Plan expand(const Spec& spec, const nlohmann::json& scenario_doc);

/// 12 hex digits of FNV-1a 64 over the scenario path, the backend and every --set argument.
std::string run_id(const std::string& scenario, const std::string& backend, const std::vector<std::string>& set);

/// A JSON value as a --set value / CSV cell: numbers in their shortest exact form, strings bare.
std::string format_value(const nlohmann::json& v);

}  // namespace zmpctl::sweep
