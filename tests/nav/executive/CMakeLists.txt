include(${CMAKE_CURRENT_SOURCE_DIR}/safety_gate_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/navigator_tests.cmake OPTIONAL)
