# Soak of the perception chain (ftwire-sensing → ftwire-shape over DDS at 1 kHz): RSS and latency
# per window. `soak_short` (2 min) runs in the README's test command and gates bounded RSS; the
# 1-hour figures of the README come from `build/release/bin/soak --seconds 3600 --window 60`.
if(NOT TARGET ftwire-sensing OR NOT TARGET ftwire-shape)
  return()
endif()
add_executable(soak soak.cpp)
target_link_libraries(soak PRIVATE ftwire::dds ftwire_test_support)
target_include_directories(soak PRIVATE ${CMAKE_SOURCE_DIR}/tests/integration/sensing)
target_compile_options(soak PRIVATE ${FTWIRE_WARNINGS})
add_dependencies(soak ftwire-sensing ftwire-shape)
add_test(NAME soak_short COMMAND soak --seconds 120 --window 10 --warmup 30 --max-growth-mib 1.0 --max-loss 0.2)
set_tests_properties(soak_short PROPERTIES TIMEOUT 300 LABELS "soak;integration")
