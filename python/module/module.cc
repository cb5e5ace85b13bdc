// The Python module urplan._urplan (python/urplan/__init__.py re-exports it): scenes, checks,
// kinematics, planning, verification, export and rendering from the library, for Python.
//
// The boundary rules: every C++ exception becomes urplan.Error (urplan.InputError for bad input)
// with the message the command line prints after "urplan COMMAND: ", so nothing unwinds into
// the interpreter; joint vectors come in as any sequence of six numbers and go out as numpy
// arrays (numpy is imported when the first array is made, not by `import urplan`); planning,
// verification and rendering release the GIL, so Python threads plan side by side, and Ctrl-C
// stops a plan in the main thread. The application's policies (trajectory files, export,
// reports, planner settings) are the library's (src/app, planners/registry): the CLI and Python
// give the same bytes.
//
// The bindings are split by area, one file each under python/module/ (bindings.h: what they
// share): convert.cc (arguments in, values out), errors.cc (the exception classes), scene.cc
// (scenes, checks, kinematics, problems), planning.cc (trajectories, plan, plan_many),
// verify_export.cc (verification, export, the controller), tasks.cc, render.cc and bench.cc (the
// sweep in parts, for urplan.distributed). This file makes the module.
#include "python/module/bindings.h"

namespace urplan::python {
namespace {

void InitModule(py::module_& m) {
  m.doc() = "urplan's C++ library for Python; import urplan, not this module.";
  m.attr("__version__") = URPLAN_VERSION;
  // Arguments are taken as Python objects and converted here (so that a wrong type is
  // urplan.InputError): pybind11's signatures would read "handle"; each docstring's first
  // line gives the call instead, in CPython's text-signature form ("name(sig)\n--\n\n"), which
  // inspect.signature and help() read.
  py::options options;
  options.disable_function_signatures();

  // The areas, the exception classes first (their translator serves every later binding).
  BindErrors(m);
  BindScene(m);
  BindPlanning(m);
  BindVerifyExport(m);
  BindTasks(m);
  BindRender(m);
  BindBench(m);
}

}  // namespace
}  // namespace urplan::python

PYBIND11_MODULE(_urplan, m) { urplan::python::InitModule(m); }
