# Recorded RGB-D folders (TUM layout): the replay camera and the recorder.
add_library(hw_replay STATIC
  recording.cc
  replay_camera.cc
)
target_link_libraries(hw_replay PUBLIC hw_core PRIVATE opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
