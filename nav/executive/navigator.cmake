add_library(nav_executive STATIC ${CMAKE_CURRENT_SOURCE_DIR} / navigator.cc)
    target_link_libraries(nav_executive PUBLIC nav_core)
