# libFuzzer targets of the parsers (ICELOAD_BUILD_FUZZERS, clang only; the `fuzz` preset and
# tools/fuzz.sh; docs/fuzzing.md). Each takes one input as a file's contents; its seeds are in
# corpus/<name>/. `fuzzers` builds them all.
add_custom_target(fuzzers)

# iceload_add_fuzzer(name library...): fuzz_<name> from fuzz_<name>.cpp.
function(iceload_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  iceload_target_defaults(fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE fmt::fmt ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE ICELOAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzzers fuzz_${name})
endfunction()

iceload_add_fuzzer(csv iceload::rundir)
iceload_add_fuzzer(npy iceload::rundir)
iceload_add_fuzzer(metrics iceload::rundir)
iceload_add_fuzzer(scene iceload::rundir)
iceload_add_fuzzer(nmea iceload::nmea iceload::rundir)
iceload_add_fuzzer(live iceload::live iceload::estimator)
iceload_add_fuzzer(vessel iceload::estimator)
iceload_add_fuzzer(options iceload::estimator)
iceload_add_fuzzer(run_log iceload::estimator)
iceload_add_fuzzer(sweep_plan iceload::sweep_results)
if(ICELOAD_BUILD_SIMULATOR)
  iceload_add_fuzzer(sim_scenario iceload::simulator)
  iceload_add_fuzzer(scenario iceload::format)
  iceload_add_fuzzer(sweep iceload::sweep)
endif()
