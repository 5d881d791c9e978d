# libFuzzer targets (tests/fuzz/README.md). With AUTOCHAIR_FUZZ=ON (clang only) every library is
# built with coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer, and
# `cmake --build <dir> --target fuzz_targets` builds the fuzz targets and only the libraries
# they need. The build is its own tree (tests/fuzz/run.sh keeps it in build/fuzz): the main
# build uses gcc.
#
# The targets link small library sets of their own, not server_core: the HTTP target compiles
# server/api, the HTTP types and the runtime queue, and never the perception, SLAM or planning
# code (PCL, OpenCV, OctoMap), which would triple the build for code no input reaches.
if(NOT AUTOCHAIR_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AUTOCHAIR_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

# -O1 with assertions on (no NDEBUG): the design's invariant checks are part of what fuzzing
# tests. Line tables only, for symbolized reports at little compile cost.
set(CMAKE_CXX_FLAGS_RELEASE "-O1 -gline-tables-only")
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=address,undefined)

set(AUTOCHAIR_FUZZ_DIR ${CMAKE_SOURCE_DIR}/tests/fuzz)
add_custom_target(fuzz_targets)

# autochair_fuzz(NAME SOURCES... LIBS libs...): tests/fuzz/NAME_fuzz.cc -> bin/NAME_fuzz.
function(autochair_fuzz name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name}_fuzz ${AUTOCHAIR_FUZZ_DIR}/${name}_fuzz.cc ${F_SOURCES})
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets ${name}_fuzz)
endfunction()

# Parsers with a target of their own, shared with the HTTP target (compiled once).
add_library(fuzz_ws_messages STATIC EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/server/api/ws_messages.cc)
target_link_libraries(fuzz_ws_messages PUBLIC nav_core nlohmann_json::nlohmann_json)
add_library(fuzz_map_transfer STATIC EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/server/api/map_transfer.cc)
target_link_libraries(fuzz_map_transfer PUBLIC maps nav_costmap)

# The API without the navigation stack: routes, auth, rate limits, jobs, the WebSocket hub, and
# the runtime's command queue (a runtime with no stages, as in tests/server/api/api_fixture.h).
file(GLOB AUTOCHAIR_FUZZ_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/server/api/*.cc)
list(REMOVE_ITEM AUTOCHAIR_FUZZ_API_SOURCES ${CMAKE_SOURCE_DIR}/server/api/ws_messages.cc
     ${CMAKE_SOURCE_DIR}/server/api/map_transfer.cc)
add_library(fuzz_api STATIC EXCLUDE_FROM_ALL
  ${AUTOCHAIR_FUZZ_API_SOURCES}
  ${CMAKE_SOURCE_DIR}/server/http/http_types.cc
  ${CMAKE_SOURCE_DIR}/server/http/request_handler.cc
  ${CMAKE_SOURCE_DIR}/server/runtime/runtime.cc
  ${CMAKE_SOURCE_DIR}/server/runtime/thread_priority.cc
)
target_link_libraries(fuzz_api PUBLIC fuzz_ws_messages fuzz_map_transfer maps nav_costmap
                                      nav_executive nlohmann_json::nlohmann_json Boost::headers
                                      Threads::Threads OpenSSL::SSL)
# The WebSocket sessions (Beast websocket over TCP and TLS) are a third of this build at -O1
# with coverage, and no HTTP input reaches them: -O0, sanitizers on, no coverage. Their message
# parser is ws_messages.cc, fuzzed on its own.
set_source_files_properties(${CMAKE_SOURCE_DIR}/server/api/ws_hub.cc PROPERTIES
                            COMPILE_OPTIONS "-O0;-fno-sanitize=fuzzer-no-link")

autochair_fuzz(http LIBS fuzz_api)
autochair_fuzz(ws_message LIBS fuzz_ws_messages)
autochair_fuzz(map_import LIBS fuzz_map_transfer)
autochair_fuzz(world LIBS hw_sim_world)
# Each section's Validate() lives with its module: the config links the modules' option code
# (and with it their libraries, short of perception, SLAM and doors).
autochair_fuzz(config SOURCES ${CMAKE_SOURCE_DIR}/server/config/config.cc
                              ${CMAKE_SOURCE_DIR}/server/config/options_json.cc
                              ${CMAKE_SOURCE_DIR}/server/http/tls_context.cc
               LIBS hw_sim_camera hw_serial hw_rnet hw_openni2 nav_costmap nav_safety nav_control
                    nav_perception_memory OpenSSL::SSL nlohmann_json::nlohmann_json)
autochair_fuzz(serial LIBS hw_serial)
