# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(mocapseg VERSION 0.1.0 LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Inside another project (add_subdirectory, FetchContent) only the library is built by default.
option(MOCAPSEG_BUILD_TESTS "Build the Catch2 tests" ${PROJECT_IS_TOP_LEVEL})
option(MOCAPSEG_BUILD_APPS "Build mocapseg-cli, mocapseg-synth and the benchmark" ${PROJECT_IS_TOP_LEVEL})
option(MOCAPSEG_BUILD_PYTHON "Build the Python package (needs nanobind; pip install . turns it on)" OFF)
option(MOCAPSEG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Spectra 1.0 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
# FBX, glTF/GLB and Collada animation through the Open Asset Import Library (Debian libassimp-dev).
find_package(assimp QUIET)
option(MOCAPSEG_WITH_ASSIMP "Read FBX, glTF/GLB and Collada animation through Assimp" ${assimp_FOUND})
if(MOCAPSEG_WITH_ASSIMP AND NOT assimp_FOUND)
  message(FATAL_ERROR "MOCAPSEG_WITH_ASSIMP is ON but Assimp was not found (apt install libassimp-dev)")
endif()

set(MOCAPSEG_WARNINGS -Wall -Wextra -Wpedantic)
if(MOCAPSEG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Layers as folders (io, features, stages, pipeline, outputs, eval), the same in include/mocapseg/ and
# src/; src/detail/ holds private headers. One source file per stage.
file(GLOB_RECURSE MOCAPSEG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE MOCAPSEG_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/mocapseg/*.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp)
# The scene reader is either Assimp's or the one that says how to get it.
if(MOCAPSEG_WITH_ASSIMP)
  list(FILTER MOCAPSEG_SOURCES EXCLUDE REGEX "/src/io/scene_without_assimp\\.cpp$")
else()
  list(FILTER MOCAPSEG_SOURCES EXCLUDE REGEX "/src/io/scene_assimp\\.cpp$")
endif()

add_library(mocapseg ${MOCAPSEG_SOURCES} ${MOCAPSEG_HEADERS})
add_library(mocapseg::mocapseg ALIAS mocapseg)
target_compile_features(mocapseg PUBLIC cxx_std_17)
target_compile_options(mocapseg PRIVATE ${MOCAPSEG_WARNINGS})
target_include_directories(mocapseg PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Spectra and nlohmann_json are header-only and used only inside src/, so consumers never need them.
target_link_libraries(mocapseg PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:Spectra::Spectra> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
if(MOCAPSEG_WITH_ASSIMP)
  # Private: consumers never see an Assimp header (a static mocapseg still needs Assimp to link).
  target_link_libraries(mocapseg PRIVATE assimp::assimp)
endif()
set_target_properties(mocapseg PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

if(MOCAPSEG_BUILD_APPS)
  add_subdirectory(apps)
  add_subdirectory(bench)
endif()

if(MOCAPSEG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MOCAPSEG_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Installable package: find_package(mocapseg) then link mocapseg::mocapseg.
install(TARGETS mocapseg EXPORT mocapsegTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/mocapseg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mocapsegTargets NAMESPACE mocapseg:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mocapseg)
configure_package_config_file(cmake/mocapsegConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mocapsegConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mocapseg)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mocapsegConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mocapsegConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mocapsegConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mocapseg)
# Both say whether this build reads FBX/glTF/Collada: MOCAPSEG_WITH_ASSIMP in the CMake package,
# `with_assimp` in the pkg-config file; a static library then needs Assimp to link, a shared one not.
set(MOCAPSEG_PC_WITH_ASSIMP no)
set(MOCAPSEG_PC_REQUIRES "eigen3 >= 3.3")
set(MOCAPSEG_PC_REQUIRES_PRIVATE "")
if(MOCAPSEG_WITH_ASSIMP)
  set(MOCAPSEG_PC_WITH_ASSIMP yes)
  if(BUILD_SHARED_LIBS)
    set(MOCAPSEG_PC_REQUIRES_PRIVATE assimp)
  else()
    string(APPEND MOCAPSEG_PC_REQUIRES ", assimp")
  endif()
endif()
# pkg-config (mocapseg.pc beside the CMake package), relocatable: the prefix is found from the file.
file(RELATIVE_PATH MOCAPSEG_PC_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(cmake/mocapseg.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mocapseg.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mocapseg.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/mocapseg)
