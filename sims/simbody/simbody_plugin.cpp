// Plugin ABI export of the Simbody backend (plugin.hpp).
#include <nlohmann/json.hpp>

#include "simbody_backend.hpp"
#include "simbody_params.hpp"
#include "zmpctl/plugin.hpp"

#ifndef ZMPCTL_SIMBODY_VERSION
#define ZMPCTL_SIMBODY_VERSION "unknown"
#endif

namespace {

zmpctl_plugin_descriptor simbody_descriptor() {
  return zmpctl_plugin_descriptor{
      zmpctl::kPluginAbiVersion,
      sizeof(zmpctl_plugin_descriptor),
      "simbody",
      "backend",
      "0.1.0",
      "Simbody " ZMPCTL_SIMBODY_VERSION
      " multibody simulation (Planar/Pin tree, compliant point contacts or "
      "planar welds, SimTK integrators in lockstep)",
      zmpctl::simbody::kParamsSchema,
      zmpctl::simbody::kCapabilities,
  };
}

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Backend, zmpctl::simbody::SimbodyBackend, simbody_descriptor())
