ftwire_add_gtest(test_text SOURCES test_csv.cpp DEPS ftwire::text LABELS unit)
