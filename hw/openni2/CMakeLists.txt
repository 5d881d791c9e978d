# OpenNI2 cameras (Asus Xtion, PrimeSense, Orbbec Astra, Kinect v1; hw/README.md).
# hw_openni2_core: frame conversion, device clock, reconnect state machine and the threaded
# camera, with no OpenNI dependency (tested on recorded frames everywhere).
add_library(hw_openni2_core STATIC
  camera_link.cc
  device_clock.cc
  openni2_camera.cc
  openni2_frames.cc
  openni2_options.cc
)
target_link_libraries(hw_openni2_core PUBLIC hw_core Threads::Threads
                                      PRIVATE opencv_core opencv_imgproc)

# hw_openni2: the device layer on OpenNI2 when libopenni2-dev was found
# (cmake/Dependencies.cmake), else a stand-in whose camera "openni2" is a clear error.
if(TARGET autochair::openni2)
  add_library(hw_openni2 STATIC openni2_device.cc openni2_open.cc)
  target_link_libraries(hw_openni2 PUBLIC hw_openni2_core PRIVATE autochair::openni2)
else()
  add_library(hw_openni2 STATIC openni2_unavailable.cc openni2_open.cc)
  target_link_libraries(hw_openni2 PUBLIC hw_openni2_core)
endif()
