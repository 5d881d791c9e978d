autochair_gtest(nav_executive_tests unit
  ${CMAKE_CURRENT_SOURCE_DIR}/navigator_test.cc
)
target_link_libraries(nav_executive_tests PRIVATE nav_executive)
