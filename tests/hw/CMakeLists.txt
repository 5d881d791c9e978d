autochair_gtest(hw_world_tests unit
  sim/bundled_worlds_test.cc
  sim/scene_test.cc
  sim/world_loader_test.cc
  sim/world_test.cc
)
target_link_libraries(hw_world_tests PRIVATE hw_sim_world)

autochair_gtest(hw_dynamics_tests unit
  sim/chair_dynamics_test.cc
  sim/collision_test.cc
  sim/world_map_test.cc
)
target_link_libraries(hw_dynamics_tests PRIVATE hw_sim_dynamics)

autochair_gtest(hw_sim_tests unit sim/simulator_test.cc)
target_link_libraries(hw_sim_tests PRIVATE hw_sim)

autochair_gtest(hw_driver_tests unit
  driver/encoder_monitor_test.cc
  driver/frame_monitor_test.cc
  driver/wheel_odometry_test.cc
  driver/wheelchair_driver_test.cc
)
target_link_libraries(hw_driver_tests PRIVATE hw_driver hw_sim_dynamics)

autochair_gtest(hw_replay_tests unit replay/replay_camera_test.cc)
target_link_libraries(hw_replay_tests PRIVATE hw_replay)

add_subdirectory(serial)
add_subdirectory(rnet)
add_subdirectory(openni2)
add_subdirectory(sim/camera)
