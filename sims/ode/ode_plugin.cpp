// Plugin ABI export of the ODE backend (plugin.hpp).
#include <nlohmann/json.hpp>

#include "ode_backend.hpp"
#include "ode_params.hpp"
#include "zmpctl/plugin.hpp"

#ifndef ZMPCTL_ODE_VERSION
#define ZMPCTL_ODE_VERSION "unknown"
#endif

namespace {

zmpctl_plugin_descriptor ode_descriptor() {
  return zmpctl_plugin_descriptor{
      zmpctl::kPluginAbiVersion,
      sizeof(zmpctl_plugin_descriptor),
      "ode",
      "backend",
      "0.1.0",
      "ODE " ZMPCTL_ODE_VERSION " rigid-body simulation (dWorldStep, planar, sphere contacts or welded feet)",
      zmpctl::ode::kParamsSchema,
      zmpctl::ode::kCapabilities,
  };
}

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Backend, zmpctl::ode::OdeBackend, ode_descriptor())
