cmake_minimum_required(VERSION 3.25)
project(iceload VERSION 0.1.0 LANGUAGES CXX)

# Options --------------------------------------------------------------------------------------
option(ICELOAD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ICELOAD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ICELOAD_BUILD_SIMULATOR "Build the Bullet simulator" ON)
option(ICELOAD_BUILD_PYTHON "Build the Python package iceload (pybind11, for /usr/bin/python3)" ON)
option(ICELOAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ICELOAD_BUILD_FUZZERS "Build the parsers' libFuzzer targets, everything under ASan + UBSan (clang)"
  OFF)
if(ICELOAD_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ICELOAD_BUILD_FUZZERS needs clang (libFuzzer): cmake --preset fuzz, or "
    "CXX=clang++ in a fresh build directory")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(IceloadTargets)
include(GNUInstallDirs)

# Dependencies (Debian 12 packages; tools/setup.sh installs them) -------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
include(IceloadFindGeographicLib)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
if(ICELOAD_BUILD_SIMULATOR)
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
endif()
find_package(nlohmann_json 3 REQUIRED)
# The Python package (python/, docs/python.md): Debian's interpreter, never a pyenv shim on PATH.
# Its extension module takes in the static libraries, so every target is position-independent.
# Not under the sanitizers: an instrumented module does not load into an uninstrumented python.
set(ICELOAD_PYTHON OFF)
if(ICELOAD_BUILD_PYTHON AND (ICELOAD_SANITIZE OR ICELOAD_BUILD_FUZZERS))
  message(STATUS "The Python package is not built with ICELOAD_SANITIZE or ICELOAD_BUILD_FUZZERS")
elseif(ICELOAD_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(ICELOAD_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "pybind11 or the Python headers not found: the Python package is not built "
      "(Debian: apt-get install pybind11-dev python3-dev)")
  endif()
endif()

# Modules ----------------------------------------------------------------------------------------
add_subdirectory(rundir)
add_subdirectory(nmea)
add_subdirectory(estimator)
add_subdirectory(design)
add_subdirectory(ingest)
add_subdirectory(live)
if(ICELOAD_BUILD_SIMULATOR)
  add_subdirectory(simulator)
endif()
add_subdirectory(scenarios)
add_subdirectory(render)

if(ICELOAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ICELOAD_PYTHON)
  add_subdirectory(python)  # after tests/: its pytest run is a CTest test
endif()
if(ICELOAD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ICELOAD_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Install: find_package(iceload) then target_link_libraries(app iceload::estimator) --------------

include(CMakePackageConfigHelpers)
install(EXPORT iceloadTargets NAMESPACE iceload:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iceload)
configure_package_config_file(cmake/iceloadConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/iceloadConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iceload)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/iceloadConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/iceloadConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/iceloadConfigVersion.cmake
  cmake/IceloadFindGeographicLib.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iceload)
