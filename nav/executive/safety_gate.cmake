# The safety gate: the last stage before the driver, a pure function tested on its own.
add_library(nav_safety STATIC ${CMAKE_CURRENT_LIST_DIR}/safety_gate.cc)
target_link_libraries(nav_safety PUBLIC nav_costmap)
