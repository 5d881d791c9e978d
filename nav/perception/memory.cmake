# The 3D obstacle memory (OctoMap) and the stock-PCL reference pipeline. Both keep their
# libraries out of their public headers, so only these sources pay for OctoMap's and PCL's
# headers.
add_library(nav_perception_memory STATIC
  ${CMAKE_CURRENT_LIST_DIR}/obstacle_memory.cc
  ${CMAKE_CURRENT_LIST_DIR}/obstacle_memory_tree.cc
)
target_link_libraries(nav_perception_memory PUBLIC nav_core PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(nav_perception_memory SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# Links PCL's library files rather than ${PCL_LIBRARIES}: Debian's pcl_features target carries
# VTK's visualisation targets in its link interface, and VTK::mpi needs MPI for C, a language
# this project does not enable, so generating fails. The .so files themselves need no VTK.
set(AUTOCHAIR_PCL_REFERENCE_LIBRARIES "")
foreach(component common octree filters features search kdtree segmentation)
  get_target_property(location pcl_${component} LOCATION)
  list(APPEND AUTOCHAIR_PCL_REFERENCE_LIBRARIES ${location})
endforeach()
add_library(nav_perception_reference STATIC ${CMAKE_CURRENT_LIST_DIR}/reference_pipeline.cc)
target_link_libraries(nav_perception_reference PUBLIC nav_core
                      PRIVATE ${AUTOCHAIR_PCL_REFERENCE_LIBRARIES})
target_include_directories(nav_perception_reference SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(nav_perception_reference PRIVATE ${PCL_DEFINITIONS})
