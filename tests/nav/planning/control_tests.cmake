# The local controller's tests: units, closed loops against a simulated chair with latency
# (local_sim), and a printed step time.
autochair_gtest(nav_control_tests unit
  ${CMAKE_CURRENT_LIST_DIR}/line_tracking_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/local_controller_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/local_path_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/local_sim.cc
  ${CMAKE_CURRENT_LIST_DIR}/local_timing_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/moving_obstacle_test.cc
)
target_link_libraries(nav_control_tests PRIVATE nav_control)
