# ODE backend: zmpctl_ode.so (docs/model.md §5). ODE headers stay inside this folder: they must
# never meet Simbody's headers in one translation unit (docs/architecture.md).
zmpctl_add_plugin(ode KIND backend
  SOURCES
    ode_backend.cpp
    ode_drives.cpp
    ode_params.cpp
    ode_runtime.cpp
    ode_plugin.cpp
  LIBS ode::ode zmpctl_sim_common)

# Version of the ODE we compile against, from pkg-config (ZmpctlDependencies.cmake).
if(NOT ODE_VERSION)
  set(ODE_VERSION "unknown")
endif()
target_compile_definitions(zmpctl_ode PRIVATE ZMPCTL_ODE_VERSION="${ODE_VERSION}")
