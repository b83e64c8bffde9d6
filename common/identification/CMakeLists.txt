# Identification of the wire parameters η = (c1, c2, c3, L) from (ã, b̃) samples (issue 6).
# common/rod is configured after this folder (alphabetical order), so test for its CMakeLists
# rather than for the target; targets are resolved at generate time. Without rod the library is
# not declared and everything that needs it checks if(TARGET ftwire_identification).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../rod/CMakeLists.txt)
  ftwire_add_library(identification
    SOURCES
      src/absolute_cost.cpp
      src/bounds.cpp
      src/config.cpp
      src/cost.cpp
      src/csv.cpp
      src/data_check.cpp
      src/differential_cost.cpp
      src/estimator.cpp
      src/excitation.cpp
      src/levenberg_marquardt.cpp
      src/model.cpp
      src/persistence.cpp
      src/pso.cpp
      src/rng.cpp
      src/sample.cpp
      src/status.cpp
      src/uncertainty.cpp
    DEPS ftwire::rod ftwire::random ftwire::geometry Eigen3::Eigen
    PRIVATE_DEPS nlohmann_json::nlohmann_json ftwire::text)
else()
  message(STATUS "ftwire: identification skipped (ftwire::rod not available yet)")
endif()
