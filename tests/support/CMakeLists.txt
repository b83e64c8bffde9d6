# Test support: child processes for integration tests.
add_library(ftwire_test_support STATIC child_process.cpp)
target_include_directories(ftwire_test_support PUBLIC include)
target_compile_definitions(ftwire_test_support PRIVATE FTWIRE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_compile_options(ftwire_test_support PRIVATE ${FTWIRE_WARNINGS})
