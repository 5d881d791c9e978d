# maps/: the SQLite map store and map file formats. May use nav/core and SQLite.
file(GLOB AUTOCHAIR_MIGRATIONS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/migrations/*.sql)
list(SORT AUTOCHAIR_MIGRATIONS)
autochair_embed(maps_migrations_embedded migrations ${AUTOCHAIR_MIGRATIONS})

add_library(maps STATIC
  accounts.cc
  database.cc
  map_server_io.cc
  map_store.cc
  migration.cc
  png_codec.cc
  sqlite_statement.cc
)
target_link_libraries(maps PUBLIC nav_core SQLite::SQLite3
                      PRIVATE maps_migrations_embedded yaml-cpp PNG::PNG OpenSSL::Crypto
                              nlohmann_json::nlohmann_json)
