# The whole system end to end: `ftwire demo --quick` (every service as a real process on its own
# DDS domain, identification, two closed-loop goals); passes only if summary.json says passed.
add_test(NAME e2e_demo_quick
  COMMAND ftwire demo --quick --seed 1 --domain 130 --out ${CMAKE_BINARY_DIR}/e2e/demo-quick)
set_tests_properties(e2e_demo_quick PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE)
