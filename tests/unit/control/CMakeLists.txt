ftwire_add_gtest(control_law_test SOURCES law_test.cpp DEPS ftwire::control LABELS unit TIMEOUT 120)
ftwire_add_gtest(control_feedback_test SOURCES feedback_test.cpp DEPS ftwire::control LABELS unit TIMEOUT 60)
ftwire_add_gtest(control_controller_test SOURCES controller_test.cpp DEPS ftwire::control LABELS unit TIMEOUT 300)
ftwire_add_gtest(control_pairs_test SOURCES pairs_test.cpp DEPS ftwire::control LABELS unit TIMEOUT 120)
