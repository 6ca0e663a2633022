# Simbody backend: zmpctl_simbody.so (docs/model.md §5). Simbody's headers stay inside this folder:
# they must never meet ODE's headers in one translation unit (docs/architecture.md).
if(NOT ZMPCTL_SIMBODY_FOUND)
  message(STATUS "zmpctl: Simbody not found (or ZMPCTL_WITH_SIMBODY=OFF): skipping the simbody backend")
  return()
endif()

# Simbody 3.7's headers do not compile as C++20 (ambiguous reversed operator== of its index
# types), so the files that include them are a C++17 object library; they see only the
# C++17-clean zmpctl headers (model, environment, types) and reach the backend through
# simbody_engine.hpp.
add_library(zmpctl_simbody_engine OBJECT simbody_engine.cpp robot_forces.cpp planar_weld.cpp simbody_drives.cpp)
set_target_properties(zmpctl_simbody_engine PROPERTIES CXX_STANDARD 17 CXX_VISIBILITY_PRESET hidden
                                                       VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
target_include_directories(zmpctl_simbody_engine PRIVATE ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_BINARY_DIR}/include
  ${PROJECT_SOURCE_DIR}/sims/common/include)
# Simbody's own headers are not warning-clean under our flags: include them as system headers.
target_include_directories(zmpctl_simbody_engine SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(zmpctl_simbody_engine PRIVATE nlohmann_json::nlohmann_json)
zmpctl_warnings(zmpctl_simbody_engine)
# Debian's libSimTKcommon is built without NDEBUG, and the layout of SimTK's StateImpl cache
# entries depends on it (StateImpl.h: debug-only version members): code that inlines
# StateImpl (State::updU, invalidateAllCacheAtOrAbove ...) must see the same layout, or it
# corrupts the state. So NDEBUG stays undefined where Simbody's headers are included.
target_compile_options(zmpctl_simbody_engine PRIVATE -UNDEBUG)

zmpctl_add_plugin(simbody KIND backend
  SOURCES
    simbody_backend.cpp
    simbody_params.cpp
    simbody_plugin.cpp
    $<TARGET_OBJECTS:zmpctl_simbody_engine>
  LIBS ${Simbody_LIBRARIES} zmpctl_sim_common)

# Version of the Simbody we compile against (its CMake package); describe() reports the
# run-time version from SimTK_version_simbody().
target_compile_definitions(zmpctl_simbody PRIVATE ZMPCTL_SIMBODY_VERSION="${Simbody_VERSION}")
