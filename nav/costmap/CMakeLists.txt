# nav/costmap: cost grids, the chair's footprint, layers (static, obstacle, voxel, zones,
# inflation), the layered global and rolling local costmaps. Depends on nav/core only.
add_library(nav_costmap STATIC
  bounds.cc
  costmap.cc
  costmap_options.cc
  costmap_stack.cc
  footprint.cc
  inflation.cc
  inflation_layer.cc
  layer.cc
  layered_costmap.cc
  obstacle_layer.cc
  raytrace.cc
  static_layer.cc
  voxel_layer.cc
  zone_layer.cc
)
target_link_libraries(nav_costmap PUBLIC nav_core)
