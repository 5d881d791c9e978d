autochair_gtest(hw_serial_tests unit
  board_clock_test.cc
  fake_board.cc
  heartbeat_test.cc
  protocol_test.cc
  serial_drive_test.cc
)
# util: openpty for the fake board's pseudo-terminal.
target_link_libraries(hw_serial_tests PRIVATE hw_serial util)
