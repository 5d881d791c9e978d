autochair_gtest(nav_costmap_tests unit
  footprint_test.cc
)
target_link_libraries(nav_costmap_tests PRIVATE nav_costmap)
