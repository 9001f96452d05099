# The browser build's dependencies (SHADELAB_WEB, configured with emcmake): the header-only
# libraries come from Debian's /usr/include through a folder of links (all of /usr/include would
# put glibc's headers before emscripten's), Dear ImGui's sources from Debian's imgui source
# package (scripts/setup.sh --web; its GLFW and OpenGL 3 backends are libimgui-dev's copies, as
# natively), GLFW and GLES 3 from emscripten; no OpenMP, OpenEXR, libpng.
if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "SHADELAB_WEB: configure with emscripten's wrapper: emcmake cmake -S . -B build-web -DSHADELAB_WEB=ON")
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")          # -O3 buys the page little and costs minutes on 2 cores
set(CMAKE_POSITION_INDEPENDENT_CODE OFF)    # one static wasm module, no dlopen
add_compile_options(-fexceptions)           # the lab reports bad input by exception (core/error.h)
add_link_options(-fexceptions)
set(SHADELAB_DATA_DIR /shadelab)            # glsl/, config/, media/ in the page's file system

set(_sys ${CMAKE_BINARY_DIR}/sysinc)
file(MAKE_DIRECTORY ${_sys})
foreach(d glm eigen3 nlohmann toml++ CLI stb)
  if(NOT EXISTS /usr/include/${d})
    message(FATAL_ERROR "SHADELAB_WEB: /usr/include/${d} missing; run scripts/setup.sh (the native set-up) first")
  endif()
  file(CREATE_LINK /usr/include/${d} ${_sys}/${d} SYMBOLIC)
endforeach()
add_library(shadelab_web_headers INTERFACE)
target_include_directories(shadelab_web_headers SYSTEM INTERFACE ${_sys} ${CMAKE_SOURCE_DIR}/app/web/include)
foreach(t glm::glm OpenEXR::OpenEXR PNG::PNG PkgConfig::STB PkgConfig::TOMLPP nlohmann_json::nlohmann_json
          OpenMP::OpenMP_CXX CLI11::CLI11 PkgConfig::GLFW PkgConfig::IMGUI)
  add_library(${t} INTERFACE IMPORTED)
  target_link_libraries(${t} INTERFACE shadelab_web_headers)
endforeach()
target_link_options(PkgConfig::GLFW INTERFACE -sUSE_GLFW=3)

# glad's stand-in: the GLES 3 headers (app/web/include/glad/gl.h).
add_library(glad INTERFACE)
target_link_libraries(glad INTERFACE shadelab_web_headers)

set(IMGUI_SOURCE_DIR /opt/shadelab-web/imgui-1.86 CACHE PATH "Dear ImGui sources (Debian's imgui source package)")
if(NOT EXISTS ${IMGUI_SOURCE_DIR}/imgui.cpp)
  message(FATAL_ERROR "SHADELAB_WEB: no Dear ImGui sources at ${IMGUI_SOURCE_DIR}; run `bash scripts/setup.sh --web` as root")
endif()
add_library(shadelab_web_imgui STATIC ${IMGUI_SOURCE_DIR}/imgui.cpp ${IMGUI_SOURCE_DIR}/imgui_draw.cpp
            ${IMGUI_SOURCE_DIR}/imgui_tables.cpp ${IMGUI_SOURCE_DIR}/imgui_widgets.cpp
            ${IMGUI_SOURCE_DIR}/misc/cpp/imgui_stdlib.cpp)
target_include_directories(shadelab_web_imgui PUBLIC ${IMGUI_SOURCE_DIR} ${IMGUI_SOURCE_DIR}/misc/cpp
                           ${IMGUI_SOURCE_DIR}/backends)
target_compile_options(shadelab_web_imgui PRIVATE -w)
target_link_libraries(PkgConfig::IMGUI INTERFACE shadelab_web_imgui)
