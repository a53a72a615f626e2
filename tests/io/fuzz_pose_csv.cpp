/// @file
/// Fuzz target for parse_pose_csv(): any input either parses or throws garrt::ParseError; any other
/// exception, a crash, or a sanitizer report is a bug. Parsed tables are also checked for the
/// documented invariants and for an exact write∘read round trip.
///
/// Built with -DGARRT_LIBFUZZER and -fsanitize=fuzzer (clang) this is a libFuzzer target. Otherwise
/// main() below runs a deterministic mutation loop (fixed seed) over the seed files given on the
/// command line, so that the same check runs under GCC and in ctest:
///   fuzz_pose_csv [--runs N] SEED_FILE...

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "garrt/io/pose_csv.hpp"

namespace {

/// An invariant of a parsed table does not hold: a bug, reported like a crash.
[[noreturn]] void violated(const std::string& what) { throw std::logic_error("fuzz_pose_csv: " + what); }

std::uint64_t bits(double d) {
  std::uint64_t u = 0;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

void check_table(const garrt::io::PoseTable& t) {
  const std::size_t n = t.size();
  if (t.lines.size() != n) violated("lines.size() != size()");
  if (!t.quality.empty() && t.quality.size() != n) violated("quality.size() != size()");
  if (!t.extra_names.empty() && t.extra_values.size() != n) violated("extra_values.size() != size()");
  for (std::size_t r = 0; r < n; ++r) {
    const auto& p = t.poses[r];
    if (!p.position.allFinite() || !p.orientation.allFinite()) violated("non-finite pose");
    if (std::abs(p.orientation.norm() - 1.0) > 1e-14) violated("orientation not unit length");
    if (!t.quality.empty() && !(t.quality[r] >= 0.0 && t.quality[r] <= 1.0)) violated("quality outside [0, 1]");
    if (!t.extra_names.empty() && t.extra_values[r].size() != t.extra_names.size()) violated("ragged extras");
    if (r > 0 && t.lines[r] <= t.lines[r - 1]) violated("line numbers not increasing");
  }
}

void check_round_trip(const garrt::io::PoseTable& t) {
  std::ostringstream os;
  garrt::io::write_pose_csv(os, t);
  const garrt::io::PoseTable back = garrt::io::parse_pose_csv(os.str(), "round-trip");
  if (back.size() != t.size() || back.quality.size() != t.quality.size()) violated("round trip changed the size");
  if (back.extra_names != t.extra_names || back.extra_values != t.extra_values) violated("round trip changed text");
  for (std::size_t r = 0; r < t.size(); ++r) {
    for (int k = 0; k < 3; ++k) {
      if (bits(back.poses[r].position[k]) != bits(t.poses[r].position[k])) violated("round trip changed a position");
    }
    for (int k = 0; k < 4; ++k) {
      if (bits(back.poses[r].orientation[k]) != bits(t.poses[r].orientation[k])) {
        violated("round trip changed an orientation");
      }
    }
    if (!t.quality.empty() && bits(back.quality[r]) != bits(t.quality[r])) violated("round trip changed a quality");
  }
}

/// Runs one input; true when it parsed, false when it was rejected with ParseError.
bool run_one(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  garrt::io::PoseTable table;
  try {
    table = garrt::io::parse_pose_csv(text, "fuzz.csv");
  } catch (const garrt::ParseError& e) {
    if (std::strncmp(e.what(), "fuzz.csv", 8) != 0) violated(std::string("message does not name the file: ") + e.what());
    return false;
  }
  check_table(table);
  check_round_trip(table);
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  run_one(data, size);
  return 0;
}

#ifndef GARRT_LIBFUZZER

#include <algorithm>
#include <fstream>
#include <iostream>
#include <random>
#include <vector>

namespace {

/// Pieces that steer mutations towards the parser's interesting paths.
const std::vector<std::string> kTokens = {
    ",",     "\"",      "\"\"",      "\n",    "\r\n",   "\r",      "#",       " ",   "\t",  "nan", "inf", "-inf",
    "1e400", "-1e400",  "1e-400",    "0",     "1",      "-0",      "0.5",     "1.0005", "+", "-", ".", "e",
    "x",     "qw",      "quality",   "type",  "1.5",    "0x1p3",   "abc",     "\xEF\xBB\xBF", std::string(1, '\0'),
    "\xff",  "9999999999999999999999999999", "x,y,z,qw,qx,qy,qz", "0,0,0,1,0,0,0"};

/// Splits at '\n' keeping the terminators.
std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < s.size()) {
    const std::size_t end = s.find('\n', start);
    const std::size_t stop = end == std::string::npos ? s.size() : end + 1;
    lines.push_back(s.substr(start, stop - start));
    start = stop;
  }
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l;
  return s;
}

/// One random edit of `s`.
void mutate_once(std::string& s, std::mt19937_64& rng, const std::vector<std::string>& pool) {
  auto below = [&rng](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  switch (rng() % 9) {
    case 0:  // flip a bit
      if (!s.empty()) s[below(s.size())] ^= static_cast<char>(1u << (rng() % 8));
      break;
    case 1:  // overwrite a byte
      if (!s.empty()) s[below(s.size())] = static_cast<char>(rng() & 0xFF);
      break;
    case 2:  // insert a random byte
      s.insert(below(s.size() + 1), 1, static_cast<char>(rng() & 0xFF));
      break;
    case 3:  // insert a token
      s.insert(below(s.size() + 1), kTokens[below(kTokens.size())]);
      break;
    case 4: {  // delete a range
      if (s.empty()) break;
      const std::size_t at = below(s.size());
      s.erase(at, 1 + below(std::min<std::size_t>(16, s.size() - at)));
      break;
    }
    case 5: {  // duplicate a line
      std::vector<std::string> lines = split_lines(s);
      if (lines.empty()) break;
      const std::size_t i = below(lines.size());
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(below(lines.size() + 1)), lines[i]);
      s = join(lines);
      break;
    }
    case 6: {  // swap two lines
      std::vector<std::string> lines = split_lines(s);
      if (lines.size() < 2) break;
      std::swap(lines[below(lines.size())], lines[below(lines.size())]);
      s = join(lines);
      break;
    }
    case 7:  // truncate
      s.resize(below(s.size() + 1));
      break;
    default: {  // splice in a piece of another input
      const std::string& other = pool[below(pool.size())];
      if (other.empty()) break;
      const std::size_t from = below(other.size());
      s.insert(below(s.size() + 1), other.substr(from, 1 + below(other.size() - from)));
      break;
    }
  }
}

bool read_file(const char* path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

std::string printable(const std::string& s) {
  std::string out;
  for (const unsigned char c : s) {
    if (c == '\n') {
      out += "\\n\n";
    } else if (c >= 32 && c < 127 && c != '\\') {
      out += static_cast<char>(c);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 20000;
  std::vector<std::string> seeds;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
      runs = std::strtol(argv[++i], nullptr, 10);
      continue;
    }
    std::string contents;
    if (!read_file(argv[i], contents)) {
      std::cerr << "fuzz_pose_csv: cannot read seed file " << argv[i] << "\n";
      return 2;
    }
    seeds.push_back(contents);
  }
  if (seeds.empty()) {
    std::cerr << "usage: fuzz_pose_csv [--runs N] SEED_FILE...\n";
    return 2;
  }

  // Inputs that parse join the pool (bounded), so mutations reach past the first error.
  std::vector<std::string> pool = seeds;
  constexpr std::size_t kMaxPool = 512;
  constexpr std::size_t kMaxInput = 1 << 16;
  std::mt19937_64 rng(0x6A52'5254'0001ULL);  // fixed: the same inputs on every run
  long ran = 0, parsed = 0, rejected = 0;
  std::string input;
  auto run = [&](const std::string& in) {
    try {
      ++ran;
      (run_one(reinterpret_cast<const std::uint8_t*>(in.data()), in.size()) ? parsed : rejected)++;
      return true;
    } catch (const std::exception& e) {
      std::cerr << "fuzz_pose_csv: FAILED on input " << ran << ": " << e.what() << "\n--- input ---\n"
                << printable(in) << "\n-------------\n";
      std::ofstream("fuzz_pose_csv-failure.csv", std::ios::binary) << in;
      return false;
    } catch (...) {
      std::cerr << "fuzz_pose_csv: FAILED on input " << ran << ": unknown exception\n";
      std::ofstream("fuzz_pose_csv-failure.csv", std::ios::binary) << in;
      return false;
    }
  };
  for (const std::string& s : seeds) {
    if (!run(s)) return 1;
  }
  for (long i = 0; i < runs; ++i) {
    input = pool[static_cast<std::size_t>(rng() % pool.size())];
    const int edits = 1 + static_cast<int>(rng() % 8);
    for (int e = 0; e < edits; ++e) mutate_once(input, rng, pool);
    if (input.size() > kMaxInput) input.resize(kMaxInput);
    const long parsed_before = parsed;
    if (!run(input)) return 1;
    if (parsed > parsed_before) {
      if (pool.size() < kMaxPool || seeds.size() >= kMaxPool) {
        pool.push_back(input);
      } else {
        pool[seeds.size() + static_cast<std::size_t>(rng() % (kMaxPool - seeds.size()))] = input;
      }
    }
  }
  std::cout << "fuzz_pose_csv: ran " << ran << " inputs (" << parsed << " parsed, " << rejected
            << " rejected with ParseError)\n";
  return 0;
}

#endif  // GARRT_LIBFUZZER
