#pragma once
// Shared plumbing of the Python bindings: numpy conversions, option dictionaries, and running
// long C++ work with the GIL released while the Python main thread watches for Ctrl-C.

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "garrt/geometry/pose.hpp"

namespace garrt::python {

namespace py = pybind11;

/// A read-only C-contiguous float64 view (a copy only when the caller's array is not already one).
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Poses from an (n, 7) array x, y, z, qw, qx, qy, qz (`quaternions` None), or from an (n, 3)
/// position and an (n, 4) quaternion array [w, x, y, z]: every number finite, every quaternion
/// within 1e-3 of unit length and normalised like the pose CSV reader.
/// @throws InvalidArgument naming the argument, the row and the column.
std::vector<geometry::Pose> poses_from_arrays(const Doubles& positions, const py::object& quaternions);

/// An (n, 7) array x, y, z, qw, qx, qy, qz of poses.
py::array_t<double> poses_to_array(const std::vector<geometry::Pose>& poses);

/// A JSON value as Python objects (dict, list, str, int, float, bool, None), built here rather than by
/// Python's json module, whose recursion limit (about 1000 frames, fewer below a deep call stack)
/// raised a bare RecursionError on records the library reads (nested up to io::kMaxJsonDepth).
py::object json_to_python(const nlohmann::json& j);

/// A Python value (dict with str keys, list, tuple, str, int, float, bool, None; numpy's integers, floats
/// and bools as numbers and true/false, its arrays as (nested) lists) as JSON.
/// @param what names the value in messages (`record_`)
/// @param depth the value's nesting level in its document (the fit record is 1 in a density file):
///        arrays and objects at io::kMaxJsonDepth or deeper are refused, as the readers refuse them
/// @throws py::type_error for anything else, InvalidArgument for a number that is not finite, an
///         integer beyond 64 bits, text that is not UTF-8, or nesting too deep (a value containing itself).
nlohmann::json python_to_json(const py::handle& v, const std::string& what, int depth);

/// `message` with every whole occurrence of a library name replaced by the Python name beside it
/// (garrt-fit's `--max-iterations` by `max_iterations`, run_experiment's `time_limit_s` by
/// `time_limit`): whole when neither neighbour is alphanumeric or `joiner` ('-' in options, '_' in fields).
std::string python_names_in(std::string message, const std::vector<std::pair<std::string, std::string>>& names,
                            char joiner);

/// A str from bytes that may not be UTF-8 (a file name in a message): "surrogateescape" decoding,
/// as Python's own file names (os.fsdecode).
py::str decoded(const std::string& bytes);

/// Raised by work that saw the cancel flag: the Python main thread asked it to stop.
struct Cancelled {};

/// The state shared between the watching Python thread and the work.
struct Watch {
  std::atomic<bool> cancel{false};
  /// An exception raised by a Python callback on the worker side, kept (with its traceback) to be re-raised.
  std::optional<py::error_already_set> callback_error;
  /// Throws Cancelled when the watcher asked to stop.
  void check() const {
    if (cancel.load()) throw Cancelled{};
  }
  /// Calls a Python callable with `arg` under the GIL; a Python exception cancels the work and is
  /// re-raised by run_watched().
  void call(const py::object& fn, const std::function<py::object()>& make_arg);
};

/// py::gil_scoped_release, except that when the interpreter is finalising (the program ends while
/// this runs on a daemon thread) the GIL is not taken back: the thread blocks until the process exits,
/// as CPython 3.14 does with daemon threads. Taking it made Python < 3.14 end the thread with
/// pthread_exit, whose unwinding hit the noexcept destructor: std::terminate, SIGABRT.
class GilReleased {
 public:
  GilReleased() : state_(PyEval_SaveThread()) {}
  ~GilReleased();
  GilReleased(const GilReleased&) = delete;
  GilReleased& operator=(const GilReleased&) = delete;

