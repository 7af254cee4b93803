# iceload::ingest — a real ship's data into the run directory (docs/nmea.md): `iceload import
# nmea` from logged NMEA 0183 and IMU files. Reads through iceload::nmea, writes through
# iceload::rundir; the vessel through iceload::estimator.
file(GLOB ICELOAD_INGEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(iceload_ingest ${ICELOAD_INGEST_SOURCES})
add_library(iceload::ingest ALIAS iceload_ingest)
set_target_properties(iceload_ingest PROPERTIES EXPORT_NAME ingest OUTPUT_NAME iceload_ingest)
iceload_target_defaults(iceload_ingest)
target_include_directories(iceload_ingest PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(iceload_ingest PUBLIC iceload::estimator iceload::nmea PRIVATE iceload::rundir fmt::fmt)

install(TARGETS iceload_ingest EXPORT iceloadTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
