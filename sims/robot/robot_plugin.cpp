// Plugin ABI export of the robot backend (plugin.hpp).
#include <nlohmann/json.hpp>

#include "robot_backend.hpp"
#include "robot_params.hpp"
#include "zmpctl/plugin.hpp"

namespace {

zmpctl_plugin_descriptor robot_descriptor() {
  return zmpctl_plugin_descriptor{
      zmpctl::kPluginAbiVersion,
      sizeof(zmpctl_plugin_descriptor),
      "robot",
      "backend",
      "0.1.0",
      "the real robot over UDP (docs/robot_protocol.md): calibration, start-up dry read, limits, watchdog",
      zmpctl::robot::kParamsSchema,
      zmpctl::robot::kCapabilities,
  };
}

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Backend, zmpctl::robot::RobotBackend, robot_descriptor())
