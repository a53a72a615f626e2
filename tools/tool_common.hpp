#pragma once
// Shared plumbing of the command-line tools: exit codes (docs/design.md, "The command-line contract") and error reporting.
//   0 success · 2 bad usage or bad input (the message names file, line and field) · 1 the work failed.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <type_traits>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <initializer_list>
#include <utility>
#include <vector>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/output_files.hpp"
#include "garrt/io/utf8.hpp"

namespace garrt::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

namespace detail {
/// The whole of `text` as a finite double ("nan", "inf", "1e999", "3x" are not, nor hexadecimal
/// "0x0.1", which the CSV reader and the integer options refuse too). A value below the
/// smallest normal double is a number: strtod sets ERANGE for it too, but returns the subnormal
/// ("1e-310", "4.9406564584124654e-324") or 0 ("1e-400") it rounds to; an overflow returns ±inf.
inline bool finite_number(const std::string& text, double& value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  if (text.find_first_of("xX") != std::string::npos) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return *end == '\0' && std::isfinite(value);
}

/// `v` in the fewest significant digits that read back as `v` (1 - 1e-9 is "0.999999999", not
/// the "1" of the stream's default 6 digits).
template <class T>
std::string shortest(T v) {
  std::ostringstream out;
  if constexpr (std::is_integral_v<T>) {
    out << v;
  } else {
    for (int digits = 6; digits <= 17; ++digits) {
      out.str("");
      out.precision(digits);
      out << static_cast<double>(v);
      if (std::strtod(out.str().c_str(), nullptr) == static_cast<double>(v)) break;
    }
  }
  return out.str();
}

inline CLI::Validator number_check(const char* description, bool (*accept)(double)) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        if (finite_number(text, v) && accept(v)) return {};
        return std::string("must be ") + description + ", got '" + text + "'";
      },
      "", description);
}
}  // namespace detail

/// "a,b" in the fewest digits that read back exactly: the --help default of a pair option.
inline std::string pair_text(double a, double b) { return detail::shortest(a) + "," + detail::shortest(b); }

/// Option checks that name the option and show the value as given (CLI::PositiveNumber prints its
/// bound, the largest double, as a 309-digit number and lets "inf" through).
inline const CLI::Validator kPositive = detail::number_check("a finite number > 0", [](double v) { return v > 0.0; });
inline const CLI::Validator kNonNegative =
    detail::number_check("a finite number >= 0", [](double v) { return v >= 0.0; });
inline const CLI::Validator kFinite = detail::number_check("a finite number", [](double) { return true; });

/// A value in [lo, hi] (NaN and infinities are not; CLI::Range lets NaN through). With
/// `below_hi`, a value in [lo, hi): hi itself is refused. The bounds are shown as they are
/// checked (in the fewest digits that read back exactly).
template <class T>
CLI::Validator range(T lo, T hi, bool below_hi = false) {
  const std::string d = "in [" + detail::shortest(lo) + " - " + detail::shortest(hi) + (below_hi ? ")" : "]");
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        if (detail::finite_number(text, v) && v >= static_cast<double>(lo) &&
            (below_hi ? v < static_cast<double>(hi) : v <= static_cast<double>(hi)))
          return {};
        return "must be a number " + d + ", got '" + text + "'";
      },
      d, "range");
}

/// 0, or a value in [lo, hi]: an option whose 0 selects another method (garrt-plan --motion-step 0,
/// the joint step; --range 0, OMPL's default).
inline CLI::Validator zero_or_range(double lo, double hi) {
  const std::string d = "0 or in [" + detail::shortest(lo) + " - " + detail::shortest(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        if (detail::finite_number(text, v) && (v == 0.0 || (v >= lo && v <= hi))) return {};
        return "must be a number " + d + ", got '" + text + "'";
      },
      d, "range");
}

