cmake_minimum_required(VERSION 3.25)
project(shadelab LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3")
# errno from sqrt and friends is never read here; without it they inline to single instructions.
add_compile_options(-fno-math-errno)
add_compile_options(-Wall -Wextra)
# The lab's archives also go into the plug-ins (shadelab-view.so), so everything is built as
# position-independent code; no interposition keeps calls within a library as direct as in -fPIE.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
# AddressSanitizer + UBSan over everything, tests included (docs/testing.md, "Sanitizers"):
#   cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADELAB_SANITIZE=ON
option(SHADELAB_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(SHADELAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The classroom app in a browser tab (docs/app.md, "The web page"): configured with emcmake, it builds the core,
# GL, technique and app libraries below with emscripten and the page in app/web; the native-only
# dependencies are replaced there by the browser's (app/web/deps.cmake).
option(SHADELAB_WEB "build the WebGL 2 page with emscripten (emcmake cmake ...)" OFF)
if(SHADELAB_WEB)
  include(app/web/deps.cmake)
else()
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# Debian 12's OpenImageIO config names /usr/include/opencv4 even when OpenCV is absent.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
# Eigen (header-only) for its FFT module in sh/sh.cpp: KISS FFT in double, MPL-2.0; included as
# <eigen3/unsupported/Eigen/FFT>, which needs no include path.
find_package(Eigen3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(doctest CONFIG REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()

# --- GL loader, generated at build time by glad2 (Debian's python3-glad) -------------------
# One merged loader for GL 3.3 core and GLES 3.0: both APIs share the function pointers, and
# the backend picks gladLoadGL or gladLoadGLES2 for the context it made.
set(GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
set(GLAD_EXTENSIONS GL_EXT_color_buffer_float,GL_OES_texture_float_linear,GL_ARB_seamless_cube_map)
if(NOT SHADELAB_WEB)
add_custom_command(
  OUTPUT ${GLAD_DIR}/src/gl.c ${GLAD_DIR}/include/glad/gl.h
  COMMAND /usr/bin/glad --reproducible --quiet --merge --api gl:core=3.3,gles2=3.0
          --extensions ${GLAD_EXTENSIONS} --out-path ${GLAD_DIR} c
  COMMENT "Generating the GL 3.3 core + GLES 3.0 loader with glad2"
  VERBATIM)
add_library(glad STATIC ${GLAD_DIR}/src/gl.c)
target_include_directories(glad PUBLIC ${GLAD_DIR}/include)
set_target_properties(glad PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# --- layers (scripts/layers.py holds their order; the test `layers` checks every include) ------
# core, mapping, brdf, sh, scene, config (no GL) -> gl (no technique maths) -> lab
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp src/mapping/*.cpp src/brdf/*.cpp src/sh/*.cpp src/scene/*.cpp src/scene/lights/*.cpp src/config/*.cpp)
if(SHADELAB_WEB)  # no OpenEXR, libpng or plug-ins in the page (it reads the packed maps); no CLI outputs
  list(FILTER CORE_SOURCES EXCLUDE REGEX "/src/core/(image_(exr|png|oiio)|output_set|fatal_signals|process)\\.cpp$")
  list(APPEND CORE_SOURCES app/web/codecs_web.cpp)
endif()
# Where glsl/, media/ and config/ are found: the source tree, or the page's packed file system.
if(NOT SHADELAB_DATA_DIR)
  set(SHADELAB_DATA_DIR ${CMAKE_SOURCE_DIR})
endif()
add_library(shadelab_core STATIC ${CORE_SOURCES})
target_include_directories(shadelab_core PUBLIC src)
# Images: OpenEXR, libpng and stb_image (HDR) are linked; OpenImageIO, for every other format, is
# the plug-in shadelab-oiio.so, opened only when such a file is read (core/image_codec.h).
target_link_libraries(shadelab_core PUBLIC glm::glm OpenEXR::OpenEXR PNG::PNG PkgConfig::STB PkgConfig::TOMLPP
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
# Only core/paths.cpp sees where the tree and the build are, so other objects are shared by ccache.
set_source_files_properties(src/core/paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "SHADELAB_SOURCE_DIR=\"${SHADELAB_DATA_DIR}\";SHADELAB_PLUGIN_BUILD_DIR=\"${CMAKE_BINARY_DIR}\"")

# Plug-ins sit beside the binaries in the build folder (core/plugin.h finds them there).
if(NOT SHADELAB_WEB)
add_library(shadelab-oiio MODULE app/oiio_plugin.cpp)
target_include_directories(shadelab-oiio PRIVATE src)
target_link_libraries(shadelab-oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(shadelab-oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden)
endif()

# OSMesa and EGL are opened with dlopen when a context is made (gl/context.cpp): only their
# headers are used here. The window (GLFW) goes with the classroom app below.
file(GLOB GL_SOURCES CONFIGURE_DEPENDS src/gl/*.cpp)
list(FILTER GL_SOURCES EXCLUDE REGEX "/src/gl/window\\.cpp$")
if(SHADELAB_WEB)  # the page's one context is its canvas (gl/window.cpp)
  list(FILTER GL_SOURCES EXCLUDE REGEX "/src/gl/context\\.cpp$")
  list(APPEND GL_SOURCES app/web/context_web.cpp)
endif()
add_library(shadelab_gl STATIC ${GL_SOURCES})
target_include_directories(shadelab_gl PRIVATE ${OSMESA_INCLUDE_DIRS} ${EGL_INCLUDE_DIRS})
target_link_libraries(shadelab_gl PUBLIC shadelab_core glad ${CMAKE_DL_LIBS})

# Dear ImGui's GLFW and OpenGL 3 backends: Debian's libimgui has none, it ships them as sources.
# The OpenGL 3 backend loads its own few entry points (imgl3w, its own symbols) beside glad.
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(imgui_backends PUBLIC /usr/include/imgui/backends)
target_link_libraries(imgui_backends PUBLIC PkgConfig::IMGUI PkgConfig::GLFW glad ${CMAKE_DL_LIBS})
# The GL functions come from our glad loader (loaded when the window's context is made), not from
# the backend's embedded gl3w: Debian's imgui_impl_opengl3_loader.h lists 54 names for a 53-entry
# table and writes past it (UBSan: "index 53 out of bounds", found by the sanitizer suite).
target_compile_definitions(imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(imgui_backends PRIVATE -w -include glad/gl.h)

# Techniques and everything above them: every family folder under src/ is picked up, so adding
# a technique needs no CMake edit.
file(GLOB LAB_SOURCES CONFIGURE_DEPENDS src/*/*.cpp)
list(FILTER LAB_SOURCES EXCLUDE REGEX "/src/(core|mapping|brdf|sh|scene|config|gl|classroom)/")
if(SHADELAB_WEB)  # the page has no command line or reports: not compiled (minutes on 2 cores)
  list(FILTER LAB_SOURCES EXCLUDE REGEX "/src/(cli|report)/")
endif()
add_library(shadelab_lab STATIC ${LAB_SOURCES})
target_link_libraries(shadelab_lab PUBLIC shadelab_gl CLI11::CLI11)

# The classroom app (GLFW window, ImGui panel): the plug-in shadelab-view.so that `shadelab view`
# opens, with its own copy of the lab (its symbols kept local), so no other command maps GLFW/X11.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS src/classroom/*.cpp)
add_library(shadelab_app STATIC ${APP_SOURCES} src/gl/window.cpp)
target_link_libraries(shadelab_app PUBLIC shadelab_lab imgui_backends PkgConfig::GLFW)
if(SHADELAB_WEB)
  add_subdirectory(app/web)
  return()
endif()
add_library(shadelab-view MODULE app/view_plugin.cpp)
target_link_libraries(shadelab-view PRIVATE shadelab_app)
target_link_options(shadelab-view PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic)
set_target_properties(shadelab-view PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden)

add_executable(shadelab app/shadelab.cpp app/large_pages.cpp)  # large_pages: the binary's operator new (huge pages)
target_link_libraries(shadelab PRIVATE shadelab_lab)
add_dependencies(shadelab shadelab-oiio shadelab-view)

# `shadelab bench startup` times every command against a C program that does nothing.
add_executable(shadelab-noop bench/noop.c)
add_dependencies(shadelab shadelab-noop)
# The browser build's native half: packs the shipped maps, diffs the page's read-backs (app/web).
add_executable(shadelab-web-tool app/web/web_tool.cpp)
target_link_libraries(shadelab-web-tool PRIVATE shadelab_lab)
add_dependencies(shadelab shadelab-web-tool)

enable_testing()
add_subdirectory(tests)
