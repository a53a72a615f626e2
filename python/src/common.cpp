#include "common.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#ifdef __GLIBCXX__
#include <cxxabi.h>
#endif
#include <exception>
#include <mutex>
#include <thread>

#include "garrt/error.hpp"
#include "garrt/io/json.hpp"
#include "garrt/io/pose_csv.hpp"

namespace garrt::python {

namespace {

/// Checks that `a` is a 2-D array with `cols` columns; returns its row count.
py::ssize_t rows_of(const Doubles& a, py::ssize_t cols, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != cols) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    throw InvalidArgument(detail::concat(name, ": expected an array of shape (n, ", cols, "), got shape (", shape,
                                         a.ndim() == 1 ? ",)" : ")"));
  }
  return a.shape(0);
}

}  // namespace

namespace {

/// One pose from its 7 numbers; `i` names the row in messages.
geometry::Pose make_pose(const double (&v)[7], py::ssize_t i) {
  static const char* const kColumns[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  for (int c = 0; c < 7; ++c)
    if (!std::isfinite(v[c])) throw InvalidArgument(detail::concat("row ", i, ": column ", kColumns[c], ": not finite: ", v[c]));
  geometry::Pose pose;
  pose.position = Eigen::Vector3d(v[0], v[1], v[2]);
  pose.orientation = geometry::Quaternion(v[3], v[4], v[5], v[6]);
  if (!io::normalise_orientation(pose.orientation))
    throw InvalidArgument(detail::concat("row ", i, ": columns qw,qx,qy,qz: quaternion length ",
                                         pose.orientation.norm(), " is not within 1e-3 of 1"));
  return pose;
}

}  // namespace

std::vector<geometry::Pose> poses_from_arrays(const Doubles& positions, const py::object& quaternions) {
  const bool one_array = quaternions.is_none();
  const Doubles qa = one_array ? positions : quaternions.cast<Doubles>();
  const py::ssize_t n = rows_of(positions, one_array ? 7 : 3, one_array ? "X" : "positions");
  if (!one_array && rows_of(qa, 4, "quaternions") != n)
    throw InvalidArgument(detail::concat("positions and quaternions: ", n, " and ", qa.shape(0),
                                         " rows; they must have as many"));
  auto p = positions.unchecked<2>();
  auto q = qa.unchecked<2>();
  const py::ssize_t q0 = one_array ? 3 : 0;  // first quaternion column
  std::vector<geometry::Pose> poses;
  poses.reserve(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    const double v[7] = {p(i, 0), p(i, 1), p(i, 2), q(i, q0), q(i, q0 + 1), q(i, q0 + 2), q(i, q0 + 3)};
    poses.push_back(make_pose(v, i));
  }
  return poses;
}

py::array_t<double> poses_to_array(const std::vector<geometry::Pose>& poses) {
  py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{7}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    for (int c = 0; c < 3; ++c) o(r, c) = poses[i].position[c];
    for (int c = 0; c < 4; ++c) o(r, 3 + c) = poses[i].orientation[c];
  }
  return out;
}

py::object json_to_python(const nlohmann::json& j) {
  using value_t = nlohmann::json::value_t;
  switch (j.type()) {
    case value_t::object: {
      py::dict d;
      for (const auto& item : j.items()) d[decoded(item.key())] = json_to_python(item.value());
      return std::move(d);
    }
    case value_t::array: {
      py::list l;
      for (const auto& item : j) l.append(json_to_python(item));
      return std::move(l);
    }
    case value_t::string: return decoded(j.get_ref<const std::string&>());
    case value_t::boolean: return py::bool_(j.get<bool>());
    case value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    // A non-finite number (a diagnostic's R-hat of chains that are each constant but differ: +inf)
    // is None, as the record's JSON text has it (null), so the record can be written again.
    case value_t::number_float:
      return std::isfinite(j.get<double>()) ? py::object(py::float_(j.get<double>())) : py::object(py::none());
    default: return py::none();
  }
}

