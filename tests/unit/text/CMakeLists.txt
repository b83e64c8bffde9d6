ftwire_add_gtest(test_text SOURCES test_csv.cpp test_utf8.cpp DEPS ftwire::text LABELS unit)
