# The fast perception pipeline's tests, and the synthetic frames they (and the memory tests and
# the benchmark) render.
add_library(perception_test_support STATIC
  ${CMAKE_CURRENT_LIST_DIR}/synthetic_frames.cc
  ${CMAKE_CURRENT_LIST_DIR}/scene_metrics.cc
)
target_link_libraries(perception_test_support PUBLIC nav_core)

autochair_gtest(nav_perception_tests unit
  ${CMAKE_CURRENT_LIST_DIR}/bad_input_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/depth_to_cloud_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/laser_scan_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/obstacle_tracker_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/pipeline_reuse_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/pipeline_timing_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/scene_labelling_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/speckle_filter_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/synthetic_frames_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/voxel_filter_test.cc
)
target_link_libraries(nav_perception_tests PRIVATE nav_perception perception_test_support)

# Scoring against the simulated camera's ground truth (the benchmark and the world tests).
add_library(perception_sim_support STATIC ${CMAKE_CURRENT_LIST_DIR}/sim_truth.cc)
target_link_libraries(perception_sim_support PUBLIC perception_test_support hw_sim_camera)

autochair_gtest(nav_perception_sim_tests unit ${CMAKE_CURRENT_LIST_DIR}/sim_frames_test.cc)
target_link_libraries(nav_perception_sim_tests PRIVATE nav_perception perception_sim_support)
