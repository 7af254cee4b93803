# Benchmarks (Google Benchmark). Results and how to run them: docs/performance.md.
find_package(benchmark REQUIRED)

add_executable(bench_estimator bench_estimator.cpp)
iceload_target_defaults(bench_estimator)
target_include_directories(bench_estimator PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_estimator PRIVATE iceload::estimator benchmark::benchmark fmt::fmt)

# --- design tool benchmarks (bench_design.cpp) ---
add_executable(bench_design bench_design.cpp)
iceload_target_defaults(bench_design)
target_compile_definitions(bench_design PRIVATE ICELOAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_design PRIVATE iceload::design benchmark::benchmark fmt::fmt)

# --- simulator benchmarks (bench_simulator.cpp) below ---

# --- render benchmarks (bench_render.cpp) ---
add_executable(bench_render bench_render.cpp)
iceload_target_defaults(bench_render)
target_link_libraries(bench_render PRIVATE iceload::render iceload::estimator benchmark::benchmark fmt::fmt)

# --- simulator benchmarks (bench_simulator.cpp): real-time factor vs floes, transit ----------
if(ICELOAD_BUILD_SIMULATOR)
  add_executable(bench_simulator bench_simulator.cpp)
  iceload_target_defaults(bench_simulator)
  target_link_libraries(bench_simulator PRIVATE iceload::simulator benchmark::benchmark fmt::fmt)
endif()
