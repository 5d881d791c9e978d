# The serial joystick emulator board: byte protocol and host-side drive (hw/README.md).
add_library(hw_serial STATIC
  board_clock.cc
  protocol.cc
  serial_drive.cc
  serial_port.cc
)
target_link_libraries(hw_serial PUBLIC hw_core)
