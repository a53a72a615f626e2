#pragma once
/// @file
/// Exceptions for misuse and bad input, and the internal-invariant assertion.
///
/// Bad parameters throw garrt::InvalidArgument naming the function and the parameter; bad files
/// throw garrt::ParseError whose message names the file, line and field, e.g.
/// "grasps.csv:17: column qw: not a number: 'abc'". A computation that fails in floating point on
/// valid parameters (a density found not log-concave, no finite starting point, a sampler that does
/// not terminate, a matrix that is no longer positive definite) throws garrt::NumericalError.
/// Outcomes an algorithm may legitimately fail to reach are returned as values, never thrown.

#include <cassert>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace garrt {

/// A function was called with parameters outside its domain.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A file (or a string standing for one) could not be read: the message names file, line and field.
class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An input/output operation on the file system failed (cannot open, cannot rename, disk full).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A numerical computation failed on valid parameters (the work itself failed, not the input):
/// e.g. a log density found not to be log-concave, no finite starting point, a sampler whose
/// search does not terminate. The samplers catch it to fall back to a more robust method.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
/// A value as messages print it; a floating-point one in the fewest significant digits (6 to 17)
/// that read back as it: 0.7 is "0.7", not the "0.69999999999999996" of 17 digits.
template <class T>
void put(std::ostringstream& os, T&& v) {
  if constexpr (std::is_floating_point_v<std::decay_t<T>>) {
    const double d = static_cast<double>(v);
    for (int digits = 6; digits <= 17; ++digits) {
      std::ostringstream t;
      t.precision(digits);
      t << d;
      if (digits == 17 || std::strtod(t.str().c_str(), nullptr) == d) {
        os << t.str();
        return;
      }
    }
  } else {
    os << std::forward<T>(v);
  }
}

template <class... Args>
std::string concat(Args&&... args) {
  std::ostringstream os;
  os.precision(17);  // for what is not a floating-point number (an Eigen vector, say)
  (put(os, std::forward<Args>(args)), ...);
  return os.str();
}
}  // namespace detail

/// Throws InvalidArgument with "<where>: <what...>" when `condition` is false.
template <class... Args>
inline void check_arg(bool condition, const char* where, Args&&... what) {
  if (!condition) throw InvalidArgument(detail::concat(where, ": ", std::forward<Args>(what)...));
}

/// Runs `reader()`, which reads an input file; an IoError (missing, unreadable) becomes a ParseError
/// with the same message: an input that cannot be read is bad input like a malformed one.
template <class Reader>
auto read_input(Reader&& reader) -> decltype(reader()) {
  try {
    return reader();
  } catch (const IoError& e) {
    throw ParseError(e.what());
  }
}

/// Throws InvalidArgument "<where>: <field>: must be finite and > 0, got <value>" unless it is.
inline void check_positive(double value, const char* where, const char* field) {
  check_arg(std::isfinite(value) && value > 0.0, where, field, ": must be finite and > 0, got ", value);
}

}  // namespace garrt

/// Internal invariant on a hot path; compiled out under NDEBUG.
#define GARRT_ASSERT(expr) assert(expr)
