# OpenNI2 camera: conversion on recorded frames, device clock, reconnect state machine (fake
# device layer), the threaded camera, options; the real OpenNI2 layer when it is built.
add_library(hw_openni2_test_support STATIC device_fixture.cc fake_device.cc)
target_link_libraries(hw_openni2_test_support PUBLIC hw_openni2_core hw_replay hw_sim
                                              GTest::gtest opencv_core opencv_imgproc)

# nlohmann_json: the options are parsed with the config's reader (server/config/options_json.h,
# header-only for that use).
autochair_gtest(hw_openni2_tests unit
  camera_link_test.cc
  openni2_camera_test.cc
  openni2_frames_test.cc
  openni2_options_test.cc
)
target_link_libraries(hw_openni2_tests PRIVATE hw_openni2_test_support
                                       nlohmann_json::nlohmann_json)

# The stand-in of builds without OpenNI2, in every build (it must not link hw_openni2).
autochair_gtest(hw_openni2_unavailable_tests unit
  openni2_unavailable_test.cc
  ${CMAKE_SOURCE_DIR}/hw/openni2/openni2_unavailable.cc
  ${CMAKE_SOURCE_DIR}/hw/openni2/openni2_open.cc
)
target_link_libraries(hw_openni2_unavailable_tests PRIVATE hw_openni2_core)

if(TARGET autochair::openni2)
  autochair_gtest(hw_openni2_device_tests unit openni2_device_test.cc)
  target_link_libraries(hw_openni2_device_tests PRIVATE hw_openni2 autochair::openni2)
endif()

# Camera "openni2" in the server: config, OpenDevices, /readyz.
autochair_gtest(hw_openni2_server_tests unit openni2_devices_test.cc)
target_link_libraries(hw_openni2_server_tests PRIVATE server_core hw_openni2_test_support)
