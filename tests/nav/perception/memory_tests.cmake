# Tests of the 3D obstacle memory and the reference pipeline, on analytic scenes rendered by
# reference_test_scene.h.
autochair_gtest(nav_perception_memory_tests unit
  ${CMAKE_CURRENT_LIST_DIR}/obstacle_memory_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/reference_pipeline_test.cc
)
target_link_libraries(nav_perception_memory_tests PRIVATE
  nav_perception_memory nav_perception_reference)