/// Integer options are decimal: CLI11 reads them with strtoll(…, 0), so "010" was 8 (octal),
/// "0x10" 16 and "08" an error. Every integer option of a tool gets this transform from parse():
/// an optional sign and decimal digits, leading zeros read as decimal ("010" is 10); anything else
/// ("0x10", "1e3", "0b1") is refused naming the option. So is a value beyond the 64-bit type
/// (CLI11 saturated "99999999999999999999" to 2^64 − 1) and a negative one for an unsigned option
/// (CLI11 read "-1" as 2^64 − 1); narrower types are range-checked by CLI11 itself.
inline CLI::Validator decimal_integer(bool is_unsigned) {
  return CLI::Validator(
      [is_unsigned](std::string& text) -> std::string {
        const std::size_t sign = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
        const bool digits = text.size() > sign && std::all_of(text.begin() + static_cast<std::ptrdiff_t>(sign),
                                                              text.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (!digits) return "must be a whole number in decimal digits, got '" + text + "'";
        const bool negative = sign == 1 && text[0] == '-';
        std::size_t first = text.find_first_not_of('0', sign);
        if (first == std::string::npos) first = text.size() - 1;  // all zeros: keep one
        const std::string magnitude = text.substr(first);
        const std::string bound = is_unsigned ? "18446744073709551615" : negative ? "9223372036854775808"
                                                                                  : "9223372036854775807";
        const bool fits = magnitude.size() < bound.size() || (magnitude.size() == bound.size() && magnitude <= bound);
        if ((is_unsigned && negative && magnitude != "0") || !fits) {
          return "must be a whole number from " + std::string(is_unsigned ? "0" : "-9223372036854775808") + " to " +
                 (is_unsigned ? "18446744073709551615" : "9223372036854775807") + ", got '" + text + "'";
        }
        text = (negative && magnitude != "0" ? "-" : "") + magnitude;
        return {};
      },
      "", "decimal");
}
inline const CLI::Validator kDecimalInteger = decimal_integer(false);
inline const CLI::Validator kDecimalUnsigned = decimal_integer(true);

/// Text recorded in a JSON output (a density's units, its object name) must be valid UTF-8
/// (nlohmann::json refuses to write other strings): such a value is refused when the options are
/// read, naming the option, instead of after the work.
inline const CLI::Validator kUtf8 = CLI::Validator(
    [](std::string& text) -> std::string { return io::is_valid_utf8(text) ? std::string() : "must be valid UTF-8 text"; },
    "", "utf8");

/// A file name as recorded in a JSON output: any bytes a file name may hold, those that are not
/// UTF-8 as U+FFFD, so that any legal file name can be read and recorded.
inline std::string recorded_name(const std::string& name) { return io::utf8_replaced(name); }

/// A seed: decimal digits only, at most 18446744073709551615 (2^64 − 1). CLI11 alone reads "-1" as
/// 2^64 − 1 and saturates larger values there, so that different seeds would give one stream.
inline const CLI::Validator kSeed = CLI::Validator(
    [](std::string& text) -> std::string {
      const bool digits = !text.empty() && text.size() <= 20 &&
                          std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
      errno = 0;
      if (digits) std::strtoull(text.c_str(), nullptr, 10);
      if (digits && errno != ERANGE) return {};
      return "must be a whole number from 0 to 18446744073709551615, got '" + text + "'";
    },
    "", "seed");

/// strtod, and so CLI11, reads "0x0.1" as 0.0625: a number option is decimal, as the CSV reader's
/// numbers and the integer options are. parse() gives every floating-point option this check.
inline const CLI::Validator kNotHexadecimal = CLI::Validator(
    [](std::string& text) -> std::string {
      if (text.find_first_of("xX") == std::string::npos) return {};
      return "must be a number in decimal digits, got '" + text + "'";
    },
    "", "decimal");

/// Parses the command line; returns an exit code to stop with, or -1 to go on. Every integer
/// option (CLI11's type INT or UINT, a vector's elements included) is read in decimal
/// (kDecimalInteger, kDecimalUnsigned), and so is every floating-point one (kNotHexadecimal).
inline int parse(CLI::App& app, int argc, char** argv) {
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    const std::string base = type.substr(0, type.find(':'));
    if (base == "INT") option->transform(kDecimalInteger);
    if (base == "UINT") option->transform(kDecimalUnsigned);
    if (base == "FLOAT") option->check(kNotHexadecimal);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  return -1;
}

/// Runs the tool body, mapping exceptions to exit codes: bad input (ParseError, InvalidArgument)
/// → 2, anything else (an output that cannot be written, a failed computation) → 1. A
/// NumericalError (the computation failed in floating point on valid input) is reported as such.
///
/// The body runs inside an io::OutputTransaction: every file it writes through io::AtomicFile is put
/// in place when the body returns (whatever exit code it returns), all together; when it throws,
/// none is, and every previous file is left as it was.
template <class Body>
int run(const std::string& tool, Body&& body) {
  try {
    io::OutputTransaction outputs;
    const int code = body();
    outputs.commit();
    return code;
  } catch (const ParseError& e) {
    std::cerr << tool << ": error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const InvalidArgument& e) {
    std::cerr << tool << ": error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const NumericalError& e) {
    std::cerr << tool << ": error: numerical failure (the computation failed, not the input): " << e.what()
              << '\n';
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << '\n';
    return kExitFailure;
  }
}

namespace detail {
/// True when an output option names a file; an option given with an empty name is refused
/// (InvalidArgument "<opt>: an empty file name"), one not given is false.
inline bool output_given(const CLI::App& app, const char* option, const std::string& path) {
  if (path.empty() && app.count(option) > 0) throw InvalidArgument(std::string(option) + ": an empty file name");
  return !path.empty();
}
/// An output option as check_outputs compares it.
struct Output {
  const char* option;
  std::filesystem::path file;  ///< io::output_identity
  bool through;                ///< io::written_through: nothing is replaced
  int descriptor;              ///< io::named_descriptor, or -1
};

/// Two outputs that would lose one another's bytes: one file that one of them replaces, two
/// names of one descriptor of the process (`/dev/stdout`, `/dev/fd/1`: a slip), or two descriptors
/// on one regular file (`>log 2>log`: each has its own offset and overwrites the other). Two
/// streams — different descriptors on one pipe or terminal (`-o /dev/stdout --trace /dev/stderr`
/// with `2>&1`), a device named twice — are written in turn and lose nothing.
inline bool one_output(const Output& a, const Output& b) {
  if (!a.through || !b.through) return a.file == b.file;
  if (a.descriptor >= 0 && a.descriptor == b.descriptor) return true;
  std::error_code ec;
  return a.file == b.file && std::filesystem::is_regular_file(a.file, ec);
}
}  // namespace detail

/// Output or input files as check_not_inputs takes them: (option, path) or (what it is, path).
using NamedFiles = std::vector<std::pair<std::string, std::string>>;

namespace detail {
/// The status of the regular file `path` names, links followed (a descriptor's name such as
/// /dev/stdout: the file it is open on); false for a missing file or one that is not regular (a
/// pipe, a terminal, /dev/null: nothing there that an output would replace).
inline bool regular_file(const std::string& path, struct stat& st) {
  return !path.empty() && ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
}  // namespace detail

/// Refuses, before the work, an output that is one of the tool's input files (through symbolic
/// links, relative paths, /dev/fd/N; a hard link to an input is another name, which the output's
/// rename replaces without touching the input): InvalidArgument "<opt>: '<output>' is the
/// <what>[ '<input>'] (an output would replace it)" (or "write into it", for a descriptor). Names not given,
/// and inputs or outputs that are not regular files (standard input on a pipe, /dev/null), pass.
inline void check_not_inputs(const NamedFiles& outputs, const NamedFiles& inputs) {
  for (const auto& [option, output] : outputs) {
    struct stat out {};
    if (!detail::regular_file(output, out)) continue;
    // A name is replaced by a rename, which leaves another hard link to the input alone: names are
    // compared as paths (links followed); a descriptor is written into, whatever names its file.
    const bool descriptor = io::written_through(output);
    for (const auto& [what, input] : inputs) {
      struct stat in {};
      if (!detail::regular_file(input, in) || in.st_dev != out.st_dev || in.st_ino != out.st_ino) continue;
      if (!descriptor && io::output_identity(output) != io::output_identity(input)) continue;
      throw InvalidArgument(option + ": '" + output + "' is the " + what + (input == output ? "" : " '" + input + "'") +
                            (descriptor ? " (an output would write into it)" : " (an output would replace it)"));
    }
  }
}

/// Checks a tool's output options before the work, so that nothing is computed for nothing:
/// - an option given with an empty file name (`-o ""`): InvalidArgument "<opt>: an empty file name";
/// - a name where no file can be put (io::output_file_problem): InvalidArgument "<opt>: '<path>' is
///   a directory", "... is in a directory that does not exist ('<dir>')" or "... is in '<dir>',
///   which is not a directory" (no directory is created), "... is in '<dir>', where no file can be created
///   (Permission denied)", "... cannot be written (...)" for a device;
/// - two options naming one file (one output would silently replace the other), compared by
///   io::output_identity (links followed, absolute, weakly canonical: "n.json", "./n.json",
///   "$PWD/n.json" are one file, existing or not; two streams written through are not one output
///   unless they name one descriptor, detail::one_output): InvalidArgument "<opt1> and <opt2> name the
///   same file '<path>'". Options not given (empty, not on the command line) are skipped;
/// - an output that is one of the tool's `inputs` (what it is, its path): check_not_inputs.
/// The OutputTransaction refuses such a pair in any case, but only after the work.
inline void check_outputs(const CLI::App& app, std::initializer_list<std::pair<const char*, std::string>> outputs,
                          std::initializer_list<std::pair<const char*, std::string>> inputs = {}) {
  using detail::Output;
  std::vector<Output> seen;
  for (const auto& [option, path] : outputs) {
    if (!detail::output_given(app, option, path)) continue;
    if (const std::string problem = io::output_file_problem(path); !problem.empty())
      throw InvalidArgument(std::string(option) + ": '" + path + "' " + problem);
    const Output out{option, io::output_identity(path), io::written_through(path), io::named_descriptor(path)};
    for (const Output& other : seen)
      if (detail::one_output(out, other))
        throw InvalidArgument(std::string(other.option) + " and " + option + " name the same file '" + path + "'");
    seen.push_back(out);
  }
  check_not_inputs(NamedFiles(outputs.begin(), outputs.end()), NamedFiles(inputs.begin(), inputs.end()));
}

/// Checks an output option naming a directory that the tool creates with its parents when missing
/// (garrt-stroke -o, the report directory) before the work: an empty name as check_outputs; a path
/// that exists and is not a directory, or one under a file: InvalidArgument "<opt>: '<path>' is not
/// a directory" or "<opt>: '<path>': '<ancestor>' is not a directory"; a directory, or the nearest
/// existing parent of a missing one, the process may not write: "<opt>: '<path>'[: '<ancestor>']
/// cannot be written (<reason>)".
inline void check_output_directory(const CLI::App& app, const char* option, const std::string& path) {
  if (!detail::output_given(app, option, path)) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = path;  // the path, or the nearest of its parents that exists
  fs::file_status st = fs::status(p, ec);
  while (st.type() == fs::file_type::not_found && p.has_relative_path()) {
    p = p.parent_path();
    const bool here = p.empty();  // "newrep", "sub/newrep": created in the working directory
    if (here) p = ".";
    st = fs::status(p, ec);
    if (here) break;
  }
  if (!fs::exists(st)) return;
  if (fs::is_directory(st)) {  // the report's files are created in it, or it in its nearest parent
    const int error = ::faccessat(AT_FDCWD, p.c_str(), W_OK | X_OK, AT_EACCESS) == 0 ? 0 : errno;
    if (error == 0 || error == ENOENT) return;
    throw InvalidArgument(std::string(option) + ": '" + path + "'" +
                          (p == fs::path(path) ? std::string() : ": '" + p.string() + "'") + " cannot be written (" +
                          std::strerror(error) + ")");
  }
  throw InvalidArgument(std::string(option) + ": '" + path + "'" +
                        (p == fs::path(path) ? std::string() : ": '" + p.string() + "'") + " is not a directory");
}

/// Throws IoError "standard output: write failed: <reason>" for a failed write to std::cout. The
/// stream keeps no errno; the reason is learnt by flushing C's stdout again and, on a character
/// device (/dev/full), by writing one byte to it (a pipe or a file never gets a stray byte).
[[noreturn]] inline void stdout_write_failed() {
  errno = 0;
  int error = std::fflush(stdout) != 0 ? errno : 0;
  struct stat st {};
  if (error == 0 && ::isatty(STDOUT_FILENO) == 0 && ::fstat(STDOUT_FILENO, &st) == 0 && S_ISCHR(st.st_mode)) {
    const char byte = 0;
    errno = 0;
    if (::write(STDOUT_FILENO, &byte, 1) != 1) error = errno;
  }
  throw IoError(std::string("standard output: write failed: ") +
                (error != 0 ? std::strerror(error) : "the system gave no reason"));
}

/// Reads an input file with `reader`, reporting a missing or unreadable file as bad input (2).
using garrt::read_input;

inline int default_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

}  // namespace garrt::tools
