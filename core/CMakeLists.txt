# libzmpctl_core.so: interfaces, model, loader, config, phase machine, runner, recorder.
file(GLOB ZMPCTL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(zmpctl_core SHARED ${ZMPCTL_CORE_SOURCES})
add_library(zmpctl::core ALIAS zmpctl_core)
target_include_directories(zmpctl_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(zmpctl_core
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE Boost::boost zmpctl_valijson ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_definitions(zmpctl_core PRIVATE BOOST_DLL_USE_STD_FS)
set_target_properties(zmpctl_core PROPERTIES OUTPUT_NAME zmpctl_core VERSION ${PROJECT_VERSION})
zmpctl_warnings(zmpctl_core)
install(TARGETS zmpctl_core EXPORT zmpctlTargets LIBRARY DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
install(EXPORT zmpctlTargets NAMESPACE zmpctl:: DESTINATION lib/cmake/zmpctl)

add_subdirectory(analyze)

# The command line.
file(GLOB ZMPCTL_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(zmpctl ${ZMPCTL_APP_SOURCES})
target_link_libraries(zmpctl PRIVATE zmpctl::core zmpctl::analyze CLI11::CLI11)
set_target_properties(zmpctl PROPERTIES BUILD_RPATH "$ORIGIN/../lib" INSTALL_RPATH "$ORIGIN/../lib")
zmpctl_warnings(zmpctl)
install(TARGETS zmpctl RUNTIME DESTINATION bin)
