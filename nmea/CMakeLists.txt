# iceload::nmea — NMEA 0183 sentences (docs/nmea.md): one line in, a typed sentence or the reason
# it was dropped out. Parsing only: no clock, no state; fmt and the standard library.
file(GLOB ICELOAD_NMEA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(iceload_nmea ${ICELOAD_NMEA_SOURCES})
add_library(iceload::nmea ALIAS iceload_nmea)
set_target_properties(iceload_nmea PROPERTIES EXPORT_NAME nmea OUTPUT_NAME iceload_nmea)
iceload_target_defaults(iceload_nmea)
target_include_directories(iceload_nmea PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(iceload_nmea PRIVATE fmt::fmt)

install(TARGETS iceload_nmea EXPORT iceloadTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
