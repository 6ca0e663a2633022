# Third-party dependencies, all from Debian 12 packages (scripts/install-deps.sh).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # header-only parts: DLL, CRC
find_package(CLI11 REQUIRED)

# ODE: Debian ships only a pkg-config file (double precision build).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode>=0.16)
if(NOT TARGET ode::ode)
  add_library(ode::ode ALIAS PkgConfig::ODE)
endif()

# zstd (Debian: libzstd-dev): the compression of log.mcap's chunks (core/src/mcap_writer.cpp).
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

# valijson (JSON Schema validator) is header-only, in /usr/include/valijson.
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
add_library(zmpctl_valijson INTERFACE)
target_include_directories(zmpctl_valijson SYSTEM INTERFACE ${VALIJSON_INCLUDE_DIR})
target_compile_definitions(zmpctl_valijson INTERFACE VALIJSON_USE_EXCEPTIONS=1)

if(ZMPCTL_BUILD_TESTS)
  find_path(DOCTEST_INCLUDE_DIR doctest/doctest.h REQUIRED)
  add_library(zmpctl_doctest INTERFACE)
  target_include_directories(zmpctl_doctest SYSTEM INTERFACE ${DOCTEST_INCLUDE_DIR})
endif()
if(ZMPCTL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Simbody (Debian: libsimbody-dev, CMake package "Simbody"): on by default, and when it is not
# installed the simbody backend is skipped with a message (sims/simbody/CMakeLists.txt).
set(ZMPCTL_SIMBODY_FOUND FALSE)
if(ZMPCTL_WITH_SIMBODY)
  find_package(Simbody 3.6 CONFIG QUIET)
  if(Simbody_FOUND)
    set(ZMPCTL_SIMBODY_FOUND TRUE)
    message(STATUS "zmpctl: Simbody ${Simbody_VERSION} found: building the simbody backend")
  endif()
endif()

# MuJoCo (Debian: libmujoco-dev 2.2, CMake package "mujoco", target mujoco::mujoco; its config
# file needs libqhull-dev and libgl-dev): on by default, and when it is not installed the mujoco
# backend is skipped with a message (sims/mujoco/CMakeLists.txt).
set(ZMPCTL_MUJOCO_FOUND FALSE)
if(ZMPCTL_WITH_MUJOCO)
  find_package(mujoco 2.2 CONFIG QUIET)
  if(mujoco_FOUND AND TARGET mujoco::mujoco)
    set(ZMPCTL_MUJOCO_FOUND TRUE)
    message(STATUS "zmpctl: MuJoCo ${mujoco_VERSION} found: building the mujoco backend")
  endif()
endif()
