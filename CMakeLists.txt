cmake_minimum_required(VERSION 3.25)
project(ftwire VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------- options
option(FTWIRE_WITH_TORCH "Build the learned models (LibTorch)" ON)
option(FTWIRE_BUILD_TESTS "Build unit, integration and e2e tests" ON)
option(FTWIRE_BUILD_BENCH "Build Google Benchmark executables" ON)
option(FTWIRE_WERROR "Treat warnings as errors in project code" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(FtwireDependencies)
include(FtwireHelpers)
configure_file(${CMAKE_SOURCE_DIR}/cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/ftwire/version.hpp @ONLY)

if(FTWIRE_BUILD_TESTS)
  enable_testing()
endif()

# ---------------------------------------------------------------- parts
add_subdirectory(idl)
ftwire_add_subdirectories(common)
ftwire_add_subdirectories(services)
if(FTWIRE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
