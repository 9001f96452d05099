# libFuzzer harnesses (issue 12), a project of its own built with clang-14 by scripts/fuzz.sh:
#   CXX=clang++-14 cmake -S tests/fuzz -B build-fuzz && cmake --build build-fuzz
# The lab's no-GL layers (core, mapping, sh, scene, config), the bench.json reader and the
# reference-cache entry reader are compiled with AddressSanitizer and UBSan; each harness links
# libFuzzer's main.
cmake_minimum_required(VERSION 3.25)
project(shadelab_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): CXX=clang++-14 cmake -S tests/fuzz -B build-fuzz")
endif()
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)

find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${ROOT}/src/core/*.cpp ${ROOT}/src/mapping/*.cpp ${ROOT}/src/config/*.cpp
     ${ROOT}/src/scene/*.cpp ${ROOT}/src/sh/*.cpp)
add_library(fuzz_core STATIC ${CORE_SOURCES} ${ROOT}/src/report/results.cpp ${ROOT}/src/report/reference_entry.cpp)
target_include_directories(fuzz_core PUBLIC ${ROOT}/src)
target_compile_options(fuzz_core PUBLIC -g -O1 ${SAN} -fsanitize=fuzzer-no-link)
target_link_options(fuzz_core PUBLIC ${SAN})
# The image harness fuzzes the lab's own decoders (OpenEXR, libpng, stb_image), as the CLI reads
# EXR, PNG and HDR; other formats would open the OpenImageIO plug-in, which is not built here.
target_compile_definitions(fuzz_core PUBLIC SHADELAB_SOURCE_DIR="${ROOT}" SHADELAB_PLUGIN_BUILD_DIR="${CMAKE_BINARY_DIR}")
target_link_libraries(fuzz_core PUBLIC glm::glm OpenEXR::OpenEXR PNG::PNG PkgConfig::STB PkgConfig::TOMLPP
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})

foreach(h config dirs results image cache)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_link_libraries(fuzz_${h} PRIVATE fuzz_core)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
