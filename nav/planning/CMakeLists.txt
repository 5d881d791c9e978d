# nav/planning: the global planner (global.cmake → nav_planning) and the local controller
# (control.cmake → nav_control). May use nav/core and nav/costmap.
include(${CMAKE_CURRENT_SOURCE_DIR}/global.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/control.cmake OPTIONAL)
