# libzmpctl_analyze: linear analysis and gain design behind `zmpctl analyze` (the command and
# the tests link it; plugins never do). It uses the laws' own header-only math (core/laws,
# zmpctl_law_math) and the welded-foot load split of the simulators (zmpctl_sim_common).
file(GLOB ZMPCTL_ANALYZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(zmpctl_analyze SHARED ${ZMPCTL_ANALYZE_SOURCES})
add_library(zmpctl::analyze ALIAS zmpctl_analyze)
target_include_directories(zmpctl_analyze
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(zmpctl_analyze PUBLIC zmpctl::core PRIVATE zmpctl_law_math zmpctl_sim_common)
set_target_properties(zmpctl_analyze PROPERTIES VERSION ${PROJECT_VERSION})
zmpctl_warnings(zmpctl_analyze)
install(TARGETS zmpctl_analyze LIBRARY DESTINATION lib)
