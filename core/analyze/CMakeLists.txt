# libzmpctl_analyze: linear analysis and gain design behind `zmpctl analyze` (the command and
# the tests link it; plugins never do). It reads two header-only pieces of law math from the
# plugins themselves, so the analysis uses the laws' own equations.
file(GLOB ZMPCTL_ANALYZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(zmpctl_analyze SHARED ${ZMPCTL_ANALYZE_SOURCES})
add_library(zmpctl::analyze ALIAS zmpctl_analyze)
target_include_directories(zmpctl_analyze
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/plugins/law_cop_balance ${PROJECT_SOURCE_DIR}/plugins/law_cop_weight_shift)
target_link_libraries(zmpctl_analyze PUBLIC zmpctl::core)
set_target_properties(zmpctl_analyze PROPERTIES VERSION ${PROJECT_VERSION})
zmpctl_warnings(zmpctl_analyze)
install(TARGETS zmpctl_analyze LIBRARY DESTINATION lib)
