# Test support: child processes (from common/process) and paths of built binaries.
add_library(ftwire_test_support STATIC support.cpp)
target_include_directories(ftwire_test_support PUBLIC include)
target_link_libraries(ftwire_test_support PUBLIC ftwire::process)
target_compile_definitions(ftwire_test_support PRIVATE FTWIRE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_compile_options(ftwire_test_support PRIVATE ${FTWIRE_WARNINGS})
