# iceload::rundir — the run directory's contract (README, "The run directory"): file names and
# columns, the CSV reader and writer, the atomic write, metrics.json, the interpolation of its
# series and the scene recording. Eigen for the scene's types; no other iceload module.
find_package(Threads REQUIRED)  # the CSV writer's background thread
file(GLOB ICELOAD_RUNDIR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(iceload_rundir ${ICELOAD_RUNDIR_SOURCES})
add_library(iceload::rundir ALIAS iceload_rundir)
set_target_properties(iceload_rundir PROPERTIES EXPORT_NAME rundir OUTPUT_NAME iceload_rundir)
iceload_target_defaults(iceload_rundir)
target_include_directories(iceload_rundir PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(iceload_rundir
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)

install(TARGETS iceload_rundir EXPORT iceloadTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
