#pragma once
// Shared plumbing of the command-line tools: exit codes (docs/design.md, "The command-line contract") and error reporting.
//   0 success · 2 bad usage or bad input (the message names file, line and field) · 1 the work failed.

#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <initializer_list>
#include <utility>
#include <vector>
#include <iostream>
#include <string>
#include <thread>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"

namespace garrt::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

/// Parses the command line; returns an exit code to stop with, or -1 to go on.
inline int parse(CLI::App& app, int argc, char** argv) {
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

/// Refuses two output options naming one file (one output would silently replace the other):
/// InvalidArgument "<opt1> and <opt2> name the same file '<path>'". Empty paths (an option not
/// given) are skipped. Run before the work, so that nothing is computed for nothing; the tool's
/// OutputTransaction refuses such a pair in any case.
inline void check_distinct_outputs(std::initializer_list<std::pair<const char*, std::string>> outputs) {
  std::vector<std::pair<const char*, std::filesystem::path>> seen;
  for (const auto& [option, path] : outputs) {
    if (path.empty()) continue;
    std::error_code ec;
    std::filesystem::path key = std::filesystem::weakly_canonical(path, ec);
    if (ec) key = std::filesystem::absolute(path).lexically_normal();
    for (const auto& [other, other_key] : seen)
      if (other_key == key)
        throw InvalidArgument(std::string(other) + " and " + option + " name the same file '" + path + "'");
    seen.emplace_back(option, key);
  }
}

/// Reads an input file with `reader`, reporting a missing or unreadable file as bad input (2).
using garrt::read_input;

inline int default_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

}  // namespace garrt::tools
