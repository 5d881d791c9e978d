cmake_minimum_required(VERSION 3.25)
project(autochair VERSION 0.1.0 LANGUAGES CXX)

# One build, every executable in build/bin (the README and the scripts rely on it).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AUTOCHAIR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AUTOCHAIR_BUILD_TESTS "Build the tests and the benchmark tool" ON)
# clang only, a build tree of its own: tests/fuzz/README.md (target fuzz_targets).
option(AUTOCHAIR_FUZZ "Build the libFuzzer targets, every library instrumented (clang)" OFF)

add_compile_options(-Wall -Wextra -Werror=return-type -Werror=switch)
if(AUTOCHAIR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)
include(cmake/Embed.cmake)
include(cmake/Fuzz.cmake)  # AUTOCHAIR_FUZZ: sanitizer flags for every library, the fuzz targets

# Sources include each other by their path from the top: #include "nav/core/pose2.h".
include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(nav)
add_subdirectory(hw)
add_subdirectory(maps)
add_subdirectory(server)
include(cmake/Packaging.cmake)  # install rules and the .deb (cpack -G DEB)

if(AUTOCHAIR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
