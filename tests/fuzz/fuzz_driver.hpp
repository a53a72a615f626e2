#pragma once
/// @file
/// The shared part of the libFuzzer targets in tests/fuzz (docs/reliability.md, "Fuzzing").
///
/// A target defines `void garrt::fuzz::one_input(std::string_view input)`, which parses the input
/// and checks what it promises. An input may be refused with garrt::ParseError or
/// garrt::InvalidArgument (the tools' exit 2); any other exception, a crash, a sanitizer report, or
/// more than a second on one input is a bug.
///
/// Built with -DGARRT_LIBFUZZER and -fsanitize=fuzzer (clang; scripts/fuzz) this is a libFuzzer
/// target. Otherwise main() below replays every file of the corpus folders given on the command
/// line and then runs a fixed-seed mutation loop over them, so that ctest (GCC, and the ASan + UBSan
/// build) replays the corpora that live in the repository:
///   fuzz_<target> [--runs N] CORPUS_DIR_OR_FILE...
/// (GARRT_FUZZ_TRACE=FILE keeps the input being run in FILE: after a hang, it is the culprit).

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/error.hpp"

namespace garrt::fuzz {

void one_input(std::string_view input);

/// Tokens the mutation loop inserts (a target may define a longer list).
extern const std::vector<std::string> kTokens;

/// one_input() with the refusals a parser may give swallowed.
inline void checked(std::string_view input) {
  try {
    one_input(input);
  } catch (const garrt::ParseError&) {
  } catch (const garrt::InvalidArgument&) {
  }
}

}  // namespace garrt::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  garrt::fuzz::checked(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}

#ifndef GARRT_LIBFUZZER
namespace garrt::fuzz::detail {

inline std::vector<std::string> read_corpus(const std::vector<std::string>& paths) {
  std::vector<std::filesystem::path> files;
  for (const auto& p : paths) {
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else {
      files.emplace_back(p);
    }
  }
  std::sort(files.begin(), files.end());  // a fixed order, so that the mutation loop is repeatable
  std::vector<std::string> out;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    out.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return out;
}

inline void mutate(std::string& s, const std::vector<std::string>& corpus, std::mt19937_64& rng) {
  auto below = [&rng](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  switch (rng() % 6) {
    case 0:  // flip a byte
      if (!s.empty()) s[below(s.size())] = static_cast<char>(rng());
      break;
    case 1:  // delete a span
      if (!s.empty()) {
        const std::size_t at = below(s.size());
        s.erase(at, 1 + below(std::min<std::size_t>(64, s.size() - at)));
      }
      break;
    case 2:  // duplicate a span
      if (!s.empty()) {
        const std::size_t at = below(s.size());
        s.insert(below(s.size() + 1), s.substr(at, 1 + below(64)));
      }
      break;
    case 3:  // insert a token
      s.insert(below(s.size() + 1), kTokens[below(kTokens.size())]);
      break;
    case 4:  // splice another input's tail
      if (!corpus.empty()) {
        const std::string& o = corpus[below(corpus.size())];
        s = s.substr(0, below(s.size() + 1)) + o.substr(below(o.size() + 1));
      }
      break;
    default:  // replace a digit run by an extreme number
      for (std::size_t i = below(s.size() + 1); i < s.size(); ++i) {
        if (s[i] >= '0' && s[i] <= '9') {
          static const char* kExtremes[] = {"1e308", "-1e308", "1e-320", "nan", "inf", "18446744073709551616", "-0", "0"};
          s.replace(i, 1, kExtremes[below(8)]);
          break;
        }
      }
  }
  if (s.size() > 1 << 16) s.resize(1 << 16);
}

/// Runs one input; false (with a report) on a bug or an input slower than a second. With
/// GARRT_FUZZ_TRACE=FILE each input is written to FILE first, so that a hang leaves its input there.
inline bool run(const std::string& input, const std::string& what) {
  if (const char* trace = std::getenv("GARRT_FUZZ_TRACE")) std::ofstream(trace, std::ios::binary | std::ios::trunc) << input;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    checked(input);
  } catch (const std::exception& e) {
    std::cerr << "fuzz: " << what << ": uncaught exception: " << e.what() << "\n--- input ---\n" << input << "\n---\n";
    return false;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (s > 1.0) {
    std::cerr << "fuzz: " << what << ": " << s << " s on one input (limit 1 s)\n--- input ---\n" << input << "\n---\n";
    return false;
  }
  return true;
}

}  // namespace garrt::fuzz::detail

int main(int argc, char** argv) {
  long runs = 2000;
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::stol(argv[++i]);
    } else {
      paths.push_back(a);
    }
  }
  const auto corpus = garrt::fuzz::detail::read_corpus(paths);
  if (corpus.empty()) {
    std::cerr << "fuzz: no corpus input\n";
    return 2;
  }
  int bugs = 0;
  for (std::size_t i = 0; i < corpus.size(); ++i) bugs += !garrt::fuzz::detail::run(corpus[i], "corpus input " + std::to_string(i));
  std::mt19937_64 rng(1);
  for (long r = 0; r < runs && bugs < 5; ++r) {
    std::string s = corpus[static_cast<std::size_t>(rng() % corpus.size())];
    const int steps = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < steps; ++k) garrt::fuzz::detail::mutate(s, corpus, rng);
    bugs += !garrt::fuzz::detail::run(s, "mutation " + std::to_string(r));
  }
  std::cout << "fuzz: " << corpus.size() << " corpus inputs and " << runs << " mutations, " << bugs << " bugs\n";
  return bugs == 0 ? 0 : 1;
}
#endif
