# The whole system end to end: `ftwire demo --quick` (every service as a real process on its own
# DDS domain, identification, two closed-loop goals); passes only if summary.json says passed.
add_test(NAME e2e_demo_quick
  COMMAND ftwire demo --quick --seed 1 --domain 130 --out ${CMAKE_BINARY_DIR}/e2e/demo-quick)
set_tests_properties(e2e_demo_quick PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE)
# The soft, sagging 2 mm × 820 mm wire (γ ≈ 2): seed 2 failed its first goal before the feedback
# fused the wrench with the measured pose; the live shape estimate is gated at 8 mm at each goal.
add_test(NAME e2e_demo_soft_wire
  COMMAND ftwire demo --quick --preset nitinol-2mm-820 --seed 2 --domain 135 --max-estimate-error-mm 8
          --out ${CMAKE_BINARY_DIR}/e2e/demo-soft-wire)
set_tests_properties(e2e_demo_soft_wire PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE)
# The same with DDS Security (issue 17): a fresh PKI from deploy/security/make-pki.sh, every
# service and the operator with its own identity, unauthenticated participants refused, rt/wire/*
# encrypted. The operator sees only authenticated services, so a service left unsecured fails it.
add_test(NAME e2e_demo_secure
  COMMAND ftwire demo --quick --secure --seed 1 --domain 153 --out ${CMAKE_BINARY_DIR}/e2e/demo-secure)
set_tests_properties(e2e_demo_secure PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "PASSED in [0-9.]+ s \\(DDS Security on\\)")
