# The simulated RGB-D camera (Kinect v2 model): ray casting over a spatial index.
add_library(hw_sim_camera STATIC
  cpu_features.cc
  depth_camera.cc
  depth_rows.cc
  frame_shader.cc
  pixel_random.cc
  primitive_grid.cc
  ray_caster.cc
  ray_geometry.cc
  surface_texture.cc
  view_bins.cc
)
target_link_libraries(hw_sim_camera PUBLIC hw_sim_world)
