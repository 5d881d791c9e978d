# hw/: devices (camera, drive) behind interfaces, the wheelchair driver and the simulator.
# May use nav/core only (tests/lint/layering_test.cc).
add_library(hw_core STATIC drive_types.cc)
target_link_libraries(hw_core PUBLIC nav_core)

add_subdirectory(sim)
add_subdirectory(serial)
add_subdirectory(rnet)
add_subdirectory(driver)
add_subdirectory(replay)
add_subdirectory(openni2)
