cmake_minimum_required(VERSION 3.20)
project(zmpctl VERSION 1.0.0 LANGUAGES CXX)

option(ZMPCTL_BUILD_TESTS "Build the doctest suite" ON)
option(ZMPCTL_BUILD_BENCH "Build the Google Benchmark executable zmpctl-bench" ON)
option(ZMPCTL_WITH_SIMBODY "Build the Simbody backend (skipped with a message if Simbody is not found)" ON)
option(ZMPCTL_WERROR "Treat warnings in our own code as errors" ON)
option(ZMPCTL_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

# Layout of the build tree (mirrors the install tree): bin/zmpctl, lib/libzmpctl_core.so,
# lib/zmpctl/zmpctl_<plugin>.so. The executable finds plugins relative to itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(ZMPCTL_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/zmpctl)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(ZmpctlWarnings)
include(ZmpctlDependencies)
include(ZmpctlAddPlugin)
include(ZmpctlSdkVersion)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(sims)
include(ZmpctlInstall)

if(ZMPCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ZMPCTL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# libFuzzer target of the robot protocol decoder (needs clang; .ci/run builds it separately).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(fuzz)
endif()
