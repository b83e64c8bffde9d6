ftwire_add_gtest(process_test SOURCES process_test.cpp DEPS ftwire::process LABELS unit)
