file(GLOB AUTOCHAIR_WORLDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/worlds/*.json)
list(SORT AUTOCHAIR_WORLDS)
autochair_embed(hw_worlds_embedded worlds ${AUTOCHAIR_WORLDS})

# The world format: data, loader, solids.
add_library(hw_sim_world STATIC
  bundled_worlds.cc
  scene.cc
  world.cc
  world_loader.cc
)
target_link_libraries(hw_sim_world PUBLIC nav_core nlohmann_json::nlohmann_json
                                   PRIVATE hw_worlds_embedded)

add_subdirectory(camera)

# The chair's physics: factory controller, wheels, casters, footprint collisions.
add_library(hw_sim_dynamics STATIC
  chair_dynamics.cc
  collision.cc
  world_map.cc
)
target_link_libraries(hw_sim_dynamics PUBLIC hw_core hw_sim_world)

# The simulated chair in its world, and the devices it exposes.
add_library(hw_sim STATIC
  simulator.cc
  sim_devices.cc
)
target_link_libraries(hw_sim PUBLIC hw_sim_dynamics hw_sim_camera)
