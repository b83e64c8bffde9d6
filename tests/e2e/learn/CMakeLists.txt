# `ftwire learn train` and `ftwire estimate --backend learned` end to end on a slice of the shared
# real recording (skips when absent). Only with FTWIRE_WITH_TORCH.
if(NOT TARGET ftwire OR NOT TARGET ftwire_learning)
  return()
endif()
ftwire_add_gtest(e2e_learn SOURCES learn_e2e_test.cpp
  DEPS ftwire_test_support nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 120)
add_dependencies(e2e_learn ftwire)
