# nav/slam: CARMEN log parsing, synthetic odometry, submaps, scan matching (correlative search +
# Gauss-Newton refinement) and the local SLAM front end. May use nav/core, OpenCV and Eigen;
# zlib decodes gzip-compressed logs handed over as bytes (nav/ opens no files).
add_library(nav_slam STATIC
  carmen_log.cc
  correlative_search.cc
  hit_moments.cc
  icp_refinement.cc
  local_slam.cc
  odometry_noise.cc
  pose_refinement.cc
  probability_grid.cc
  range_scan.cc
  scan_crop.cc
  submap.cc
  trajectory_error.cc
)
target_link_libraries(nav_slam PUBLIC nav_core PRIVATE ZLIB::ZLIB)
