autochair_gtest(hw_camera_tests unit
  camera_timing_test.cc
  cpu_features_test.cc
  depth_camera_test.cc
  frame_hash_test.cc
  frame_shader_test.cc
  pixel_random_test.cc
  ray_caster_test.cc
  sensor_model_test.cc
  surface_texture_test.cc
)
target_link_libraries(hw_camera_tests PRIVATE hw_sim_camera)
