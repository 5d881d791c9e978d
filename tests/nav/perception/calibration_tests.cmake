# The camera-mount calibration's tests, on frames of the simulated Kinect v2.
autochair_gtest(nav_perception_calibration_tests unit
  ${CMAKE_CURRENT_LIST_DIR}/mount_calibration_test.cc
)
target_link_libraries(nav_perception_calibration_tests PRIVATE
  nav_perception_calibration hw_sim_camera)
