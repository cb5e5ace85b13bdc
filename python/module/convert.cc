// Arguments in and values out: Python objects to joint vectors, numbers, flags, names and paths,
// with the command line's messages for bad ones; numpy arrays and Python values from the
// library's vectors, paths and JSON.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "python/module/bindings.h"
#include "src/core/joint_input.h"
#include "src/core/types.h"

namespace urplan::python {

// ---- arguments in ------------------------------------------------------------------------------

std::string TypeName(py::handle obj) { return py::str(py::type::of(obj).attr("__name__")); }

bool IsSequence(py::handle obj) {
  return PySequence_Check(obj.ptr()) && !py::isinstance<py::str>(obj) &&
         !py::isinstance<py::bytes>(obj);
}

// The shape of an array-like as numpy would give it: an ndarray's own, a sequence's lengths
// down its first elements. Throws InputError for something that is neither.
py::tuple ShapeOf(py::handle obj, const std::string& name, const std::string& expected) {
  if (py::hasattr(obj, "shape") && py::hasattr(obj, "dtype")) return py::tuple(obj.attr("shape"));
  if (!IsSequence(obj)) {
    throw ArgumentTypeError(name + " must be a sequence or array of shape " + expected + ", got " +
                            TypeName(obj));
  }
  py::list dims;
  py::object level = py::reinterpret_borrow<py::object>(obj);
  while (IsSequence(level)) {
    const py::ssize_t n = py::len(level);
    dims.append(n);
    if (n == 0) break;
    level = level[py::int_(0)];
  }
  return py::tuple(dims);
}

std::string ShapeText(const py::tuple& shape) { return py::str(py::object(shape)); }
namespace {

// True and False, and numpy's bool_, are not numbers here (nor numbers truth values).
bool IsBool(py::handle obj) {
  if (py::isinstance<py::bool_>(obj)) return true;
  if (!py::hasattr(obj, "dtype") || py::hasattr(obj, "__len__")) return false;
  try {
    return py::str(obj.attr("dtype").attr("kind")).cast<std::string>() == "b";
  } catch (const py::error_already_set&) {
    return false;
  }
}

}  // namespace

// Any real Python can make a float of (int, float, numpy scalars, ...), not bools or strings.
double ToDouble(py::handle item, const std::string& where) {
  if (IsBool(item) || py::isinstance<py::str>(item) || py::isinstance<py::bytes>(item)) {
    throw ArgumentTypeError(where + " is not a number (" + TypeName(item) + ")");
  }
  // A complex number (Python's or numpy's) would lose its imaginary part: not a real number.
  if (PyComplex_Check(item.ptr()) ||
      (py::hasattr(item, "dtype") &&
       py::str(item.attr("dtype").attr("kind")).cast<std::string>() == "c")) {
    throw ArgumentTypeError(where + " is a complex number (" + TypeName(item) +
                            "); give a real one");
  }
  PyObject* f = PyNumber_Float(item.ptr());
  if (!f) {
    PyErr_Clear();
    throw ArgumentTypeError(where + " is not a number (" + TypeName(item) + ")");
  }
  const double x = PyFloat_AsDouble(f);
  Py_DECREF(f);
  return x;
}

// Six joint values in radians from any sequence or ndarray of shape (6,); NaN and infinities are
// refused with the command line's message ("q: value 3 is not a finite number").
JointVector JointsArg(py::handle obj, const std::string& name) {
  const py::tuple shape = ShapeOf(obj, name, "(6,)");
  if (shape.size() != 1 || shape[0].cast<py::ssize_t>() != kArmJoints) {
    throw InputError(name + " must have shape (6,), got " + ShapeText(shape));
  }
  std::vector<double> values;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  for (int i = 0; i < kArmJoints; ++i) {
    values.push_back(ToDouble(seq[i], name + "[" + std::to_string(i) + "]"));
  }
  return ToJointVector(values, false, name);
}

// A finite number (int or float, not bool) for an option.
double NumberArg(py::handle obj, const std::string& name, bool finite) {
  if (IsBool(obj) || !(py::isinstance<py::int_>(obj) || py::isinstance<py::float_>(obj) ||
                       py::hasattr(obj, "__float__") || py::hasattr(obj, "__index__"))) {
    throw ArgumentTypeError(name + " must be a number, got " + TypeName(obj));
  }
  const double x = ToDouble(obj, name);
  if (finite && !std::isfinite(x)) throw InputError(name + " must be a finite number");
  return x;
}

// Within [lo, hi] (or (lo, hi] when lo_open).
double RangeArg(py::handle obj, const std::string& name, double lo, double hi, bool lo_open) {
  const double x = NumberArg(obj, name);
  if (x < lo || x > hi || (lo_open && x == lo)) {
    std::string range = (lo_open ? "(" : "[") + py::str(py::float_(lo)).cast<std::string>() + ", " +
                        py::str(py::float_(hi)).cast<std::string>() + "]";
    throw InputError(name + " = " + py::str(py::float_(x)).cast<std::string>() + " is not in " +
                     range);
  }
  return x;
}

// Any integer Python can index with (int, numpy integers: operator.index), not bools or floats.
long long IntArg(py::handle obj, const std::string& name, long long lo, long long hi) {
  if (IsBool(obj) || !py::hasattr(obj, "__index__")) {
    throw ArgumentTypeError(name + " must be an integer, got " + TypeName(obj));
  }
  PyObject* index = PyNumber_Index(obj.ptr());
  if (!index) {
    PyErr_Clear();
    throw ArgumentTypeError(name + " must be an integer, got " + TypeName(obj));
  }
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(index, &overflow);
  Py_DECREF(index);
  if (overflow != 0) throw InputError(name + " is out of range");
  if (x < lo || x > hi) {
    throw InputError(name + " = " + std::to_string(x) + " is not in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return x;
}

// True or False (numpy's bool_ too); not 0, 1 or None.
bool BoolArg(py::handle obj, const std::string& name) {
  if (!IsBool(obj)) {
    throw ArgumentTypeError(name + " must be True or False, got " + TypeName(obj));
  }
  return PyObject_IsTrue(obj.ptr()) == 1;
}

std::string StringArg(py::handle obj, const std::string& name) {
  if (!py::isinstance<py::str>(obj))
    throw ArgumentTypeError(name + " must be a str, got " + TypeName(obj));
  return obj.cast<std::string>();
}

// A file name argument: str or os.PathLike.
std::string FileArg(py::handle obj, const std::string& name) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::hasattr(obj, "__fspath__")) {
    py::object p = obj.attr("__fspath__")();
    if (py::isinstance<py::str>(p)) return p.cast<std::string>();
  }
  throw ArgumentTypeError(name + " must be a path (str or os.PathLike), got " + TypeName(obj));
}

// Keyword options checked against a table: an unknown name is bad input, naming it and the
// known ones.
using OptionSetters = std::vector<std::pair<std::string, std::function<void(py::handle)>>>;

void ApplyOptions(const py::kwargs& kwargs, const OptionSetters& setters, const std::string& what) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    bool found = false;
    for (const auto& [known, set] : setters) {
      if (known == name) {
        set(value);
        found = true;
        break;
      }
    }
    if (!found) {
      std::vector<std::string> names;
      for (const auto& s : setters) names.push_back(s.first);
      throw InputError("unknown " + what + " '" + name + "'; " + what +
                       "s are: " + JoinNames(names));
    }
  }
}

