# The door detector's tests, on ray-cast synthetic doorways (door_cloud_generator.h).
add_library(door_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/door_cloud_generator.cc)
target_link_libraries(door_test_support PUBLIC nav_core)

autochair_gtest(nav_doors_tests unit
  ${CMAKE_CURRENT_SOURCE_DIR}/door_cloud_generator_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/door_detector_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/door_edges_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/door_estimate_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/door_options_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/door_path_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/door_selection_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/door_timing_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/door_validation_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/facing_leaves_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/wall_extraction_test.cc
)
target_link_libraries(nav_doors_tests PRIVATE nav_doors door_test_support)
