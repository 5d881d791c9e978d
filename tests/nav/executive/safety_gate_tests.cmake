autochair_gtest(nav_safety_tests unit ${CMAKE_CURRENT_LIST_DIR}/safety_gate_test.cc)
target_link_libraries(nav_safety_tests PRIVATE nav_safety)
