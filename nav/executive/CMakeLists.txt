# nav/executive: the safety gate (safety_gate.cmake → nav_safety) and the navigator
# (navigator.cmake → nav_executive).
include(${CMAKE_CURRENT_SOURCE_DIR}/safety_gate.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/navigator.cmake OPTIONAL)
