#The wheelchair driver : Twist->joystick deflections(PID on wheel speeds), wheel odometry.
add_library(hw_driver STATIC encoder_monitor.cc frame_monitor.cc wheel_odometry.cc wheelchair_driver.cc)
    target_link_libraries(hw_driver PUBLIC hw_core)
