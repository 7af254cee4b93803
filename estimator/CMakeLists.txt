# iceload::estimator — the paper's method; Eigen only (no Bullet). The log format is iceload::rundir.

# Compile the Wageningen B-series table into the library (no data path needed at run time).
set(ICELOAD_BSERIES_TABLE ${CMAKE_CURRENT_SOURCE_DIR}/data/wageningen_b_series.txt)
set(ICELOAD_BSERIES_CPP ${CMAKE_CURRENT_BINARY_DIR}/bseries_table.cpp)
file(READ ${ICELOAD_BSERIES_TABLE} ICELOAD_BSERIES_TEXT)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/bseries_table.cpp.in ${ICELOAD_BSERIES_CPP} @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ICELOAD_BSERIES_TABLE})

# Sources are globbed so that each estimator stage can live in its own file.
file(GLOB ICELOAD_ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(iceload_estimator ${ICELOAD_ESTIMATOR_SOURCES} ${ICELOAD_BSERIES_CPP})
add_library(iceload::estimator ALIAS iceload_estimator)
set_target_properties(iceload_estimator PROPERTIES EXPORT_NAME estimator OUTPUT_NAME iceload_estimator)
iceload_target_defaults(iceload_estimator)
target_include_directories(iceload_estimator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(iceload_estimator
  PUBLIC iceload::rundir Eigen3::Eigen tomlplusplus::tomlplusplus
  PRIVATE fmt::fmt GeographicLib::GeographicLib)

install(TARGETS iceload_estimator EXPORT iceloadTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# iceload::identification — open-water identification by nonlinear least squares (Ceres).
# Not part of the installed package: it is the `iceload identify` command's and the closed loop's.
find_package(Ceres REQUIRED)
file(GLOB ICELOAD_IDENTIFICATION_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/identification/src/*.cpp)
add_library(iceload_identification ${ICELOAD_IDENTIFICATION_SOURCES})
add_library(iceload::identification ALIAS iceload_identification)
iceload_target_defaults(iceload_identification)
target_include_directories(iceload_identification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/identification/include>)
target_link_libraries(iceload_identification PUBLIC iceload::estimator PRIVATE Ceres::ceres fmt::fmt)
