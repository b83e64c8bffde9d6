# `ftwire estimate` (and `ftwire calibrate-shape`) end to end on the shared real recording
# shared/data/nitinol-2mm-820 (skips when absent): the JSON summary, the per-sample CSV against
# an independent recomputation, regression bounds on the out-of-sample median error, bad input.
if(NOT TARGET ftwire)
  return()
endif()
ftwire_add_gtest(e2e_estimate SOURCES estimate_e2e_test.cpp
  DEPS ftwire_test_support nlohmann_json::nlohmann_json Eigen3::Eigen LABELS e2e TIMEOUT 120)
add_dependencies(e2e_estimate ftwire)