// ---- values out --------------------------------------------------------------------------------

py::array_t<double> Array(const double* data, std::vector<py::ssize_t> shape) {
  py::array_t<double> out(shape);
  std::copy(data, data + out.size(), out.mutable_data());
  return out;
}

py::array_t<double> JointsArray(const JointVector& q) { return Array(q.data(), {kArmJoints}); }

py::array_t<double> PathArray(const Path& path) {
  py::array_t<double> out({static_cast<py::ssize_t>(path.size()), py::ssize_t{kArmJoints}});
  double* p = out.mutable_data();
  for (const JointVector& q : path) p = std::copy(q.data(), q.data() + kArmJoints, p);
  return out;
}

// `array` made read-only.
py::array ReadOnly(py::array array) {
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

// ---- more arguments in -------------------------------------------------------------------------

std::optional<std::string> OptionalStringArg(py::handle obj, const std::string& name) {
  if (obj.is_none()) return std::nullopt;
  return StringArg(obj, name);
}

// Joint values given in degrees (deg=True) in radians; messages then speak degrees too.
JointVector Radians(JointVector q, bool deg) {
  if (deg) q *= kPi / 180.0;
  return q;
}
Path Radians(Path path, bool deg) {
  for (JointVector& q : path) q = Radians(q, deg);
  return path;
}

// The configurations of an (N, 6) batch, every value finite; InputError naming the row.
Path BatchArg(py::handle obj, const std::string& name) {
  const py::tuple shape = ShapeOf(obj, name, "(N, 6)");
  if (shape.size() != 2 || shape[1].cast<py::ssize_t>() != kArmJoints) {
    throw InputError(name + " must have shape (N, 6), got " + ShapeText(shape));
  }
  // A complex array would be cast with its imaginary part dropped: refused, as a number is.
  if (const py::array raw = py::array::ensure(obj); raw && raw.dtype().kind() == 'c') {
    throw ArgumentTypeError(name + " holds complex numbers; give real ones");
  }
  const py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw ArgumentTypeError(name + " must be an array of numbers");
  Path out(static_cast<std::size_t>(a.shape(0)));
  const double* data = a.data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (int j = 0; j < kArmJoints; ++j) {
      const double x = data[i * kArmJoints + j];
      if (!std::isfinite(x)) {
        throw InputError(name + "[" + std::to_string(i) + ", " + std::to_string(j) +
                         "] is not a finite number");
      }
      out[i][j] = x;
    }
  }
  return out;
}

}  // namespace urplan::python
