# nav/: the navigation stack as pure functions and plain classes. No sockets, files, threads
# or devices in here (tests/lint/layering_test.cc enforces the design's dependency table).
add_library(nav_core STATIC
  core/camera_model.cc
  core/chair_model.cc
  core/clock.cc
  core/grid_geometry.cc
  core/log.cc
  core/pose2.cc
)
target_link_libraries(nav_core PUBLIC Eigen3::Eigen Threads::Threads)
add_subdirectory(perception)
add_subdirectory(slam)
add_subdirectory(costmap)
add_subdirectory(planning)
add_subdirectory(doors)
add_subdirectory(executive)
