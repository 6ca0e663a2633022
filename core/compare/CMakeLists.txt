# libzmpctl_compare: what `zmpctl compare` needs (signals, alignment, verdicts, report).
# A tool, not framework: only the command line and the tests link it, plugins never load it.
file(GLOB ZMPCTL_COMPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(zmpctl_compare STATIC ${ZMPCTL_COMPARE_SOURCES})
target_include_directories(zmpctl_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(zmpctl_compare PUBLIC zmpctl::core)
zmpctl_warnings(zmpctl_compare)
