// iceload._iceload: the module and its errors. An iceload::InputError (a user-input error, its
// message naming file:line:key) is iceload.InputError, a ValueError with exactly that message;
// any other C++ exception is a RuntimeError.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <exception>
#include <new>

#include "bindings.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/rundir/error.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_iceload, m) {
  m.doc() = "iceload's C++ library: the run directory, the estimator and the testbed";
  m.attr("__version__") = ICELOAD_VERSION;
  m.attr("pipelines") = iceload::pipeline_names();
#ifdef ICELOAD_HAVE_SIMULATOR
  m.attr("has_simulator") = true;
#else
  m.attr("has_simulator") = false;
#endif

  // Translators run newest first: InputError, then every other std::exception as RuntimeError;
  // pybind11's own (TypeError, ValueError, ...) and std::bad_alloc pass on to its defaults.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  py::register_exception<iceload::InputError>(m, "InputError", PyExc_ValueError);

  iceload::python::bind_run_dir(m);
  iceload::python::bind_estimate(m);
  iceload::python::bind_testbed(m);
}
