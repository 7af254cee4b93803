# iceload::simulator — Bullet (double precision) hull among ice floes; links iceload::estimator
# only for the shared vessel description and load models; iceload::rundir for the files it writes.
file(GLOB ICELOAD_SIMULATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(iceload_simulator ${ICELOAD_SIMULATOR_SOURCES})
add_library(iceload::simulator ALIAS iceload_simulator)
set_target_properties(iceload_simulator PROPERTIES EXPORT_NAME simulator LINKER_LANGUAGE CXX)
iceload_target_defaults(iceload_simulator)
target_include_directories(iceload_simulator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(iceload_simulator PUBLIC iceload::estimator iceload::rundir PRIVATE PkgConfig::BULLET fmt::fmt
  GeographicLib::GeographicLib)
# The wave sums (seaway.cpp: the hull's pressure, the floes' water): `omp simd` reductions (no
# OpenMP runtime: -fopenmp-simd only enables the pragma) and selects that vectorise, FP
# exceptions being unused (-fno-trapping-math changes no value). Same values, run after run.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/seaway.cpp PROPERTIES COMPILE_OPTIONS
    "-fopenmp-simd;-fno-trapping-math")
endif()
if(ICELOAD_BUILD_FUZZERS)
  # The hull's geometry, which every scenario parse runs (sim::told_vessel), without UBSan and
  # coverage (ASan stays): 4-7× faster valid scenarios and sweeps under the fuzzers; it reads no
  # text, only values the readers have checked (docs/fuzzing.md).
  set_source_files_properties(src/hull.cpp PROPERTIES COMPILE_OPTIONS
    "-fno-sanitize=undefined,fuzzer-no-link")
endif()
