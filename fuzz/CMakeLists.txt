# libFuzzer target for the robot protocol decoder. Needs clang (-fsanitize=fuzzer). Either part
# of the main build when the compiler is clang (top-level CMakeLists.txt), or configured alone:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
#   build-fuzz/fuzz_robot_protocol -max_total_time=60 build-fuzz/corpus
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(zmpctl_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(Boost 1.74 REQUIRED)  # header-only: CRC
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "fuzz: not clang (${CMAKE_CXX_COMPILER_ID}); the fuzz target is not built")
  return()
endif()

get_filename_component(ZMPCTL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
# The decoder is compiled into the target itself (not linked from libzmpctl_core) so that all
# of it is instrumented for coverage and the sanitizers.
add_executable(fuzz_robot_protocol fuzz_robot_protocol.cpp ${ZMPCTL_ROOT}/sims/robot/wire/protocol.cpp)
target_include_directories(fuzz_robot_protocol PRIVATE ${ZMPCTL_ROOT}/core/include ${ZMPCTL_ROOT}/sims/robot/wire/include)
target_link_libraries(fuzz_robot_protocol PRIVATE Boost::boost)
target_compile_options(fuzz_robot_protocol PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(fuzz_robot_protocol PRIVATE -fsanitize=fuzzer,address,undefined)

# Seed corpus: one valid frame of each kind, so that the fuzzer starts past the CRC.
add_executable(fuzz_robot_protocol_seeds make_seeds.cpp ${ZMPCTL_ROOT}/sims/robot/wire/protocol.cpp)
target_include_directories(fuzz_robot_protocol_seeds PRIVATE ${ZMPCTL_ROOT}/core/include ${ZMPCTL_ROOT}/sims/robot/wire/include)
target_link_libraries(fuzz_robot_protocol_seeds PRIVATE Boost::boost)

# libFuzzer target for the config loader (scenario + robot JSON + --set overrides), the code
# `zmpctl validate` runs, compiled in so that all of it is instrumented. Seeds: the shipped
# configs (make_config_seeds).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  find_package(nlohmann_json 3.10 REQUIRED)
endif()
set(ZMPCTL_CONFIG_SOURCES
  ${ZMPCTL_ROOT}/core/src/scenario.cpp ${ZMPCTL_ROOT}/core/src/model.cpp ${ZMPCTL_ROOT}/core/src/json_reader.cpp
  ${ZMPCTL_ROOT}/core/src/json_text.cpp ${ZMPCTL_ROOT}/core/src/phase_templates.cpp ${ZMPCTL_ROOT}/core/src/error.cpp
  ${ZMPCTL_ROOT}/core/src/signal.cpp ${ZMPCTL_ROOT}/core/src/cop_position.cpp
  ${ZMPCTL_ROOT}/core/src/actuator_block.cpp ${ZMPCTL_ROOT}/core/src/actuator_classes.cpp)
add_executable(fuzz_config fuzz_config.cpp ${ZMPCTL_CONFIG_SOURCES})
target_include_directories(fuzz_config PRIVATE ${ZMPCTL_ROOT}/core/include ${ZMPCTL_ROOT}/core/src)
target_link_libraries(fuzz_config PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(fuzz_config PRIVATE ZMPCTL_FUZZ_SCENARIO_FILE="${ZMPCTL_ROOT}/configs/scenarios/fuzz_input.json")
target_compile_options(fuzz_config PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)

add_executable(fuzz_config_seeds make_config_seeds.cpp)
target_link_libraries(fuzz_config_seeds PRIVATE nlohmann_json::nlohmann_json)
