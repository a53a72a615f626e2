#include "common.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "garrt/error.hpp"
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

void Watch::call(const py::object& fn, const std::function<py::object()>& make_arg) {
  check();
  py::gil_scoped_acquire gil;
  try {
    fn(make_arg());
  } catch (py::error_already_set& e) {
    callback_error = e.value();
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
      py::gil_scoped_release release;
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
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(watch.callback_error.ptr())), watch.callback_error.ptr());
    watch.callback_error = py::object();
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
         py::str(type.attr("__name__")).cast<std::string>() == "bool_";
}

void Options::finish() const {
  if (py::len(d_) == 0) return;
  std::string keys;
  for (auto item : d_) keys += (keys.empty() ? "" : ", ") + std::string(py::str(item.first));
  throw InvalidArgument(where_ + ": unknown option(s): " + keys);
}

void Options::fail(const char* key, const std::string& what) const {
  throw InvalidArgument(where_ + ": " + key + ": " + what);
}

}  // namespace garrt::python
