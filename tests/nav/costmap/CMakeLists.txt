autochair_gtest(nav_costmap_tests unit
  costmap_stack_test.cc
  footprint_test.cc
  inflation_test.cc
  layers_test.cc
)
target_link_libraries(nav_costmap_tests PRIVATE nav_costmap)
