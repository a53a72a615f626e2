#pragma once
// Shared plumbing of the Python bindings: numpy conversions, option dictionaries, and running
// long C++ work with the GIL released while the Python main thread watches for Ctrl-C.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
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

/// Raised by work that saw the cancel flag: the Python main thread asked it to stop.
struct Cancelled {};

/// The state shared between the watching Python thread and the work.
struct Watch {
  std::atomic<bool> cancel{false};
  /// An exception raised by a Python callback on the worker side, kept to be re-raised.
  py::object callback_error;
  /// Throws Cancelled when the watcher asked to stop.
  void check() const {
    if (cancel.load()) throw Cancelled{};
  }
  /// Calls a Python callable with `arg` under the GIL; a Python exception cancels the work and is
  /// re-raised by run_watched().
  void call(const py::object& fn, const std::function<py::object()>& make_arg);
};

/// Runs `work` on a new thread with the GIL released; every 50 ms the calling thread takes the GIL
/// and runs Python's signal handlers. A KeyboardInterrupt (or any exception from a handler) sets
/// the cancel flag, waits for the work to stop and is re-raised. C++ exceptions of the work are
/// rethrown (and translated by the module's exception translators).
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

/// Reads keyword options into C++ settings: each key must be consumed, so a misspelt option is an
/// error naming it.
class Options {
 public:
  Options(py::dict d, std::string where) : d_(std::move(d)), where_(std::move(where)) {}
  template <class T>
  void get(const char* key, T& out) {
    if (!d_.contains(key)) return;
    py::object v = d_[key];
    d_.attr("pop")(key);
    if (v.is_none()) return;
    // True would be read as 1 (sampling_rate=True was 1 Hz, kappa_prior=(True, 1) a = 1).
    if constexpr (is_number<T>::value) {
      if (is_bool(v)) fail(key, "expected a number, got " + std::string(py::repr(v)));
    } else if constexpr (is_numbers<T>::value) {
      if (py::isinstance<py::sequence>(v) && !py::isinstance<py::str>(v))
        for (auto item : py::reinterpret_borrow<py::sequence>(v))
          if (is_bool(item)) fail(key, "expected numbers, got " + std::string(py::repr(v)));
    }
    try {
      out = v.cast<T>();
    } catch (const py::cast_error&) {
      fail(key, "cannot be converted (wrong type or out of range): " + std::string(py::repr(v)));
    }
  }
  /// Python's True/False or numpy's bool_ (which pybind11 would otherwise read as 1/0).
  static bool is_bool(const py::handle& v);
  /// @throws InvalidArgument naming every key that was not read.
  void finish() const;
  [[noreturn]] void fail(const char* key, const std::string& what) const;

 private:
  py::dict d_;
  std::string where_;
};

void bind_density(py::module_& m);
void bind_fit(py::module_& m);
void bind_planning(py::module_& m);
void bind_motion(py::module_& m);

}  // namespace garrt::python
