include(${CMAKE_CURRENT_SOURCE_DIR}/global_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/control_tests.cmake OPTIONAL)