namespace {

/// `v`'s repr, at most 60 characters of it.
std::string short_repr(const py::handle& v) {
  std::string r = py::repr(v);
  return r.size() > 60 ? r.substr(0, 57) + "..." : r;
}

std::string type_name(const py::handle& v) { return Py_TYPE(v.ptr())->tp_name; }

nlohmann::json integer_to_json(const py::handle& v, const std::string& what) {
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
  if (overflow == 0) return x;
  if (overflow > 0) {
    const unsigned long long u = PyLong_AsUnsignedLongLong(v.ptr());
    if (!PyErr_Occurred()) return u;
    PyErr_Clear();
  }
  throw InvalidArgument(what + ": an integer beyond 64 bits cannot be written as JSON: " + short_repr(v));
}

std::string text_to_json(const py::handle& v, const std::string& what) {
  Py_ssize_t n = 0;
  const char* s = PyUnicode_AsUTF8AndSize(v.ptr(), &n);
  if (s == nullptr) {
    PyErr_Clear();
    throw InvalidArgument(what + ": not valid UTF-8 text: " + short_repr(v));
  }
  return std::string(s, static_cast<std::size_t>(n));
}

/// numpy.float16, float32, longdouble (numpy.float64 is a Python float already).
bool is_numpy_float(const py::handle& v) {
  static const py::handle floating = py::object(py::module_::import("numpy").attr("floating")).release();
  return PyObject_IsInstance(v.ptr(), floating.ptr()) == 1;
}

/// A numpy float as the double it converts to (float16 and float32 exactly, a longdouble rounded as
/// the readers read its decimal text).
nlohmann::json numpy_float_to_json(const py::handle& v, const std::string& what) {
  const py::object f = py::reinterpret_steal<py::object>(PyNumber_Float(v.ptr()));
  if (!f) throw py::error_already_set();
  const double x = PyFloat_AsDouble(f.ptr());
  if (std::isfinite(x)) return x;
  const bool finite = py::module_::import("numpy").attr("isfinite")(v).cast<bool>();
  if (finite)  // a longdouble beyond the doubles (1e5000)
    throw InvalidArgument(what + ": beyond the range of a double, as JSON numbers are read: " + short_repr(v));
  throw InvalidArgument(what + ": not finite: " + short_repr(v) + " (JSON has no such number)");
}

}  // namespace

nlohmann::json python_to_json(const py::handle& v, const std::string& what, int depth) {
  const bool container = PyDict_Check(v.ptr()) || PyList_Check(v.ptr()) || PyTuple_Check(v.ptr());
  if (container && depth >= io::kMaxJsonDepth)
    throw InvalidArgument(what + ": nested deeper than " + std::to_string(io::kMaxJsonDepth) +
                          " levels of arrays and objects (or it contains itself)");
  if (v.is_none()) return nullptr;
  // A numpy array as (nested) lists, a 0-d one as its number: np.arange(3) is [0, 1, 2] (it has
  // __index__, and was read as an integer: "only integer scalar arrays can be converted ...").
  if (py::isinstance<py::array>(v)) return python_to_json(v.attr("tolist")(), what, depth);
  if (PyBool_Check(v.ptr())) return v.ptr() == Py_True;
  if (Options::is_bool(v)) return PyObject_IsTrue(v.ptr()) == 1;  // numpy.bool_
  if (PyLong_Check(v.ptr())) return integer_to_json(v, what);
  if (Options::is_integer(v)) {  // a numpy integer (numpy.float64 is a float already)
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
    if (!index) throw py::error_already_set();
    return integer_to_json(index, what);
  }
  if (PyFloat_Check(v.ptr())) {
    const double x = PyFloat_AsDouble(v.ptr());
    if (!std::isfinite(x)) throw InvalidArgument(what + ": not finite: " + short_repr(v) + " (JSON has no such number)");
    return x;
  }
  if (is_numpy_float(v)) return numpy_float_to_json(v, what);
  if (PyUnicode_Check(v.ptr())) return text_to_json(v, what);
  if (PyDict_Check(v.ptr())) {
    nlohmann::json o = nlohmann::json::object();
    for (auto item : py::reinterpret_borrow<py::dict>(v)) {
      if (!PyUnicode_Check(item.first.ptr()))
        throw py::type_error(what + ": a key is " + type_name(item.first) + " " + short_repr(item.first) +
                             "; JSON keys are str");
      o[text_to_json(item.first, what)] = python_to_json(item.second, what, depth + 1);
    }
    return o;
  }
  if (container) {
    nlohmann::json a = nlohmann::json::array();
    for (auto item : py::reinterpret_borrow<py::sequence>(v)) a.push_back(python_to_json(item, what, depth + 1));
    return a;
  }
  throw py::type_error(what + ": a " + type_name(v) + " cannot be written as JSON: " + short_repr(v));
}

std::string python_names_in(std::string message, const std::vector<std::pair<std::string, std::string>>& names,
                            char joiner) {
  auto part = [&](std::size_t i) { return std::isalnum(static_cast<unsigned char>(message[i])) || message[i] == joiner; };
  for (const auto& [library, python] : names) {
    for (std::size_t at = message.find(library); at != std::string::npos; at = message.find(library, at)) {
      const std::size_t end = at + library.size();
      if ((at > 0 && part(at - 1)) || (end < message.size() && part(end))) {  // a longer name
        at = end;
        continue;
      }
      message.replace(at, library.size(), python);
      at += python.size();
    }
  }
  return message;
}

