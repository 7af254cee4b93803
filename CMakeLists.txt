cmake_minimum_required(VERSION 3.25)
project(iceload VERSION 0.1.0 LANGUAGES CXX)

# Options --------------------------------------------------------------------------------------
option(ICELOAD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ICELOAD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ICELOAD_BUILD_SIMULATOR "Build the Bullet simulator" ON)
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

# Modules ----------------------------------------------------------------------------------------
add_subdirectory(rundir)
add_subdirectory(nmea)
add_subdirectory(estimator)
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
