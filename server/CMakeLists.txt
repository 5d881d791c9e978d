# server/: configuration, the runtime that ticks the stack, HTTP/WebSocket, and main.
add_library(server_core STATIC
  api/api_error.cc
  api/api_json.cc
  api/api_server.cc
  api/jobs.cc
  api/map_edits.cc
  api/map_transfer.cc
  api/metrics.cc
  api/openapi.cc
  api/rate_limiter.cc
  api/router.cc
  api/routes_accounts.cc
  api/routes_maps.cc
  api/routes_motion.cc
  api/routes_places.cc
  api/routes_system.cc
  api/telemetry.cc
  api/ws_hub.cc
  api/ws_messages.cc
  app/app.cc
  app/calibrate_camera.cc
  app/data_dir.cc
  app/doctor.cc
  app/service_notifier.cc
  config/config.cc
  config/options_json.cc
  http/http_listener.cc
  http/http_session.cc
  http/http_types.cc
  http/request_handler.cc
  http/static_site.cc
  http/tls_context.cc
  runtime/lockstep_runner.cc
  runtime/realtime_runner.cc
  runtime/pose_history.cc
  runtime/runtime.cc
  runtime/async_sim_camera.cc
  runtime/devices.cc
  runtime/stack.cc
  runtime/stages/device_stages.cc
  runtime/stages/localization_stage.cc
  runtime/stages/door_mission.cc
  runtime/stages/nav_stage.cc
  runtime/stages/perception_stage.cc
  runtime/stages/recorder_stage.cc
  runtime/teleop_stage.cc
  runtime/thread_priority.cc
)
target_link_libraries(server_core PUBLIC
  nav_core maps hw_sim hw_driver hw_replay hw_openni2 hw_serial hw_rnet nav_perception nav_perception_memory
  nav_perception_calibration
  nav_costmap nav_planning nav_control nav_safety nav_executive nav_doors
  nlohmann_json::nlohmann_json Boost::headers Boost::program_options Threads::Threads
  PkgConfig::SYSTEMD)

# HTTPS/WSS (server/http/tls_context.cc, http_session.cc).
target_link_libraries(server_core PUBLIC OpenSSL::SSL)

add_executable(autochaird app/main.cc)
target_link_libraries(autochaird PRIVATE server_core)
