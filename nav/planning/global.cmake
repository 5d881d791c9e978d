# The global planner: cost-aware A*, shortcuts and smoothing on the global costmap.
add_library(nav_planning STATIC
  ${CMAKE_CURRENT_LIST_DIR}/coarse_heuristic.cc
  ${CMAKE_CURRENT_LIST_DIR}/cost_model.cc
  ${CMAKE_CURRENT_LIST_DIR}/global_planner.cc
  ${CMAKE_CURRENT_LIST_DIR}/lane_keeping.cc
  ${CMAKE_CURRENT_LIST_DIR}/narrow_passage.cc
  ${CMAKE_CURRENT_LIST_DIR}/route_planner.cc
  ${CMAKE_CURRENT_LIST_DIR}/grid_search.cc
  ${CMAKE_CURRENT_LIST_DIR}/path_smoothing.cc
)
target_link_libraries(nav_planning PUBLIC nav_costmap)
