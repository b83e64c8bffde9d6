# Fast DDS XML profiles applied in real processes (UDP only: no shared memory; localhost: every
# socket on 127.0.0.1), with ftwire-sensing and a peer process over real DDS.
if(NOT TARGET ftwire-sensing)
  return()
endif()
# A test helper, never installed (plain add_executable, not ftwire_add_executable).
add_executable(ftwire_profile_peer profile_peer.cpp)
target_link_libraries(ftwire_profile_peer PRIVATE ftwire::dds)
target_compile_options(ftwire_profile_peer PRIVATE ${FTWIRE_WARNINGS})

ftwire_add_gtest(dds_profiles_test SOURCES dds_profiles_test.cpp
  DEPS ftwire_test_support LABELS integration TIMEOUT 180)
add_dependencies(dds_profiles_test ftwire-sensing ftwire_profile_peer)
