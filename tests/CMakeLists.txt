# Tests mirror the source tree. Labels: unit (pure code), integration (real processes and
# sockets), lint (formatting, layering), package (the .deb and its systemd unit, tests/deploy),
# fuzz (the libFuzzer targets, tests/fuzz).
# `ctest` with no label runs them all.
include(GoogleTest)

function(autochair_gtest name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    AUTOCHAIR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    AUTOCHAIR_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    AUTOCHAIR_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(hw)
add_subdirectory(nav/perception)
add_subdirectory(nav/slam)
add_subdirectory(nav/costmap)
add_subdirectory(nav/planning)
add_subdirectory(nav/doors)
add_subdirectory(nav/executive)

autochair_gtest(nav_core_tests unit
  nav/core/camera_model_test.cc
  nav/core/chair_model_test.cc
  nav/core/clock_test.cc
  nav/core/grid_test.cc
  nav/core/log_test.cc
  nav/core/option_ranges_test.cc
  nav/core/pose2_test.cc
  nav/core/stamped_test.cc
  nav/core/status_test.cc
  nav/core/twist_motion_test.cc
)
target_link_libraries(nav_core_tests PRIVATE nav_core)

autochair_gtest(maps_tests unit
  maps/accounts_test.cc
  maps/database_test.cc
  maps/map_server_formats_test.cc
  maps/map_server_io_test.cc
  maps/map_store_test.cc
  maps/migration_test.cc
  maps/migration_upgrade_test.cc
)
target_link_libraries(maps_tests PRIVATE maps SQLite::SQLite3)

autochair_gtest(server_tests unit
  server/app/data_dir_test.cc
  server/config/config_test.cc
  server/config/options_json_test.cc
  server/http/http_types_test.cc
  server/http/request_handler_test.cc
  server/http/tls_test.cc
  server/runtime/async_sim_camera_test.cc
  server/runtime/door_mission_test.cc
  server/runtime/lockstep_runner_test.cc
  server/runtime/perception_stage_test.cc
  server/runtime/realtime_runner_test.cc
  server/runtime/runtime_test.cc
  server/runtime/stack_test.cc
)
target_link_libraries(server_tests PRIVATE server_core)

autochair_gtest(server_calibrate_camera_tests unit server/app/calibrate_camera_test.cc)
target_link_libraries(server_calibrate_camera_tests PRIVATE server_core)

autochair_gtest(server_service_notifier_tests unit server/app/service_notifier_test.cc)
target_link_libraries(server_service_notifier_tests PRIVATE server_core)

# The Debian package and the systemd unit (label package).
add_subdirectory(deploy)

# fake_board.cc: the serial board on a pseudo-terminal (util: openpty), to check that the
# doctor's drive check sends nothing but neutral commands.
autochair_gtest(server_doctor_tests unit server/app/doctor_test.cc hw/serial/fake_board.cc)
target_link_libraries(server_doctor_tests PRIVATE server_core util)

autochair_gtest(api_tests unit
  server/api/api_error_test.cc
  server/api/api_handler_test.cc
  server/api/api_loopback_test.cc
  server/api/security_test.cc
  server/api/telemetry_test.cc
  server/api/ws_hub_test.cc
  server/api/ws_messages_test.cc
)
target_link_libraries(api_tests PRIVATE server_core)

# Durability: the real autochaird killed at random and starved of disk (label integration).
add_subdirectory(server/durability)

autochair_gtest(nav_scenario_tests integration server/runtime/nav_scenarios_test.cc)
target_link_libraries(nav_scenario_tests PRIVATE server_core)
autochair_gtest(fault_injection_tests integration server/runtime/fault_injection_test.cc)
target_link_libraries(fault_injection_tests PRIVATE server_core)

autochair_gtest(bench_tests unit bench/bench_suite_test.cc)
autochair_gtest(door_trial_tests integration bench/door_trials_test.cc)
target_link_libraries(door_trial_tests PRIVATE bench_lib)
target_link_libraries(bench_tests PRIVATE bench_lib)

autochair_gtest(lint_tests lint lint/layering_test.cc lint/layering.cc)

# The benchmark tool.
add_library(bench_lib STATIC
  bench/bench_suite.cc
  bench/runtime_suite.cc
  bench/perception_suite.cc
  bench/door_trials.cc
  bench/doors_suite.cc
  bench/nav_suite.cc
  bench/plan_suite.cc
  bench/sim_suite.cc
  bench/server_suite.cc
  bench/slam_suite.cc
)
target_link_libraries(bench_lib PUBLIC server_core nav_perception nav_perception_memory
                                        nav_perception_reference perception_sim_support
                                        nav_planning maps planning_test_support
                                        slam_test_support)
add_executable(autochair-bench bench/bench_main.cc)
target_link_libraries(autochair-bench PRIVATE bench_lib)

# Whole-program checks: the built binaries driven as a user would.
add_test(NAME cli.autochaird COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server/app/cli_test.sh
         $<TARGET_FILE:autochaird>)
add_test(NAME cli.autochair_bench COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_cli_test.sh
         $<TARGET_FILE:autochair-bench>)
set_tests_properties(cli.autochaird cli.autochair_bench PROPERTIES LABELS integration TIMEOUT 120)

# libFuzzer targets (tests/fuzz/README.md): a clang build tree of their own in build/fuzz, then
# 20 s of fuzzing each; fails on any crash, leak or sanitizer report (label fuzz).
add_test(NAME fuzz.short COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh 20)
set_tests_properties(fuzz.short PROPERTIES LABELS fuzz TIMEOUT 1800 RUN_SERIAL TRUE
                     ENVIRONMENT "AUTOCHAIR_FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz")

add_test(NAME lint.clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lint/check_format.sh
         ${CMAKE_SOURCE_DIR})
set_tests_properties(lint.clang_format PROPERTIES LABELS lint)

# Browser tests of web/: Playwright (tests/e2e/node_modules, from deploy/setup) drives Debian's
# Chromium against autochaird in simulation; screenshots land in build/e2e/. The chair drives in
# real time, so the suite runs alone.
add_test(NAME e2e.web COMMAND node --test --test-concurrency=1
         ${CMAKE_CURRENT_SOURCE_DIR}/e2e/e2e.test.mjs)
set_tests_properties(e2e.web PROPERTIES LABELS e2e TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT
  "AUTOCHAIRD=$<TARGET_FILE:autochaird>;E2E_OUT=${CMAKE_BINARY_DIR}/e2e;AUTOCHAIR_SOURCE_DIR=${CMAKE_SOURCE_DIR};AUTOCHAIR_SHARED_DATA_DIR=${CMAKE_SOURCE_DIR}/../shared/data")
