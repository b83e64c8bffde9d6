ftwire_add_executable(ftwire_echo_peer SOURCES echo_peer.cpp DEPS ftwire::dds)
target_include_directories(ftwire_echo_peer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

ftwire_add_gtest(dds_roundtrip_test SOURCES roundtrip_test.cpp
  DEPS ftwire::dds ftwire_test_support LABELS integration TIMEOUT 240)
target_include_directories(dds_roundtrip_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(dds_roundtrip_test ftwire_echo_peer)

ftwire_add_executable(ftwire-probe SOURCES probe_service.cpp DEPS ftwire::service)
ftwire_add_gtest(service_base_test SOURCES service_base_test.cpp
  DEPS ftwire_test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 240)
add_dependencies(service_base_test ftwire-probe ftwire)
