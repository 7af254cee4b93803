# iceload::live — real time on a ship (docs/live.md): the wire format of the streams, the
# receiver that aligns them onto the IMU clock and runs a pipeline, the outputs (CSV, an NMEA
# proprietary sentence, JSON lines, the bridge page over HTTP + server-sent events) and the
# replay of a run directory as those streams. POSIX sockets; cpp-httplib (Debian) for the page.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)

# The bridge page, embedded in the library as a string (one file to edit: web/bridge.html).
set(ICELOAD_BRIDGE_HTML ${CMAKE_CURRENT_SOURCE_DIR}/web/bridge.html)
set(ICELOAD_BRIDGE_CPP ${CMAKE_CURRENT_BINARY_DIR}/bridge_html.cpp)
add_custom_command(OUTPUT ${ICELOAD_BRIDGE_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${ICELOAD_BRIDGE_HTML} -DOUTPUT=${ICELOAD_BRIDGE_CPP}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${ICELOAD_BRIDGE_HTML} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding web/bridge.html")

file(GLOB ICELOAD_LIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(iceload_live ${ICELOAD_LIVE_SOURCES} ${ICELOAD_BRIDGE_CPP})
add_library(iceload::live ALIAS iceload_live)
set_target_properties(iceload_live PROPERTIES EXPORT_NAME live OUTPUT_NAME iceload_live)
iceload_target_defaults(iceload_live)
target_include_directories(iceload_live PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(iceload_live PUBLIC iceload::estimator iceload::ingest
  PRIVATE iceload::nmea iceload::rundir fmt::fmt PkgConfig::HTTPLIB Threads::Threads)

install(TARGETS iceload_live EXPORT iceloadTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