py::str decoded(const std::string& bytes) {
  PyObject* s = PyUnicode_DecodeUTF8(bytes.data(), static_cast<Py_ssize_t>(bytes.size()), "surrogateescape");
  if (s == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(s);
}

namespace {

bool finalizing() {
#if PY_VERSION_HEX >= 0x030D0000
  return Py_IsFinalizing() != 0;
#else
  return _Py_IsFinalizing() != 0;
#endif
}

/// Blocks this thread until the process exits.
[[noreturn]] void block_forever() {
  for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
}

/// PyEval_RestoreThread(state), or never returns when the interpreter is finalising. Python < 3.14
/// ends a thread that takes the GIL then with pthread_exit, a forced unwinding: caught here, where
/// the thread blocks instead (leaving the handler without rethrowing would abort too).
void restore_thread(PyThreadState* state) {
  if (finalizing()) block_forever();
#ifdef __GLIBCXX__
  try {
    PyEval_RestoreThread(state);
  } catch (abi::__forced_unwind&) {
    block_forever();
  }
#else
  PyEval_RestoreThread(state);
#endif
}

/// The GIL of a thread Python did not start (the worker), as PyGILState_Ensure takes it, with
/// restore_thread's care at finalisation; released on destruction.
class WorkerGil {
 public:
  WorkerGil() {
    if (finalizing()) block_forever();
#ifdef __GLIBCXX__
    try {
      state_ = PyGILState_Ensure();
    } catch (abi::__forced_unwind&) {
      block_forever();
    }
#else
    state_ = PyGILState_Ensure();
#endif
  }
  ~WorkerGil() { PyGILState_Release(state_); }
  WorkerGil(const WorkerGil&) = delete;
  WorkerGil& operator=(const WorkerGil&) = delete;

 private:
  PyGILState_STATE state_;
};

}  // namespace

GilReleased::~GilReleased() { restore_thread(state_); }

void Watch::call(const py::object& fn, const std::function<py::object()>& make_arg) {
  check();
  WorkerGil gil;
  try {
    fn(make_arg());
  } catch (py::error_already_set& e) {
    callback_error = std::move(e);
    cancel = true;
    throw Cancelled{};
  }
}

void run_watched(Watch& watch, const std::function<void()>& work) {
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::exception_ptr error;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    cv.notify_all();
  });
  bool interrupted = false;
  for (;;) {
    {
      GilReleased release;
      std::unique_lock<std::mutex> lock(mutex);
      if (cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
    }
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;  // the error indicator now holds the KeyboardInterrupt
      watch.cancel = true;
    }
  }
  worker.join();
  if (interrupted) throw py::error_already_set();
  if (watch.callback_error) {
    watch.callback_error->restore();  // type, value and traceback: the callback's frames stay
    watch.callback_error.reset();
    throw py::error_already_set();
  }
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const Cancelled&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);  // cancelled without a callback error: an interrupt
      throw py::error_already_set();
    }
  }
}

bool Options::is_bool(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return true;
  const py::handle type = reinterpret_cast<PyObject*>(Py_TYPE(v.ptr()));
  return py::hasattr(type, "__module__") && py::str(type.attr("__module__")).cast<std::string>() == "numpy" &&
         (py::str(type.attr("__name__")).cast<std::string>() == "bool_" ||  // NumPy 1
          py::str(type.attr("__name__")).cast<std::string>() == "bool");    // NumPy 2's numpy.bool
}

bool Options::is_integer(const py::handle& v) { return !is_bool(v) && PyIndex_Check(v.ptr()); }

void Options::finish() const {
  if (py::len(d_) == 0) return;
  std::string keys;
  for (auto item : d_) keys += (keys.empty() ? "" : ", ") + std::string(py::str(item.first));
  throw InvalidArgument(where_ + ": unknown option(s): " + keys);
}

void Options::fail(const char* key, const std::string& what) const {
  throw InvalidArgument(where_ + ": " + key + ": " + what);
}

void Options::too_large(const char* key, const py::handle& v) const {
  fail(key, "must be a finite number, got an integer beyond the range of a float: " + short_repr(v));
}

void Options::wrong_type(const char* key, const char* expected, const py::handle& v) const {
  throw py::type_error(where_ + ": " + key + ": expected " + expected + ", got " + short_repr(v) + " (" +
                       type_name(v) + ")");
}

}  // namespace garrt::python
