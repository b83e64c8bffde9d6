if(TARGET ftwire_identification)
  ftwire_add_gtest(test_identification_parts
    SOURCES test_parts.cpp
    DEPS ftwire::identification
    LABELS unit identification TIMEOUT 60)
  ftwire_add_gtest(test_identification_estimator
    SOURCES test_estimator.cpp
    DEPS ftwire::identification
    LABELS unit identification TIMEOUT 60)
  ftwire_add_gtest(test_identification_io
    SOURCES test_io.cpp
    DEPS ftwire::identification
    LABELS unit identification TIMEOUT 60)
  ftwire_add_gtest(test_identification_excitation
    SOURCES test_excitation.cpp
    DEPS ftwire::identification
    LABELS unit identification TIMEOUT 60)
  ftwire_add_gtest(test_identification_gravity
    SOURCES test_gravity.cpp
    DEPS ftwire::identification ftwire::sim
    LABELS unit identification TIMEOUT 60)
endif()
