# Fuzz harnesses for the parsers that take outside input (README.md here): the JSON-lines
# requests of `ftwire model` / `ftwire sim` (fuzz_json_lines), the YAML configuration loader
# (fuzz_config), the Net F/T RDT datagram path (fuzz_rdt), the recording and samples CSV readers
# (fuzz_recording_csv, fuzz_samples_csv), calibration files (fuzz_calibration) and scene files
# (fuzz_scene). Each harness is one
# LLVMFuzzerTestOneInput with a seed corpus in corpus/<x>/ (x = name without fuzz_).
#
# FTWIRE_FUZZ=OFF (default, any compiler): each harness is linked with replay_main.cpp into a
#   plain executable that runs every corpus file once; test fuzz_<x>_corpus (label fuzz).
# FTWIRE_FUZZ=ON (clang++ only): real libFuzzer binaries, with the harnesses and the project
#   libraries they exercise instrumented (ASan + UBSan, coverage as below); the same tests then replay
#   the corpus through the fuzzer binary (-runs=0). Run the fuzzers with tests/fuzz/run.sh.
option(FTWIRE_FUZZ "Build the libFuzzer harnesses of tests/fuzz (needs clang++)" OFF)
set(FTWIRE_FUZZ_SANITIZERS "address,undefined" CACHE STRING "Sanitizers of the FTWIRE_FUZZ build")

set(FTWIRE_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
if(FTWIRE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FTWIRE_FUZZ=ON needs clang++ (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  set(fuzz_sanitize -fsanitize=${FTWIRE_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  set(fuzz_compile -fsanitize=fuzzer-no-link ${fuzz_sanitize})
  # Inside the code under test too, not only in the harnesses: the parsing libraries (config,
  # sensing) get coverage feedback and sanitizers. The numerical ones that a valid model request
  # runs (geometry, rod, sim) stay plain -O3 unless FTWIRE_FUZZ_SANITIZE_MODELS: sanitizers and
  # coverage hooks in Eigen's unrolled loops made them 20-100x slower (one cold `sim equilibrium`
  # solve: 2 s -> 197 s), which starves the fuzzer.
  option(FTWIRE_FUZZ_SANITIZE_MODELS "FTWIRE_FUZZ: sanitizers in geometry, rod and sim too (slow)" OFF)
  set(fuzz_libs config sensing identification collision)
  if(FTWIRE_FUZZ_SANITIZE_MODELS)
    list(APPEND fuzz_libs geometry rod sim)
  endif()
  foreach(lib ${fuzz_libs})
    if(TARGET ftwire_${lib})
      target_compile_options(ftwire_${lib} PRIVATE ${fuzz_compile})
      # Every binary linking the library then links the sanitizer runtimes too.
      target_link_options(ftwire_${lib} INTERFACE -fsanitize=${FTWIRE_FUZZ_SANITIZERS})
    endif()
  endforeach()
endif()

# ftwire_add_fuzzer(fuzz_<x> SOURCES ... DEPS ...): target fuzz_<x>, test fuzz_<x>_corpus replaying
# corpus/<x>/ (must stay fast: < 5 s).
function(ftwire_add_fuzzer name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  string(REGEX REPLACE "^fuzz_" "" corpus ${name})
  if(FTWIRE_FUZZ)
    add_executable(${name} ${A_SOURCES})
    target_compile_options(${name} PRIVATE ${FTWIRE_WARNINGS} ${fuzz_compile})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,${FTWIRE_FUZZ_SANITIZERS})
    set(replay -runs=0)
  else()
    add_executable(${name} ${A_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    target_compile_options(${name} PRIVATE ${FTWIRE_WARNINGS})
    set(replay "")
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${A_DEPS})
  add_test(NAME ${name}_corpus COMMAND ${name} ${replay} ${FTWIRE_FUZZ_CORPUS}/${corpus})
  ftwire_test_timeout(_timeout 60)
  set_tests_properties(${name}_corpus PROPERTIES LABELS fuzz TIMEOUT ${_timeout})
endfunction()

if(TARGET ftwire_rod AND TARGET ftwire_sim)
  # The CLI's own request handlers, compiled in (main.cpp is replaced by a registry stub).
  ftwire_add_fuzzer(fuzz_json_lines
    SOURCES fuzz_json_lines.cpp ${CMAKE_SOURCE_DIR}/services/cli/commands/model.cpp
            ${CMAKE_SOURCE_DIR}/services/cli/commands/sim.cpp
    DEPS ftwire::rod ftwire::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_include_directories(fuzz_json_lines PRIVATE ${CMAKE_SOURCE_DIR}/services/cli
                                                     ${CMAKE_SOURCE_DIR}/services/cli/commands)
endif()
if(TARGET ftwire_config)
  ftwire_add_fuzzer(fuzz_config SOURCES fuzz_config.cpp DEPS ftwire::config)
endif()
if(TARGET ftwire_sensing)
  ftwire_add_fuzzer(fuzz_rdt SOURCES fuzz_rdt.cpp DEPS ftwire::sensing)
  ftwire_add_fuzzer(fuzz_recording_csv SOURCES fuzz_recording_csv.cpp DEPS ftwire::sensing)
  ftwire_add_fuzzer(fuzz_calibration SOURCES fuzz_calibration.cpp DEPS ftwire::sensing)
endif()
if(TARGET ftwire_identification)
  ftwire_add_fuzzer(fuzz_samples_csv SOURCES fuzz_samples_csv.cpp DEPS ftwire::identification)
endif()
if(TARGET ftwire_collision)
  ftwire_add_fuzzer(fuzz_scene SOURCES fuzz_scene.cpp DEPS ftwire::collision)
endif()

# The CI smoke run (issue 17): run.sh builds the real libFuzzer harnesses with clang++ in their own
# folder (build/…/fuzz-smoke) and fuzzes each for FTWIRE_FUZZ_SMOKE_SECONDS from its seeds, with a
# fixed libFuzzer seed so that a CI run is repeatable; a crash fails the test (timeouts and OOMs
# are counted, kept in fuzz-smoke/fuzz-artifacts/, and do not). Skipped (77) without clang++.
set(FTWIRE_FUZZ_SMOKE_SECONDS 20 CACHE STRING "fuzz_smoke: seconds per harness (0: no fuzz_smoke test)")
if(NOT FTWIRE_FUZZ AND FTWIRE_FUZZ_SMOKE_SECONDS GREATER 0)
  add_test(NAME fuzz_smoke
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh -t ${FTWIRE_FUZZ_SMOKE_SECONDS} -s 1 -j 2
            -b ${CMAKE_BINARY_DIR}/fuzz-smoke)
  # The clang build of the harnesses and the libraries they exercise uses both cores.
  set_tests_properties(fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 2400 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endif()

# Regression through the real executable: bytes that are not UTF-8, then a good line.
if(TARGET ftwire AND NOT FTWIRE_FUZZ)
  ftwire_add_gtest(cli_json_lines_bytes_test SOURCES cli_json_lines_bytes_test.cpp
    DEPS ftwire_test_support nlohmann_json::nlohmann_json LABELS "integration;fuzz" TIMEOUT 60)
  add_dependencies(cli_json_lines_bytes_test ftwire)
endif()
