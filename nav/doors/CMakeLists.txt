# nav/doors: doorway detection on the 3D obstacle cloud (issue 6). May use nav/core,
# nav/perception and PCL; PCL stays out of the public headers, so only these sources pay for it.
# PCL's library files are linked rather than ${PCL_LIBRARIES}, for the reason given in
# nav/perception/memory.cmake (Debian's pcl_features target drags in VTK's MPI targets).
set(AUTOCHAIR_PCL_DOORS_LIBRARIES "")
foreach(component common octree filters search kdtree sample_consensus segmentation)
  get_target_property(location pcl_${component} LOCATION)
  list(APPEND AUTOCHAIR_PCL_DOORS_LIBRARIES ${location})
endforeach()
add_library(nav_doors STATIC
  cloud_prep.cc
  door_candidate.cc
  door_detector.cc
  door_edges.cc
  door_estimate.cc
  door_path.cc
  door_selection.cc
  door_validation.cc
  double_plane.cc
  facing_leaves.cc
  single_plane.cc
  wall_clusters.cc
  wall_extraction.cc
  wall_line.cc
)
target_link_libraries(nav_doors PUBLIC nav_core nav_perception
                      PRIVATE ${AUTOCHAIR_PCL_DOORS_LIBRARIES})
target_include_directories(nav_doors SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(nav_doors PRIVATE ${PCL_DEFINITIONS})