 private:
  PyThreadState* state_;
};

/// Runs `work` on a new thread with the GIL released; every 50 ms the calling thread takes the GIL
/// and runs Python's signal handlers. A KeyboardInterrupt (or any exception from a handler) sets
/// the cancel flag, waits for the work to stop and is re-raised. C++ exceptions of the work are
/// rethrown (and translated by the module's exception translators). When the interpreter is
/// finalising, neither thread takes the GIL again (GilReleased): they block until the process exits.
void run_watched(Watch& watch, const std::function<void()>& work);

/// A number other than bool, or an optional one; a vector of such numbers.
template <class T>
struct is_number : std::bool_constant<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>> {};
template <class T>
struct is_number<std::optional<T>> : is_number<T> {};
template <class T>
struct is_numbers : std::false_type {};
template <class T, class A>
struct is_numbers<std::vector<T, A>> : is_number<T> {};
/// The type an option holds when given (T of std::optional<T>).
template <class T>
struct given {
  using type = T;
};
template <class T>
struct given<std::optional<T>> {
  using type = T;
};

/// What an option of type T takes, for messages ("an integer").
template <class T>
const char* expected_type() {
  using U = typename given<T>::type;
  if constexpr (std::is_same_v<U, bool>) return "True or False";
  else if constexpr (std::is_integral_v<U>) return "an integer";
  else if constexpr (std::is_floating_point_v<U>) return "a number";
  else if constexpr (std::is_same_v<U, std::string>) return "a string";
  else if constexpr (is_numbers<U>::value) return "a list of numbers";
  else return "a list of strings";
}

/// Reads keyword options into C++ settings: each key must be consumed, so a misspelt option is an
/// error naming it. A value of the wrong type is a TypeError naming the option and the type given
/// (True is not a number, 1 not True); an integer beyond the option's range a ValueError.
class Options {
 public:
  Options(py::dict d, std::string where) : d_(std::move(d)), where_(std::move(where)) {}
  template <class T>
  void get(const char* key, T& out) {
    if (!d_.contains(key)) return;
    py::object v = d_[key];
    d_.attr("pop")(key);
    if (v.is_none()) return;
    using U = typename given<T>::type;
    // True would be read as 1 (sampling_rate=True was 1 Hz, kappa_prior=(True, 1) a = 1), and 1 or
    // "no" as True by pybind11.
    if constexpr (is_number<T>::value) {
      if (is_bool(v)) wrong_type(key, expected_type<T>(), v);
    } else if constexpr (is_numbers<T>::value) {
      if (py::isinstance<py::sequence>(v) && !py::isinstance<py::str>(v))
        for (auto item : py::reinterpret_borrow<py::sequence>(v))
          if (is_bool(item)) wrong_type(key, expected_type<T>(), v);
    } else if constexpr (std::is_same_v<U, bool>) {
      if (!is_bool(v)) wrong_type(key, expected_type<T>(), v);
    }
    try {
      out = v.cast<T>();
    } catch (const py::cast_error&) {
      if constexpr (std::is_same_v<U, std::string>)
        if (py::isinstance<py::str>(v)) fail(key, "not valid UTF-8 text: " + std::string(py::repr(v)));
      if constexpr (std::is_integral_v<U> && !std::is_same_v<U, bool>)
        if (is_integer(v))
          fail(key, "must be an integer in [" + std::to_string(std::numeric_limits<U>::min()) + ", " +
                        std::to_string(std::numeric_limits<U>::max()) + "], got " + std::string(py::repr(v)));
      if constexpr (std::is_floating_point_v<U>)
        if (is_integer(v)) too_large(key, v);  // time_limit=10**400 was "expected a number"
      wrong_type(key, expected_type<T>(), v);
    }
  }
  /// Python's True/False or numpy's bool_ (which pybind11 would otherwise read as 1/0).
  static bool is_bool(const py::handle& v);
  /// An int or a numpy integer (anything with __index__), not a bool.
  static bool is_integer(const py::handle& v);
  /// @throws InvalidArgument naming every key that was not read.
  void finish() const;
  /// @throws InvalidArgument (a ValueError) "WHERE: KEY: WHAT".
  [[noreturn]] void fail(const char* key, const std::string& what) const;
  /// @throws InvalidArgument "WHERE: KEY: must be a finite number, ..." for an integer beyond a double.
  [[noreturn]] void too_large(const char* key, const py::handle& v) const;
  /// @throws py::type_error "WHERE: KEY: expected EXPECTED, got REPR (TYPE)".
  [[noreturn]] void wrong_type(const char* key, const char* expected, const py::handle& v) const;

 private:
  py::dict d_;
  std::string where_;
};

void bind_density(py::module_& m);
void bind_fit(py::module_& m);
void bind_planning(py::module_& m);
void bind_motion(py::module_& m);

}  // namespace garrt::python
