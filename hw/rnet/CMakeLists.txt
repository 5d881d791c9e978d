# R-net joystick emulation over SocketCAN: frame layout, CAN bus access, host-side drive
# (hw/README.md, "R-net joystick emulation (SocketCAN)").
add_library(hw_rnet STATIC
  rnet_drive.cc
  rnet_frames.cc
  socket_can_bus.cc
)
# Threads: RnetDriveThread, the 10 ms pump the 10 Hz tick cannot be.
target_link_libraries(hw_rnet PUBLIC hw_core Threads::Threads)
