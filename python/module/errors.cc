// The Python exception classes (urplan.Error and its subclasses) and the translation of every C++
// exception into one of them, with the command line's message.
#include <filesystem>
#include <new>
#include <string>

#include "python/module/bindings.h"
#include "src/model/mujoco_handlers.h"
#include "src/platform/socket.h"

namespace urplan::python {
namespace {

// The Python exception classes, made in the module's init.
PyObject* g_error = nullptr;             // urplan.Error(Exception)
PyObject* g_input_error = nullptr;       // urplan.InputError(Error, ValueError)
PyObject* g_render_error = nullptr;      // urplan.RenderError(InputError)
PyObject* g_controller_error = nullptr;  // urplan.ControllerError(Error, ConnectionError)
PyObject* g_type_error = nullptr;        // urplan.ArgumentTypeError(InputError, TypeError)
PyObject* g_missing_file = nullptr;      // urplan.MissingFileError(InputError, FileNotFoundError)
PyObject* g_not_verified = nullptr;      // urplan.NotVerified(Error)

void TranslateExceptions(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const py::error_already_set&) {
    throw;  // a Python exception on its way through: pybind11 restores it
  } catch (const py::builtin_exception&) {
    throw;  // pybind11's own (cast errors, stop_iteration): its translator maps them
  } catch (const NotVerifiedError& e) {
    py::object error = py::reinterpret_borrow<py::object>(g_not_verified)(e.what());
    error.attr("report") = ToPython(e.report);
    PyErr_SetObject(g_not_verified, error.ptr());
  } catch (const RenderError& e) {
    PyErr_SetString(g_render_error, e.what());
  } catch (const NetworkError& e) {
    PyErr_SetString(g_controller_error, e.what());
  } catch (const ArgumentTypeError& e) {
    PyErr_SetString(g_type_error, e.what());
  } catch (const MissingFileError& e) {
    PyErr_SetString(g_missing_file, e.what());
  } catch (const InputError& e) {
    PyErr_SetString(g_input_error, e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the system refuses (the command line's wording).
    const std::string message = e.code().message() + ": '" + e.path1().string() + "'";
    PyErr_SetString(g_input_error, message.c_str());
  } catch (const MujocoError& e) {
    const std::string message = std::string("internal error in MuJoCo: ") + e.what();
    PyErr_SetString(g_error, message.c_str());
  } catch (const std::bad_alloc&) {
    PyErr_SetString(PyExc_MemoryError, "urplan: out of memory");
  } catch (const std::exception& e) {
    PyErr_SetString(g_error, (std::string("internal error: ") + e.what()).c_str());
  } catch (...) {
    PyErr_SetString(g_error, "internal error: an unknown C++ exception");
  }
}

// `bases`: one exception class, or a tuple of them.
PyObject* NewException(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("urplan.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

}  // namespace

void BindErrors(py::module_& m) {
  g_error = NewException(m, "Error", PyExc_Exception,
                         "Anything urplan refuses or cannot do; the message says what and where.");
  g_input_error = NewException(
      m, "InputError",
      py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)).release().ptr(),
      "Bad input: a file, field, value or option (the command line's "
      "exit status 2), with the command line's message. A ValueError.");
  g_type_error = NewException(
      m, "ArgumentTypeError",
      py::make_tuple(py::handle(g_input_error), py::handle(PyExc_TypeError)).release().ptr(),
      "An argument of the wrong type (a TypeError and an InputError).");
  g_missing_file =
      NewException(m, "MissingFileError",
                   py::make_tuple(py::handle(g_input_error), py::handle(PyExc_FileNotFoundError))
                       .release()
                       .ptr(),
                   "A file that does not exist (a FileNotFoundError and an InputError).");
  g_render_error = NewException(m, "RenderError", g_input_error,
                                "Rendering cannot start or go on (no EGL display, a size the GL "
                                "cannot make); the message says what to install or change.");
  g_not_verified = NewException(m, "NotVerified", g_error,
                                "The motion could not be verified (export refuses it); .report "
                                "holds the verification report.");
  g_controller_error = NewException(
      m, "ControllerError",
      py::make_tuple(py::handle(g_error), py::handle(PyExc_ConnectionError)).release().ptr(),
      "The controller cannot be reached, timed out, or answered "
      "outside the RTDE protocol (the command line's exit status "
      "1, with its message).");
  py::register_exception_translator(&TranslateExceptions);
}

}  // namespace urplan::python
