# The page (docs/app.md, "The web page"): index.html + .js + .wasm, and index.data with glsl/, config/, the
# shipped maps packed as half floats (core/image_packed.cpp) by the native shadelab-web-tool, and the LTC tables.
set(SHADELAB_WEB_TOOL ${CMAKE_SOURCE_DIR}/build/shadelab-web-tool CACHE FILEPATH
    "the native build's shadelab-web-tool, which packs the maps")
set(SITE ${CMAKE_BINARY_DIR}/site)
set(DATA ${CMAKE_BINARY_DIR}/data)

# Packed at build time: each shipped EXR under the same name in the page's media/ (readImage
# picks the codec by a file's first bytes), licences beside them.
file(GLOB WEB_MAPS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/media/*/*.exr)
set(PACKED)
foreach(m ${WEB_MAPS})
  file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${m})
  add_custom_command(OUTPUT ${DATA}/${rel}.slh
                     COMMAND ${SHADELAB_WEB_TOOL} pack ${m} ${DATA}/${rel}.slh
                     DEPENDS ${m} ${SHADELAB_WEB_TOOL} COMMENT "packing ${rel} as half floats" VERBATIM)
  list(APPEND PACKED ${DATA}/${rel}.slh)
endforeach()
file(GLOB_RECURSE WEB_TEXT CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/glsl/*.glsl ${CMAKE_SOURCE_DIR}/config/*.toml
     ${CMAKE_SOURCE_DIR}/media/*/license.txt ${CMAKE_SOURCE_DIR}/media/ltc/*.slf ${CMAKE_SOURCE_DIR}/media/ltc/*.slh)
add_custom_command(OUTPUT ${DATA}/stamp
  COMMAND ${CMAKE_COMMAND} -DDATA=${DATA} -DSRC=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_maps.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${DATA}/stamp
  DEPENDS ${PACKED} ${WEB_TEXT} ${CMAKE_CURRENT_SOURCE_DIR}/stage_maps.cmake COMMENT "staging the page's files" VERBATIM)
add_custom_target(shadelab-web-data DEPENDS ${DATA}/stamp)

# ImGui's OpenGL 3 backend takes WebGL 1 (GLES 2) on emscripten unless told: WebGL 2 is GLES 3.
target_compile_definitions(imgui_backends PUBLIC IMGUI_IMPL_OPENGL_ES3)

add_executable(shadelab-web web_main.cpp)
target_link_libraries(shadelab-web PRIVATE shadelab_app)
add_dependencies(shadelab-web shadelab-web-data)
set_target_properties(shadelab-web PROPERTIES OUTPUT_NAME index SUFFIX .html RUNTIME_OUTPUT_DIRECTORY ${SITE}
                      LINK_DEPENDS "${DATA}/stamp;${CMAKE_CURRENT_SOURCE_DIR}/shell.html")
target_link_options(shadelab-web PRIVATE
  -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2 -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=128MB
  -sMINIFY_HTML=0  # emcc 3.1.6's HTML minifier fails at -O1 and above
  --shell-file ${CMAKE_CURRENT_SOURCE_DIR}/shell.html --preload-file ${DATA}/stage@/shadelab)
add_custom_target(web DEPENDS shadelab-web)
