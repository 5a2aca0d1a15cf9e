# SPDX-License-Identifier: MIT
# libFuzzer harnesses for the readers and the whole pipeline. A project of its own, configured by
# scripts/fuzz.sh with clang: the library sources are compiled into every harness with the same
# coverage and sanitizer flags as the harness itself, so the fuzzer steers by (and checks) library code.
cmake_minimum_required(VERSION 3.25)
project(mocapseg_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Spectra 1.0 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

get_filename_component(MOCAPSEG_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

# -O1 keeps the fuzzer fast enough while stack traces stay readable; no NDEBUG, so Eigen's bounds
# assertions stay on; every sanitizer finding aborts, which is what libFuzzer counts as a crash.
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1)

file(GLOB_RECURSE MOCAPSEG_SOURCES CONFIGURE_DEPENDS ${MOCAPSEG_ROOT}/src/*.cpp)
# The scene reader over the system's Assimp (uninstrumented: the fuzzer steers by and checks
# mocapseg's code around it; see README.md for what that means for fuzz-scene).
find_package(assimp REQUIRED)
list(FILTER MOCAPSEG_SOURCES EXCLUDE REGEX "/src/io/scene_without_assimp\\.cpp$")
add_library(mocapseg_fuzz_library OBJECT ${MOCAPSEG_SOURCES})
target_compile_options(mocapseg_fuzz_library PRIVATE ${FUZZ_FLAGS})
target_include_directories(mocapseg_fuzz_library PUBLIC ${MOCAPSEG_ROOT}/include PRIVATE ${MOCAPSEG_ROOT}/src)
target_link_libraries(mocapseg_fuzz_library PUBLIC Eigen3::Eigen assimp::assimp PRIVATE Spectra::Spectra nlohmann_json::nlohmann_json)

file(GLOB HARNESSES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(harness ${HARNESSES})
  get_filename_component(name ${harness} NAME_WE)
  string(REPLACE "fuzz_" "fuzz-" target ${name})
  add_executable(${target} ${harness} $<TARGET_OBJECTS:mocapseg_fuzz_library>)
  target_compile_options(${target} PRIVATE ${FUZZ_FLAGS} -Wall -Wextra -Wpedantic)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE mocapseg_fuzz_library)
  target_compile_definitions(${target} PRIVATE MOCAPSEG_SAMPLE_ASF="${MOCAPSEG_ROOT}/data/sample.asf")
endforeach()
