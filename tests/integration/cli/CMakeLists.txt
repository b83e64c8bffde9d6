# `ftwire model` and `ftwire sim equilibrium` as a user runs them: JSON lines through the real
# executable (stdin → stdout), checked against the model's own invariants and finite differences.
if(NOT TARGET ftwire)
  return()
endif()
ftwire_add_gtest(cli_json_lines_test SOURCES cli_json_lines_test.cpp
  DEPS ftwire::geometry ftwire_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 120)
add_dependencies(cli_json_lines_test ftwire)
# `ftwire dataset` as a user runs it: the sensing low-pass option against the filter's bandwidth.
ftwire_add_gtest(dataset_cli_test SOURCES dataset_cli_test.cpp
  DEPS ftwire_test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 120)
add_dependencies(dataset_cli_test ftwire)
