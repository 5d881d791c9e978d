# nav/perception: depth frames to labelled clouds, 2D obstacles, drop-offs, a scan, and the
# 3D obstacle memory. May use nav/core, PCL and OctoMap.
include(${CMAKE_CURRENT_SOURCE_DIR}/pipeline.cmake)  # target nav_perception (the fast pipeline)
include(${CMAKE_CURRENT_SOURCE_DIR}/memory.cmake)    # targets nav_perception_memory, nav_perception_reference
include(${CMAKE_CURRENT_SOURCE_DIR}/calibration.cmake)  # target nav_perception_calibration
