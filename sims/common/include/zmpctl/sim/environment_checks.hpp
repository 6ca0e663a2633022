#pragma once
/// @file The environment checks every simulated backend makes in load(): finite gravity and
/// external force, friction >= 0, and the external force's link resolved (with did-you-mean).
#include <cmath>
#include <string>
#include <vector>

#include "zmpctl/environment.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl::sim {

/// Throws ConfigError (pointers relative to the scenario) for an environment no engine can
/// simulate. Returns the index of the link the external force acts on, or RobotModel::npos
/// when there is no external force.
inline std::size_t check_environment(const RobotModel& model, const Environment& environment) {
  const Vec2 g = environment.gravity_vector();
  if (!std::isfinite(g.x) || !std::isfinite(g.y))
    throw ConfigError(
        ConfigIssue{"", "/environment", "gravity is not finite", "finite slope_rad and gravity_mps2", "", ""});
  if (!(environment.friction >= 0.0))
    throw ConfigError(ConfigIssue{"", "/environment/friction", "invalid friction", "a number >= 0",
                                  std::to_string(environment.friction), ""});
  if (!std::isfinite(environment.external_force_n.x) || !std::isfinite(environment.external_force_n.y))
    throw ConfigError(
        ConfigIssue{"", "/environment/external_force_n", "external force is not finite", "finite [x, y] in N", "", ""});
  if (environment.external_force_n.x == 0.0 && environment.external_force_n.y == 0.0) return RobotModel::npos;
  const std::size_t link = model.link_index(environment.external_force_link);
  if (link == RobotModel::npos) {
    std::vector<std::string> names;
    for (const Link& l : model.links()) names.push_back(l.name);
    const std::string near = did_you_mean(environment.external_force_link, names);
    throw ConfigError(ConfigIssue{
        "", "/environment/external_force_link", "unknown link", "a link of robot \"" + model.name() + "\"",
        "\"" + environment.external_force_link + "\"", near.empty() ? "" : "did you mean \"" + near + "\"?"});
  }
  return link;
}

}  // namespace zmpctl::sim
