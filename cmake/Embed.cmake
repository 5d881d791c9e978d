# autochair_embed(TARGET NAME FILES...): compiles the files into a library that exposes them as
# `autochair::embedded::NAME()` (a list of {name, contents}), so the binary needs no data files
# at run time (the bundled worlds, the SQL migrations).
function(autochair_embed target name)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}_embedded.cc)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DNAME=${name} "-DFILES=${ARGN}"
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${ARGN} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "Embedding ${name}"
    VERBATIM)
  add_library(${target} STATIC ${out})
  target_include_directories(${target} PUBLIC ${CMAKE_SOURCE_DIR})
endfunction()
