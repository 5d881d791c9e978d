# Test support shared with the `plan` benchmark: ASCII map fixtures and the reference Dijkstra.
add_library(planning_test_support STATIC
  ${CMAKE_CURRENT_LIST_DIR}/ascii_map.cc
  ${CMAKE_CURRENT_LIST_DIR}/rectangle_reachability.cc
  ${CMAKE_CURRENT_LIST_DIR}/reference_dijkstra.cc
)
target_link_libraries(planning_test_support PUBLIC nav_costmap)

autochair_gtest(nav_planning_global_tests unit
  ${CMAKE_CURRENT_LIST_DIR}/global_planner_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/grid_search_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/lane_keeping_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/path_smoothing_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/planner_statistics_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/rectangle_reachability_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/route_planner_test.cc
)
target_link_libraries(nav_planning_global_tests PRIVATE nav_planning planning_test_support)
