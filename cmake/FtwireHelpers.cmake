# Helpers so every library, service, test and benchmark is declared the same way.

set(FTWIRE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
                    -Wcast-align -Woverloaded-virtual)
if(FTWIRE_WERROR)
  list(APPEND FTWIRE_WARNINGS -Werror)
endif()

# Adds every immediate child folder of `dir` that has a CMakeLists.txt (sorted), except the
# names listed in FTWIRE_SKIP_PARTS (a development aid for building a subset).
function(ftwire_add_subdirectories dir)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${dir} ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*)
  list(SORT children)
  foreach(child ${children})
    if(child IN_LIST FTWIRE_SKIP_PARTS)
      continue()
    endif()
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${child}/CMakeLists.txt)
      add_subdirectory(${dir}/${child})
    endif()
  endforeach()
endfunction()

# ftwire_add_library(<name> SOURCES ... DEPS ...)
# Target ftwire_<name>, alias ftwire::<name>, public headers in include/ftwire/<name>/.
function(ftwire_add_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ftwire_${name} STATIC ${A_SOURCES})
  add_library(ftwire::${name} ALIAS ftwire_${name})
  target_include_directories(ftwire_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(ftwire_${name} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  target_compile_options(ftwire_${name} PRIVATE ${FTWIRE_WARNINGS})
endfunction()

# ftwire_add_executable(<name> SOURCES ... DEPS ...): binary bin/<name>, not installed (services
# and the CLI install themselves with install(TARGETS) in their CMakeLists; test and study
# programs are never installed).
function(ftwire_add_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS})
  target_compile_options(${name} PRIVATE ${FTWIRE_WARNINGS})
endfunction()

# Real measurements (shared/data) used by some tests: beside the checkout, or where
# FTWIRE_DATA_DIR points (tests that need them skip, and say so, when absent).
if(NOT FTWIRE_DATA_DIR)
  foreach(candidate ${CMAKE_SOURCE_DIR}/../shared/data /work/shared/data)
    if(EXISTS ${candidate}/nitinol-2mm-820/samples.csv)
      get_filename_component(FTWIRE_DATA_DIR ${candidate} ABSOLUTE)
      break()
    endif()
  endforeach()
endif()
set(FTWIRE_DATA_DIR "${FTWIRE_DATA_DIR}" CACHE PATH "Folder holding shared/data measurement sets")

# Every test TIMEOUT is multiplied by FTWIRE_TEST_TIMEOUT_MULTIPLIER: 1 normally, more in the
# sanitizer presets (asan / tsan), whose binaries run 4-90x slower than Release (measured:
# test_sim_dataset 2.5 s -> 84 s, test_identification_gravity 0.9 s -> 28 s under ASan + UBSan).
# Only the time limits change, never what the tests assert.
set(FTWIRE_TEST_TIMEOUT_MULTIPLIER 1 CACHE STRING "Factor on every test's TIMEOUT (sanitizer builds)")
# ftwire_test_timeout(<out-var> <seconds>): <seconds> x FTWIRE_TEST_TIMEOUT_MULTIPLIER.
function(ftwire_test_timeout out seconds)
  math(EXPR scaled "${seconds} * ${FTWIRE_TEST_TIMEOUT_MULTIPLIER}")
  set(${out} ${scaled} PARENT_SCOPE)
endfunction()

# ftwire_add_gtest(<name> SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s])
function(ftwire_add_gtest name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_options(${name} PRIVATE ${FTWIRE_WARNINGS})
  target_compile_definitions(${name} PRIVATE FTWIRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             FTWIRE_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                             FTWIRE_DATA_DIR="${FTWIRE_DATA_DIR}")
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  ftwire_test_timeout(A_TIMEOUT ${A_TIMEOUT})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}")
endfunction()

# ftwire_sanitizer_regex_warning(<target>): for targets whose sources include <regex>. GCC 12
# with -fsanitize=address at -O2 reports -Wmaybe-uninitialized inside libstdc++'s regex NFA
# (std::function moved in bits/regex_automaton.h:149, `_NFA::_M_insert_subexpr_end`): a false
# positive in the library header, not in project code (GCC's manual, -fsanitize=address: sanitizers
# "tend to increase the rate of false positive warnings, most notably those around
# -Wmaybe-uninitialized"). Only in a GCC sanitizer build (the asan / tsan presets) it stays a warning.
function(ftwire_sanitizer_regex_warning target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    target_compile_options(${target} PRIVATE -Wno-error=maybe-uninitialized)
  endif()
endfunction()

# ftwire_tsan_fence_warning(<target>): for targets that compile Boost.Asio. GCC 12 with
# -fsanitize=thread warns (-Wtsan) that the std::atomic_thread_fence inlined from Asio's scheduler
# is not modelled by TSan: TSan may then report a race that the fence prevents (a false positive,
# never a missed report in project code). Only in a TSan build, it stays a warning.
function(ftwire_tsan_fence_warning target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
    target_compile_options(${target} PRIVATE -Wno-error=tsan)
  endif()
endfunction()

# ftwire_add_benchmark(<name> SOURCES ... DEPS ...): not a test; run with tests/bench/run.
function(ftwire_add_benchmark name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT FTWIRE_BUILD_BENCH)
    return()
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${FTWIRE_WARNINGS})
  target_compile_definitions(${name} PRIVATE FTWIRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" FTWIRE_DATA_DIR="${FTWIRE_DATA_DIR}")
endfunction()

# ftwire_npm_packages(<stamp-var> PACKAGE_JSON <file> NPM_DIR <dir> [OUT <dir>] [FILES <src@dest,...>]
#                     COMMENT <text>): a build-time `npm install` of PACKAGE_JSON into NPM_DIR through
# cmake/FtwireNpm.cmake (FILES copied from NPM_DIR/node_modules to OUT, default NPM_DIR). Sets
# <stamp-var> to the stamp file to depend on; it says "ok" or "missing: <reason>", and whatever
# needs the packages skips with that reason.
function(ftwire_npm_packages stamp_var)
  cmake_parse_arguments(A "" "PACKAGE_JSON;NPM_DIR;OUT;FILES;COMMENT" "" ${ARGN})
  find_program(FTWIRE_NPM npm)
  if(NOT A_OUT)
    set(A_OUT ${A_NPM_DIR})
  endif()
  set(stamp ${A_OUT}/npm.stamp)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DNPM=${FTWIRE_NPM} -DPACKAGE_JSON=${A_PACKAGE_JSON} -DNPM_DIR=${A_NPM_DIR}
            -DOUT=${A_OUT} "-DFILES=${A_FILES}" -DSTAMP=${stamp} -P ${PROJECT_SOURCE_DIR}/cmake/FtwireNpm.cmake
    DEPENDS ${A_PACKAGE_JSON} ${PROJECT_SOURCE_DIR}/cmake/FtwireNpm.cmake
    COMMENT "npm: ${A_COMMENT}")
  set(${stamp_var} ${stamp} PARENT_SCOPE)
endfunction()
