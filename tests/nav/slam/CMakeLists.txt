# nav/slam's tests. slam_test_support (CARMEN files from disk, synthetic worlds and scans) is
# shared with the `slam` benchmark.
add_library(slam_test_support STATIC
  carmen_file.cc
  synthetic_scans.cc
)
target_link_libraries(slam_test_support PUBLIC nav_slam)

autochair_gtest(nav_slam_tests unit
  carmen_log_data_test.cc
  carmen_log_test.cc
  correlative_search_test.cc
  icp_refinement_test.cc
  local_slam_data_test.cc
  local_slam_test.cc
  odometry_noise_test.cc
  pose_refinement_test.cc
  probability_grid_test.cc
  scan_crop_test.cc
  synthetic_scans_test.cc
  trajectory_error_test.cc
)
target_link_libraries(nav_slam_tests PRIVATE slam_test_support ZLIB::ZLIB)
