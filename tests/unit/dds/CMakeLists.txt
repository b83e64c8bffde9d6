ftwire_add_gtest(dds_helpers_test SOURCES dds_helpers_test.cpp handshake_watch_test.cpp DEPS ftwire::dds ftwire_test_support LABELS unit)
