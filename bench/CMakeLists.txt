# SPDX-License-Identifier: MIT
file(GLOB MOCAPSEG_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(MOCAPSEG_BENCH_SOURCES)
  find_package(CLI11 2.1 REQUIRED)
  add_executable(mocapseg-bench ${MOCAPSEG_BENCH_SOURCES})
  target_link_libraries(mocapseg-bench PRIVATE mocapseg::mocapseg CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(mocapseg-bench PRIVATE ${MOCAPSEG_WARNINGS})
  # The CMU data lives beside the project (never inside it); --cmu overrides this default.
  target_compile_definitions(mocapseg-bench PRIVATE MOCAPSEG_BENCH_CMU_DATA="${PROJECT_SOURCE_DIR}/../shared/data/cmu86")
  # The batch-memory runs measure the command-line tool itself (apps/ is always built with bench/).
  target_compile_definitions(mocapseg-bench PRIVATE MOCAPSEG_BENCH_CLI="$<TARGET_FILE:mocapseg-cli>")
  add_dependencies(mocapseg-bench mocapseg-cli)
endif()
