# DDS Security end to end (issue 17): a PKI from deploy/security/make-pki.sh in a temporary
# folder, ftwire-sim, ftwire-sensing and ftwire-arm with their own identities, and peer processes
# without credentials, with a foreign CA's identity or with too few permissions.
if(NOT TARGET ftwire-sim OR NOT TARGET ftwire-sensing OR NOT TARGET ftwire-arm)
  return()
endif()
# A test helper, never installed (plain add_executable, not ftwire_add_executable).
add_executable(ftwire_security_peer security_peer.cpp)
target_link_libraries(ftwire_security_peer PRIVATE ftwire::dds CLI11::CLI11)
target_compile_options(ftwire_security_peer PRIVATE ${FTWIRE_WARNINGS})

ftwire_add_gtest(security_test SOURCES security_test.cpp
  DEPS ftwire::dds ftwire_test_support LABELS integration TIMEOUT 240)
add_dependencies(security_test ftwire-sim ftwire-sensing ftwire-arm ftwire_security_peer)
ftwire_sanitizer_regex_warning(security_test)
