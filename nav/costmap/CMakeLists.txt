# nav/costmap: cost grids, the chair's footprint, layers (static, obstacle, voxel, zones,
# inflation), the layered global and rolling local costmaps. Depends on nav/core only.
add_library(nav_costmap STATIC
  costmap.cc
  footprint.cc
)
target_link_libraries(nav_costmap PUBLIC nav_core)
