include(${CMAKE_CURRENT_SOURCE_DIR}/pipeline_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/memory_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/calibration_tests.cmake)
