# iceload::design — the IMU-layout design tool's prediction and optimiser (`iceload design`,
# docs/design.md). Eigen and the estimator (its filters' options, Jacobians and least squares).
file(GLOB ICELOAD_DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(iceload_design ${ICELOAD_DESIGN_SOURCES})
add_library(iceload::design ALIAS iceload_design)
iceload_target_defaults(iceload_design)
target_include_directories(iceload_design PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(iceload_design PUBLIC iceload::estimator PRIVATE fmt::fmt)
