# server/: configuration, the runtime that ticks the stack, HTTP/WebSocket, and main.
add_library(server_core STATIC
  app/app.cc
  app/data_dir.cc
  config/config.cc
  config/options_json.cc
  http/http_listener.cc
  http/http_session.cc
  http/http_types.cc
  http/request_handler.cc
  runtime/lockstep_runner.cc
  runtime/realtime_runner.cc
  runtime/runtime.cc
  runtime/stack.cc
)
target_link_libraries(server_core PUBLIC
  nav_core maps nlohmann_json::nlohmann_json Boost::headers Boost::program_options Threads::Threads)

add_executable(autochaird app/main.cc)
target_link_libraries(autochaird PRIVATE server_core)
