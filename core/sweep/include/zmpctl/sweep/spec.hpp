#pragma once
/// @file The sweep spec (`zmpctl sweep SPEC.json`): which scenario, on which backends, over which
/// grid of --set values and which random perturbations, with which extra metrics and limits.
/// Read as strictly as a scenario: every unknown key (with did-you-mean), wrong type or bad value
/// is a ConfigIssue naming the spec file and the JSON pointer; all are reported at once.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace zmpctl::sweep {

/// A distribution of one random parameter. normal: a = mean, b = standard deviation;
/// uniform and log_uniform: a = low, b = high (log_uniform: 0 < a < b, log x uniform).
struct Distribution {
  enum class Kind { uniform, normal, log_uniform } kind = Kind::uniform;
  double a = 0.0, b = 1.0;
  /// Closed-form mean and variance (for tests and documentation).
  double mean() const;
  double variance() const;
};

/// One random parameter: a --set key (may hold "*" for every element or member at that level),
/// its distribution, and whether the draw multiplies the scenario's own value ("scale") or is added
/// to it ("offset"; e.g. a CoM shifted by N(0, 5 mm) from where the robot file puts it).
struct RandomParam {
  std::string key;
  Distribution dist;
  bool scale = false;   ///< value = (the scenario's value) × draw
  bool offset = false;  ///< value = (the scenario's value) + draw
  std::string pointer;  ///< where it is written in the spec
};

/// One axis of the grid: a --set key and its values (JSON values, in order).
struct GridAxis {
  std::string key;
  std::vector<nlohmann::json> values;
  std::string pointer;
};

/// An extra metric from a log.csv signal: min, max, mean, max_abs or final, optionally only over
/// the rows logged in one phase.
struct MetricSpec {
  std::string name;
  std::string signal;
  std::string stat;   ///< min | max | mean | max_abs | final
  std::string phase;  ///< "" = the whole run
  std::string pointer;
};

struct Spec {
  std::string file;      ///< the spec file
  nlohmann::json given;  ///< as read
  std::string scenario;  ///< the scenario path, resolved relative to the spec file
  std::vector<std::string> backends;
  std::vector<std::string> set;  ///< fixed overrides for every run: the spec's "set", then --set
  std::vector<GridAxis> grid;
  std::size_t samples = 0;  ///< random samples per grid point (0: no random part)
  std::vector<RandomParam> random;
  std::uint64_t seed = 1;
  std::vector<MetricSpec> metrics;
  double wall_time_s = 600.0;  ///< per run; the run is killed beyond it
  std::string description;
  /// Grid points × max(1, samples): the number of parameter points (each runs once per backend).
  std::size_t points() const;
};

/// Read @p path; @p cli_set are the --set K=V of the command line (applied after the spec's own
/// "set"). Throws ConfigError listing every issue.
Spec load_spec(const std::string& path, const std::vector<std::string>& cli_set);

}  // namespace zmpctl::sweep
