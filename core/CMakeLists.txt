# libzmpctl_core.so: the framework only -- the SDK's model, kinematics and errors that plugins
# use, and the host: config reader, plugin loader, phase machine, runner, recorder.
# Tools (comparison, emulator, wire protocol) are libraries of their own that plugins never load.
file(GLOB ZMPCTL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(zmpctl_core SHARED ${ZMPCTL_CORE_SOURCES})
add_library(zmpctl::core ALIAS zmpctl_core)
target_include_directories(zmpctl_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(zmpctl_core
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE Boost::boost zmpctl_valijson PkgConfig::ZSTD ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_definitions(zmpctl_core PRIVATE BOOST_DLL_USE_STD_FS
  ZMPCTL_INSTALL_PLUGIN_RELDIR="${CMAKE_INSTALL_LIBDIR}/zmpctl")
set_target_properties(zmpctl_core PROPERTIES OUTPUT_NAME zmpctl_core EXPORT_NAME core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
zmpctl_warnings(zmpctl_core)
add_dependencies(zmpctl_core zmpctl_sdk_version)  # zmpctl/version.hpp
# zmpctl/build_info.hpp: the git commit of the build, for the provenance of every output
# (core/src/provenance.cpp); re-read at every build, rewritten only when it changes.
add_custom_target(zmpctl_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${PROJECT_BINARY_DIR}/include/zmpctl/build_info.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/ZmpctlBuildInfo.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/include/zmpctl/build_info.hpp
  COMMENT "zmpctl: build commit")
add_dependencies(zmpctl_core zmpctl_build_info)

# Header-only law math shared by the law plugins and the analysis (core/laws).
add_subdirectory(laws)

# Linear analysis and gain design behind `zmpctl analyze` (core/analyze).
add_subdirectory(analyze)

# The comparison library (signals, alignment, verdicts, report) behind `zmpctl compare`.
add_subdirectory(compare)

# The viewer (run/compare directories to one self-contained HTML page) behind `zmpctl view`.
add_subdirectory(view)
# What the command line shares with zmpctl-sweep-mpi: child processes and gnuplot (core/app).
add_library(zmpctl_app_support STATIC app/child_process.cpp app/gnuplot.cpp)
target_include_directories(zmpctl_app_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app)
zmpctl_warnings(zmpctl_app_support)

# Sweeps and Monte Carlo behind `zmpctl sweep` and zmpctl-sweep-mpi (core/sweep).
add_subdirectory(sweep)
# Robot logs played back through the controller and the simulators, behind `zmpctl replay`.
add_subdirectory(replay)

# The command line, one file per subcommand.
file(GLOB ZMPCTL_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
list(REMOVE_ITEM ZMPCTL_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/app/child_process.cpp ${CMAKE_CURRENT_SOURCE_DIR}/app/gnuplot.cpp)
add_executable(zmpctl ${ZMPCTL_APP_SOURCES})
# cmd_convert: the core's MCAP log writer and reader (core/src/mcap_log.hpp, mcap_reader.hpp).
target_include_directories(zmpctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(zmpctl PRIVATE zmpctl::core zmpctl_compare zmpctl_view zmpctl_replay zmpctl_emulator zmpctl::analyze zmpctl_sweep zmpctl_app_support CLI11::CLI11)
# (sims/robot/CMakeLists.txt adds the emulate subcommand's source.)
set_target_properties(zmpctl PROPERTIES BUILD_RPATH "$ORIGIN/../lib"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
zmpctl_warnings(zmpctl)
