# SPDX-License-Identifier: MIT
find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Derived validation sets (trimmed takes, shortened behaviours, splice controls, subtle changes,
# 30 fps) made from the development recordings: for the validator, the tests and mocapseg-derive.
add_library(mocapseg-derived-sets STATIC derived_sets.cpp)
target_link_libraries(mocapseg-derived-sets PUBLIC mocapseg::mocapseg)
target_compile_options(mocapseg-derived-sets PRIVATE ${MOCAPSEG_WARNINGS})

# One test file per stage (test_<stage>.cpp), each its own executable test-<stage>, all run by ctest.
file(GLOB MOCAPSEG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT MOCAPSEG_WITH_ASSIMP)   # what a build without Assimp says instead is tested in test_motion_source
  list(FILTER MOCAPSEG_TEST_SOURCES EXCLUDE REGEX "/test_scene\\.cpp$")
endif()
foreach(source ${MOCAPSEG_TEST_SOURCES})
  get_filename_component(stage ${source} NAME_WE)
  string(REPLACE "test_" "test-" target ${stage})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE mocapseg::mocapseg mocapseg-derived-sets Catch2::Catch2WithMain Spectra::Spectra nlohmann_json::nlohmann_json)
  target_compile_options(${target} PRIVATE ${MOCAPSEG_WARNINGS})
  # Tests may reach the library's private headers (src/detail, test-only building blocks).
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${target} PRIVATE
    MOCAPSEG_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    MOCAPSEG_SAMPLE_DATA="${PROJECT_SOURCE_DIR}/data"
    MOCAPSEG_CMU_DATA="${PROJECT_SOURCE_DIR}/../shared/data/cmu86"
    MOCAPSEG_EXERCISE_DATA="${PROJECT_SOURCE_DIR}/../shared/data/cmu-exercise")
  if(TARGET mocapseg-cli)
    target_compile_definitions(${target} PRIVATE MOCAPSEG_CLI="$<TARGET_FILE:mocapseg-cli>")
    add_dependencies(${target} mocapseg-cli)
  endif()
  # --warn NoTests: a test whose name ctest cannot hand back whole (CMake's lists split a name at a
  # ';' and join it with the next at an unbalanced ']') matches nothing, and must fail rather than
  # pass having run nothing. Test names therefore avoid ';', '[' and ']'.
  catch_discover_tests(${target} TEST_PREFIX "${stage}: " EXTRA_ARGS --warn NoTests)
endforeach()

# The Blender add-on's parsing and frame mapping, tested with plain Python on a result made by the CLI
# (and, with MOCAPSEG_BUILD_PYTHON, its use of the package built in <build>/python).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(MOCAPSEG_PACKAGE_PATH "")
if(MOCAPSEG_BUILD_PYTHON)
  set(MOCAPSEG_PACKAGE_PATH PYTHONPATH=${PROJECT_BINARY_DIR}/python)
endif()
if(TARGET mocapseg-cli)
  add_test(NAME "blender: mocapseg_markers add-on (pytest)"
    COMMAND ${CMAKE_COMMAND} -E env MOCAPSEG_CLI=$<TARGET_FILE:mocapseg-cli>
            ${MOCAPSEG_PACKAGE_PATH}
            ${Python3_EXECUTABLE} -B -m pytest -q -p no:cacheprovider
            ${PROJECT_SOURCE_DIR}/tools/blender/test_mocapseg_markers.py)
endif()

# FBX and glTF made by Blender (bpy from PyPI, installed by scripts/blender-venv.sh into the build tree)
# from the development recordings: the files are made in <build>/scene-files; the test skips, saying
# why, where Blender cannot be installed or the recordings are absent.
# Not in the sanitizer build (make sanitize): its test_scene runs the reader under ASan, and making
# the Blender files twice would double the CI time they take.
if(TARGET mocapseg-cli AND MOCAPSEG_WITH_ASSIMP AND NOT MOCAPSEG_SANITIZE)
  set(MOCAPSEG_SCENE_TEST "blender: FBX and glTF made by Blender give the BVH's cuts (pytest)")
  add_test(NAME ${MOCAPSEG_SCENE_TEST}
    COMMAND ${CMAKE_COMMAND} -E env MOCAPSEG_CLI=$<TARGET_FILE:mocapseg-cli>
            MOCAPSEG_SCENE_DIR=${PROJECT_BINARY_DIR}/scene-files
            MOCAPSEG_PYTHON_PACKAGE=${PROJECT_BINARY_DIR}/python
            ${Python3_EXECUTABLE} -B -m pytest -q -rs -p no:cacheprovider
            ${PROJECT_SOURCE_DIR}/tools/blender/test_scene_files.py)
  set_tests_properties(${MOCAPSEG_SCENE_TEST} PROPERTIES TIMEOUT 1800)
endif()

# `make validate` (scripts/validate.sh): leave-one-recording-out, derived-set and sensitivity tables
# on the development recordings. Labelled "validate" so that `make test` (ctest -LE validate) leaves it out.
add_executable(mocapseg-validate validate.cpp)
target_link_libraries(mocapseg-validate PRIVATE mocapseg::mocapseg mocapseg-derived-sets)
target_compile_options(mocapseg-validate PRIVATE ${MOCAPSEG_WARNINGS})
target_compile_definitions(mocapseg-validate PRIVATE
  MOCAPSEG_CMU_DATA="${PROJECT_SOURCE_DIR}/../shared/data/cmu86"
  MOCAPSEG_EXERCISE_DATA="${PROJECT_SOURCE_DIR}/../shared/data/cmu-exercise")
add_test(NAME "validate: leave-one-recording-out and sensitivity" COMMAND mocapseg-validate)
set_tests_properties("validate: leave-one-recording-out and sensitivity" PROPERTIES LABELS validate SKIP_RETURN_CODE 77)

# mocapseg-derive OUTDIR: the derived sets as AMC files and truth TSVs, for mocapseg-cli and eval.
add_executable(mocapseg-derive derive.cpp)
target_link_libraries(mocapseg-derive PRIVATE mocapseg-derived-sets)
target_compile_options(mocapseg-derive PRIVATE ${MOCAPSEG_WARNINGS})
target_compile_definitions(mocapseg-derive PRIVATE
  MOCAPSEG_CMU_DATA="${PROJECT_SOURCE_DIR}/../shared/data/cmu86"
  MOCAPSEG_EXERCISE_DATA="${PROJECT_SOURCE_DIR}/../shared/data/cmu-exercise")
