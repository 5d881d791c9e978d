# Every dependency is a Debian package (deploy/setup installs them); nothing is vendored.
# Each is linked only by the folders the design's dependency table allows.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(SQLite3 REQUIRED)
find_package(PCL 1.12 REQUIRED COMPONENTS common filters features segmentation search kdtree sample_consensus)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d)
find_package(octomap REQUIRED)
find_package(PkgConfig REQUIRED)
if(AUTOCHAIR_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
