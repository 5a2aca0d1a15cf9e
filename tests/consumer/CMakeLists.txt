# SPDX-License-Identifier: MIT
# A stand-in for an animation tool: links the installed mocapseg package and nothing else of the tree,
# or, with -DMOCAPSEG_SOURCE_DIR=..., builds mocapseg inside itself as add_subdirectory and
# FetchContent do.
cmake_minimum_required(VERSION 3.25)
project(mocapseg_consumer LANGUAGES CXX)
if(MOCAPSEG_SOURCE_DIR)
  add_subdirectory(${MOCAPSEG_SOURCE_DIR} mocapseg)
else()
  find_package(mocapseg 0.1 REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mocapseg::mocapseg)
