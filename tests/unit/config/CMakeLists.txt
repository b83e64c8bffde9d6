ftwire_add_gtest(config_test SOURCES config_test.cpp DEPS ftwire::config ftwire_test_support LABELS unit)
