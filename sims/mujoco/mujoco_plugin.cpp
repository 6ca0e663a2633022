// Plugin ABI export of the MuJoCo backend (plugin.hpp).
#include <nlohmann/json.hpp>

#include "mujoco_backend.hpp"
#include "mujoco_params.hpp"
#include "zmpctl/plugin.hpp"

namespace {

zmpctl_plugin_descriptor mujoco_descriptor() {
  return zmpctl_plugin_descriptor{
      zmpctl::kPluginAbiVersion,
      sizeof(zmpctl_plugin_descriptor),
      "mujoco",
      "backend",
      "0.1.0",
      "MuJoCo 2.2 simulation (MJCF generated in memory: planar root, hinges, soft sphere-plane contacts "
      "or weld equalities, one mj_step per physics step)",
      zmpctl::mujoco::kParamsSchema,
      zmpctl::mujoco::kCapabilities,
  };
}

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Backend, zmpctl::mujoco::MujocoBackend, mujoco_descriptor())
