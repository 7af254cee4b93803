# The scenarios module, one folder a part (docs/architecture.md):
#   scoring/      the estimate against the truth: metrics.json      (needs the estimator only)
#   format/       the scenario file: its tables, the library's files (needs the simulator's options)
#   closed_loop/  simulate → calibrate → estimate → score, into one run directory (compare.cpp:
#                 the three pipelines on the same log, `iceload run --compare`)
#   sweep/        many closed loops: the case grid, the process pool, Slurm arrays (iceload::sweep),
#                 and reading a sweep directory back (iceload::sweep_results: no simulator, so
#                 that render's sweep report can link it)
#   cli/          the `iceload` command, one source file per subcommand
# and the data: library/ (scenario files), sweeps/ (sweep files), examples/ (a bundled run).
# iceload::scenarios links every part.
# iceload_scenarios_part(name [FOLDER folder] source...): library iceload::name from the sources
# in folder/ (default: name/), its headers in folder/include.
function(iceload_scenarios_part name)
  cmake_parse_arguments(PART "" "FOLDER" "" ${ARGN})
  if(NOT PART_FOLDER)
    set(PART_FOLDER ${name})
  endif()
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${PART_FOLDER})
  list(TRANSFORM PART_UNPARSED_ARGUMENTS PREPEND ${dir}/)
  add_library(iceload_${name} ${PART_UNPARSED_ARGUMENTS})
  add_library(iceload::${name} ALIAS iceload_${name})
  iceload_target_defaults(iceload_${name})
  target_include_directories(iceload_${name} PUBLIC $<BUILD_INTERFACE:${dir}/include>)
  target_link_libraries(iceload_${name} PRIVATE fmt::fmt)
endfunction()

find_package(nlohmann_json REQUIRED)
iceload_scenarios_part(sweep_results FOLDER sweep results.cpp text_file.cpp)
target_link_libraries(iceload_sweep_results PUBLIC iceload::estimator iceload::rundir
  PRIVATE nlohmann_json::nlohmann_json)

if(ICELOAD_BUILD_SIMULATOR)
  iceload_scenarios_part(scoring scoring.cpp budget.cpp ice_free_score.cpp)
  target_link_libraries(iceload_scoring PUBLIC iceload::estimator PRIVATE nlohmann_json::nlohmann_json)
  iceload_scenarios_part(format scenario.cpp)
  target_link_libraries(iceload_format PUBLIC iceload::scoring iceload::simulator)
  iceload_scenarios_part(closed_loop closed_loop.cpp)
  target_link_libraries(iceload_closed_loop PUBLIC iceload::format PRIVATE iceload::identification)
  target_sources(iceload_closed_loop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop/compare.cpp)
  iceload_scenarios_part(sweep grid.cpp toml_edit.cpp plan.cpp pool.cpp slurm.cpp)
  target_link_libraries(iceload_sweep PUBLIC iceload::closed_loop iceload::sweep_results
    PRIVATE nlohmann_json::nlohmann_json)

  add_library(iceload_scenarios INTERFACE)
  add_library(iceload::scenarios ALIAS iceload_scenarios)
  target_link_libraries(iceload_scenarios INTERFACE iceload::scoring iceload::format
    iceload::closed_loop iceload::sweep)
endif()

file(GLOB ICELOAD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(NOT ICELOAD_BUILD_SIMULATOR)
  list(FILTER ICELOAD_CLI_SOURCES EXCLUDE REGEX "cmd_(simulate|run|score|budget|ship|design)\\.cpp$")
endif()
add_executable(iceload ${ICELOAD_CLI_SOURCES})
iceload_target_defaults(iceload)
target_link_libraries(iceload PRIVATE iceload::estimator iceload::identification iceload::ingest iceload::live iceload::nmea iceload::render
  CLI11::CLI11 fmt::fmt)
if(ICELOAD_BUILD_SIMULATOR)
  target_link_libraries(iceload PRIVATE iceload::simulator iceload::scenarios iceload::design
    nlohmann_json::nlohmann_json)

  target_compile_definitions(iceload PRIVATE ICELOAD_HAVE_SIMULATOR=1)
endif()
install(TARGETS iceload RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
