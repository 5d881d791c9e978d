# Camera-mount calibration (issue 12): floor and wall planes by PCL RANSAC. PCL stays out of the
# public header. PCL's library files are linked rather than ${PCL_LIBRARIES}, for the reason
# given in memory.cmake (Debian's pcl_features target drags in VTK's MPI targets).
set(AUTOCHAIR_PCL_CALIBRATION_LIBRARIES "")
foreach(component common octree search kdtree sample_consensus)
  get_target_property(location pcl_${component} LOCATION)
  list(APPEND AUTOCHAIR_PCL_CALIBRATION_LIBRARIES ${location})
endforeach()
add_library(nav_perception_calibration STATIC ${CMAKE_CURRENT_LIST_DIR}/mount_calibration.cc)
target_link_libraries(nav_perception_calibration PUBLIC nav_perception
                      PRIVATE ${AUTOCHAIR_PCL_CALIBRATION_LIBRARIES})
target_include_directories(nav_perception_calibration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(nav_perception_calibration PRIVATE ${PCL_DEFINITIONS})
