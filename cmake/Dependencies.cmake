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
find_package(yaml-cpp 0.7 REQUIRED)  # map_server map metadata (maps/)
find_package(PNG REQUIRED)           # map images and stored map versions (maps/)
find_package(OpenSSL REQUIRED)       # token hashing and random tokens (maps/accounts)
find_package(ZLIB REQUIRED)          # gzip-compressed CARMEN logs (nav/slam)
find_package(PkgConfig REQUIRED)
# sd_notify(3): readiness, watchdog and stopping for the systemd unit (server/app/service_notifier).
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
if(AUTOCHAIR_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# OpenNI2 cameras (hw/openni2), optional: Debian's libopenni2-dev (deploy/setup installs it).
# Without it camera "openni2" is refused at config load; AUTOCHAIR_WITH_OPENNI2=OFF forces that.
option(AUTOCHAIR_WITH_OPENNI2 "Build the OpenNI2 camera when libopenni2-dev is found" ON)
if(AUTOCHAIR_WITH_OPENNI2)
  pkg_check_modules(OPENNI2 QUIET IMPORTED_TARGET libopenni2)
  if(OPENNI2_FOUND)
    add_library(autochair::openni2 ALIAS PkgConfig::OPENNI2)
  else()
    find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2)
    find_library(OPENNI2_LIBRARY OpenNI2)
    if(OPENNI2_INCLUDE_DIR AND OPENNI2_LIBRARY)
      add_library(autochair::openni2 INTERFACE IMPORTED)
      set_target_properties(autochair::openni2 PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${OPENNI2_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "${OPENNI2_LIBRARY}")
    endif()
  endif()
endif()
if(TARGET autochair::openni2)
  message(STATUS "OpenNI2 found: camera \"openni2\" is built")
else()
  message(STATUS "OpenNI2 not found (libopenni2-dev): camera \"openni2\" is not built")
endif()
