autochair_gtest(hw_rnet_tests unit
  fake_can_bus.cc
  rnet_drive_test.cc
  rnet_frames_test.cc
  socket_can_bus_test.cc
)
# nlohmann_json: the options are parsed with the config's reader (server/config/options_json.h,
# header-only for that use).
target_link_libraries(hw_rnet_tests PRIVATE hw_rnet nlohmann_json::nlohmann_json)
