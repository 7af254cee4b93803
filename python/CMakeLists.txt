# The Python package `iceload` (docs/python.md): the extension module iceload._iceload (pybind11)
# and the pure-Python package around it, laid out in the build directory as it is installed
# (build/python/iceload/: __init__.py and the module), so that PYTHONPATH=build/python imports it.
# NO_EXTRAS: no link-time optimisation of the bindings (the libraries are not LTO objects).
pybind11_add_module(iceload_python MODULE NO_EXTRAS
  src/module.cpp src/run_dir.cpp src/estimate.cpp src/testbed.cpp)
iceload_target_defaults(iceload_python)
# The static libraries' symbols stay inside the module.
target_link_options(iceload_python PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(iceload_python PROPERTIES OUTPUT_NAME _iceload
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/iceload)
target_link_libraries(iceload_python PRIVATE iceload::estimator iceload::rundir fmt::fmt)
target_compile_definitions(iceload_python PRIVATE ICELOAD_VERSION="${PROJECT_VERSION}")
if(ICELOAD_BUILD_SIMULATOR)
  # simulate, score and run: the testbed's libraries, as the iceload command calls them
  target_link_libraries(iceload_python PRIVATE iceload::simulator iceload::scenarios
    iceload::render)
  target_compile_definitions(iceload_python PRIVATE ICELOAD_HAVE_SIMULATOR=1)
endif()

# The pure-Python part, copied beside the module (again whenever it changes).
set(ICELOAD_PYTHON_SOURCES iceload/__init__.py)
foreach(file ${ICELOAD_PYTHON_SOURCES})
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()

# `cmake --install build --component python`: into the interpreter's own site directory for
# local installs, its default scheme's platlib (Debian 12: posix_local,
# /usr/local/lib/python3.11/dist-packages, on /usr/bin/python3's sys.path; a `base` of
# /usr/local would give /usr/local/local/...). Only with the component named: a plain
# `cmake --install build --prefix P` leaves it out.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE ICELOAD_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ICELOAD_PYTHON_INSTALL_DIR "${ICELOAD_PYTHON_SITE}" CACHE PATH
  "Where `cmake --install --component python` puts the package iceload")
install(TARGETS iceload_python LIBRARY DESTINATION ${ICELOAD_PYTHON_INSTALL_DIR}/iceload
  COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${ICELOAD_PYTHON_SOURCES} DESTINATION ${ICELOAD_PYTHON_INSTALL_DIR}/iceload
  COMPONENT python EXCLUDE_FROM_ALL)

# tests/python with pytest, as one CTest test (label python), against the package built here.
if(ICELOAD_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
    RESULT_VARIABLE ICELOAD_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(ICELOAD_PYTEST_MISSING)
    message(STATUS "pytest or numpy not found for ${Python_EXECUTABLE}: tests/python not run "
      "(Debian: apt-get install python3-pytest python3-numpy)")
  else()
    # No cache and no bytecode: nothing is written into the source tree.
    add_test(NAME python_tests COMMAND
      ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set(env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg
      ICELOAD_CLI=$<TARGET_FILE:iceload> ICELOAD_SOURCE_DIR=${PROJECT_SOURCE_DIR})
    set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT "${env}")
  endif()
endif()
