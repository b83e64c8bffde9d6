# Finds every external dependency; a missing one stops configuration with a line
# naming the script that installs it.
set(_ftwire_hint "run deploy/install-deps.sh (Debian 12) to install it")

macro(ftwire_require pkg)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "ftwire: dependency '${pkg}' not found: ${_ftwire_hint}")
  endif()
endmacro()

ftwire_require(Eigen3 3.4 NO_MODULE)
ftwire_require(fastcdr)
ftwire_require(fastrtps)
ftwire_require(SUNDIALS)
ftwire_require(ompl)
ftwire_require(fcl)
ftwire_require(yaml-cpp)
ftwire_require(spdlog)
ftwire_require(fmt)
ftwire_require(CLI11)
ftwire_require(nlohmann_json 3)
ftwire_require(Threads)

# libzstd (MCAP chunk compression, common/mcap): pkg-config only on Debian 12, wrapped in one target.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ZSTD QUIET IMPORTED_TARGET GLOBAL libzstd)
endif()
if(NOT ZSTD_FOUND)
  message(FATAL_ERROR "ftwire: dependency 'libzstd' (libzstd-dev) not found: ${_ftwire_hint}")
endif()
if(NOT TARGET ftwire::zstd)
  add_library(ftwire::zstd ALIAS PkgConfig::ZSTD)
endif()

find_program(FASTDDSGEN fastddsgen)
if(NOT FASTDDSGEN)
  message(FATAL_ERROR "ftwire: program 'fastddsgen' not found: ${_ftwire_hint}")
endif()

if(FTWIRE_WITH_TORCH)
  find_package(Torch QUIET)
  if(NOT Torch_FOUND)
    message(FATAL_ERROR "ftwire: dependency 'Torch' (libtorch-dev) not found: ${_ftwire_hint}, "
                        "or configure with -DFTWIRE_WITH_TORCH=OFF")
  endif()
endif()

if(FTWIRE_BUILD_TESTS)
  ftwire_require(GTest)
endif()
if(FTWIRE_BUILD_BENCH)
  ftwire_require(benchmark)
endif()

# OMPL's config exports variables, not targets: wrap them in one.
if(NOT TARGET ftwire::ompl)
  add_library(ftwire_ompl INTERFACE)
  target_include_directories(ftwire_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(ftwire_ompl INTERFACE ${OMPL_LIBRARIES})
  add_library(ftwire::ompl ALIAS ftwire_ompl)
endif()
