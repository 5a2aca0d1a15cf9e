# SPDX-License-Identifier: MIT
find_package(CLI11 2.1 REQUIRED)

file(GLOB MOCAPSEG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(mocapseg-cli ${MOCAPSEG_CLI_SOURCES})
target_link_libraries(mocapseg-cli PRIVATE mocapseg::mocapseg CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(mocapseg-cli PRIVATE ${MOCAPSEG_WARNINGS})

file(GLOB MOCAPSEG_SYNTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/synth/*.cpp)
add_executable(mocapseg-synth ${MOCAPSEG_SYNTH_SOURCES})
target_link_libraries(mocapseg-synth PRIVATE mocapseg::mocapseg CLI11::CLI11)
target_compile_options(mocapseg-synth PRIVATE ${MOCAPSEG_WARNINGS})

install(TARGETS mocapseg-cli mocapseg-synth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The man page, generated from --help and --version, so it never disagrees with the binary.
find_program(HELP2MAN help2man)
if(HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/mocapseg-cli.1
    COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section=1
            "--name=cut motion-capture recordings into distinct behaviours"
            --output=${CMAKE_CURRENT_BINARY_DIR}/mocapseg-cli.1 $<TARGET_FILE:mocapseg-cli>
    DEPENDS mocapseg-cli VERBATIM)
  add_custom_target(mocapseg-cli-man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/mocapseg-cli.1)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mocapseg-cli.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man not found (apt install help2man): mocapseg-cli.1 is not made")
endif()
