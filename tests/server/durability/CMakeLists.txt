# The real autochaird under SIGKILL, a full disk and a read-only data folder. The tests start
# build/bin/autochaird, so they depend on it; they load both cores, so they run alone.

# LD_PRELOAD shim that fails writes in one folder, as a file system gone read-only does.
add_library(durability_fault_shim MODULE fault_shim.cc)
target_link_libraries(durability_fault_shim PRIVATE ${CMAKE_DL_LIBS})

add_executable(durability_tests
  durability_support.cc
  kill_test.cc
  storage_faults_test.cc
)
target_link_libraries(durability_tests PRIVATE GTest::gtest_main maps hw_sim_dynamics
                                               SQLite::SQLite3 nlohmann_json::nlohmann_json)
target_compile_definitions(durability_tests PRIVATE
  AUTOCHAIR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  AUTOCHAIR_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  AUTOCHAIR_FAULT_SHIM="$<TARGET_FILE:durability_fault_shim>")
add_dependencies(durability_tests autochaird durability_fault_shim)
gtest_discover_tests(durability_tests PROPERTIES LABELS integration RUN_SERIAL TRUE TIMEOUT 400
                     DISCOVERY_TIMEOUT 60)
