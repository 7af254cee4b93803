# One GoogleTest executable per module; each tests/<module>/test_*.cpp is picked up.
find_package(GTest REQUIRED)
include(GoogleTest)

function(iceload_add_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/test_*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  iceload_target_defaults(${name})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main fmt::fmt ${ARGN})
  target_compile_definitions(${name} PRIVATE
    ICELOAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ICELOAD_BINARY_DIR="${PROJECT_BINARY_DIR}"
    ICELOAD_CLI="$<TARGET_FILE:iceload>")
  add_dependencies(${name} iceload)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

iceload_add_test_suite(rundir_tests ${CMAKE_CURRENT_SOURCE_DIR}/rundir iceload::rundir)
iceload_add_test_suite(nmea_tests ${CMAKE_CURRENT_SOURCE_DIR}/nmea iceload::nmea)
iceload_add_test_suite(ingest_tests ${CMAKE_CURRENT_SOURCE_DIR}/ingest iceload::ingest
  iceload::nmea iceload::rundir iceload::estimator)
iceload_add_test_suite(live_tests ${CMAKE_CURRENT_SOURCE_DIR}/live iceload::live
  iceload::ingest iceload::nmea iceload::rundir iceload::estimator)
iceload_add_test_suite(estimator_tests ${CMAKE_CURRENT_SOURCE_DIR}/estimator iceload::estimator)
iceload_add_test_suite(design_tests ${CMAKE_CURRENT_SOURCE_DIR}/design iceload::design iceload::estimator)
iceload_add_test_suite(identification_tests ${CMAKE_CURRENT_SOURCE_DIR}/identification
  iceload::identification)
if(ICELOAD_BUILD_SIMULATOR)
  iceload_add_test_suite(simulator_tests ${CMAKE_CURRENT_SOURCE_DIR}/simulator iceload::simulator iceload::estimator)
  # The narrow phase is internal to the simulator; its test holds it against Bullet's own GJK.
  target_include_directories(simulator_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(simulator_tests PRIVATE PkgConfig::BULLET)
endif()
iceload_add_test_suite(render_tests ${CMAKE_CURRENT_SOURCE_DIR}/render iceload::render iceload::estimator)

# Regenerates the bundled example run (scenarios/examples/analytic_transit).
add_executable(make_example_run support/make_example_run.cpp)
iceload_target_defaults(make_example_run)
target_include_directories(make_example_run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(make_example_run PRIVATE iceload::estimator)
# Writes a long synthetic run (the logs-of-days benchmark, tools/bench_long_log.sh).
add_executable(make_long_run support/make_long_run.cpp)
iceload_target_defaults(make_long_run)
target_include_directories(make_long_run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(make_long_run PRIVATE iceload::estimator)

if(ICELOAD_BUILD_SIMULATOR)
  iceload_add_test_suite(scenarios_tests ${CMAKE_CURRENT_SOURCE_DIR}/scenarios iceload::scenarios
    nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 REQUIRED)  # the --compare test reads metrics.json
  iceload_add_test_suite(closed_loop_tests ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop iceload::scenarios
    nlohmann_json::nlohmann_json)
  iceload_add_test_suite(sweep_tests ${CMAKE_CURRENT_SOURCE_DIR}/sweep iceload::scenarios)
endif()

# Long tests (ten simulated minutes of a dense field): `ctest -L long`. In the default suite the
# same tests skip themselves, saying so, unless ICELOAD_LONG_TESTS=1.
if(ICELOAD_BUILD_SIMULATOR)
  add_test(NAME simulator_long_tests COMMAND simulator_tests --gtest_filter=*Long*)
  set_tests_properties(simulator_long_tests PROPERTIES ENVIRONMENT ICELOAD_LONG_TESTS=1
    LABELS long TIMEOUT 3600)
endif()
