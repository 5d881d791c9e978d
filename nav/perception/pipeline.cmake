# The fast perception pipeline (steps 1-5 of the perception issue): Eigen only, no PCL.
add_library(nav_perception STATIC
  ${CMAKE_CURRENT_LIST_DIR}/depth_rays.cc
  ${CMAKE_CURRENT_LIST_DIR}/depth_to_cloud.cc
  ${CMAKE_CURRENT_LIST_DIR}/laser_scan.cc
  ${CMAKE_CURRENT_LIST_DIR}/normals.cc
  ${CMAKE_CURRENT_LIST_DIR}/obstacle_tracker.cc
  ${CMAKE_CURRENT_LIST_DIR}/perception_pipeline.cc
  ${CMAKE_CURRENT_LIST_DIR}/projection.cc
  ${CMAKE_CURRENT_LIST_DIR}/segmentation.cc
  ${CMAKE_CURRENT_LIST_DIR}/speckle_filter.cc
  ${CMAKE_CURRENT_LIST_DIR}/voxel_filter.cc
)
target_link_libraries(nav_perception PUBLIC nav_core)
