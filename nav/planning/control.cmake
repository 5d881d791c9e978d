# The local controller: a sampled (DWA-style) path follower with latency compensation.
add_library(nav_control STATIC
  ${CMAKE_CURRENT_LIST_DIR}/local_controller.cc
  ${CMAKE_CURRENT_LIST_DIR}/local_controller_yield.cc
  ${CMAKE_CURRENT_LIST_DIR}/line_tracking.cc
  ${CMAKE_CURRENT_LIST_DIR}/local_path.cc
)
target_link_libraries(nav_control PUBLIC nav_costmap)
