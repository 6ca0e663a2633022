#pragma once
/// @file SetupContext: what a plugin may look at while it is configured (before any tick).
#include <string>

#include "zmpctl/environment.hpp"
#include "zmpctl/model.hpp"

namespace zmpctl {

struct SetupContext {
  const RobotModel& model;
  const Environment& environment;
  double control_period_s = 1e-3;
  std::string file;     ///< config file, for error messages
  std::string pointer;  ///< JSON pointer of the plugin's block, for error messages
};

}  // namespace zmpctl
