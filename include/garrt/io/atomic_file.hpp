#pragma once
/// @file
/// All-or-nothing file output and whole-file input.
///
/// Every output of the tools goes through AtomicFile: the contents are written to a temporary file
/// beside the target and renamed onto it only once everything was written, so a failed or
/// interrupted run leaves either the old file or the complete new one, never a half-written file.
/// The rename is atomic on POSIX file systems. Durability against power loss (fsync) is not
/// attempted.

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <random>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "garrt/error.hpp"

namespace garrt::io {

namespace detail {

/// Message text for an errno value; "unknown error" when errno was not set.
inline std::string errno_message(int error) {
  return error != 0 ? std::string(std::strerror(error)) : std::string("unknown error");
}

/// A 64-bit value that differs between calls, processes and runs, for temporary-file names.
/// This is not a statistical random stream (nothing computed depends on it), which is why it may
/// use std::random_device instead of a caller-supplied URBG.
inline std::uint64_t unique_token() {
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t seed = 0;
  try {
    std::random_device device;
    seed = (static_cast<std::uint64_t>(device()) << 32) ^ static_cast<std::uint64_t>(device());
  } catch (const std::exception&) {
    // No entropy source: the clock and the counter below still make names distinct in practice.
  }
  const auto now = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  std::uint64_t z = seed ^ now ^ (counter.fetch_add(1) * 0x9E3779B97F4A7C15ULL);
  // splitmix64 finaliser: spreads the bits so that consecutive counters give unrelated names.
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// "<target>.tmp-<16 hex digits>", in the directory of `target`.
inline std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::uint64_t token = unique_token();
  std::array<char, 16> digits{};
  for (char& d : digits) {
    d = kHex[token & 0xF];
    token >>= 4;
  }
  std::filesystem::path temp = target;
  temp += ".tmp-";
  temp += std::string(digits.data(), digits.size());
  return temp;
}

}  // namespace detail

/// Output file that appears under its name only when complete.
///
/// Writes go to "<target>.tmp-<random>" in the target's directory; commit() flushes, checks the
/// stream, closes it and renames the temporary onto the target (replacing an existing file).
/// If commit() is not called (an exception, an early return) the destructor removes the temporary
/// and an existing target is left untouched.
class AtomicFile {
 public:
  /// Creates the temporary file beside `target`.
  /// @param target the file to write; its directory must exist.
  /// @throws InvalidArgument if `target` is empty.
  /// @throws IoError "<target>: cannot create temporary file '<temp>': <reason>" (e.g. the
  ///         directory does not exist or is not writable).
  explicit AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    check_arg(!target_.empty(), "garrt::io::AtomicFile", "empty target path");
    // A name collision needs two identical 64-bit tokens; retry a few times anyway rather than
    // truncate someone else's temporary.
    for (int attempt = 0; attempt < 8; ++attempt) {
      temporary_ = detail::temporary_path_for(target_);
      std::error_code ec;
      if (!std::filesystem::exists(temporary_, ec)) break;
    }
    errno = 0;
    stream_.open(temporary_, std::ios::out | std::ios::binary | std::ios::trunc);
    if (!stream_.is_open()) {
      const int error = errno;
      throw IoError(garrt::detail::concat(target_.string(), ": cannot create temporary file '", temporary_.string(),
                                          "': ", detail::errno_message(error)));
    }
  }

  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Removes the temporary file unless commit() succeeded. Never throws.
  ~AtomicFile() {
    if (committed_) return;
    if (stream_.is_open()) stream_.close();
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }

  /// The stream writing the temporary file (binary mode: "\n" is written as is).
  std::ostream& stream() { return stream_; }

  /// Flushes, checks for write errors, closes and renames the temporary onto the target.
  /// On failure the temporary is removed and the target is left as it was.
  /// @throws InvalidArgument if called a second time.
  /// @throws IoError "<target>: ..." naming the reason (write failed, cannot rename).
  void commit() {
    check_arg(!committed_, "garrt::io::AtomicFile::commit", "'", target_.string(), "' was already committed");
    errno = 0;
    stream_.flush();
    if (!stream_) fail("write failed", errno);
    errno = 0;
    stream_.close();
    if (stream_.fail()) fail("write failed on close", errno);
    std::error_code ec;
    std::filesystem::rename(temporary_, target_, ec);
    if (ec) fail(garrt::detail::concat("cannot rename '", temporary_.string(), "' onto it"), ec.value());
    committed_ = true;
  }

  /// The file that commit() creates or replaces.
  const std::filesystem::path& target() const { return target_; }

  /// The temporary file currently being written ("<target>.tmp-<random>").
  const std::filesystem::path& temporary() const { return temporary_; }

 private:
  [[noreturn]] void fail(const std::string& what, int error) {
    if (stream_.is_open()) stream_.close();
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
    throw IoError(garrt::detail::concat(target_.string(), ": ", what, ": ", detail::errno_message(error)));
  }

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

/// Writes `contents` (bytes, unchanged) to `target` through an AtomicFile.
/// @throws IoError as AtomicFile and AtomicFile::commit().
inline void write_file_atomically(const std::filesystem::path& target, std::string_view contents) {
  AtomicFile file(target);
  file.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  file.commit();
}

/// The whole contents of a file, bytes unchanged (no newline translation).
/// @param path file to read.
/// @throws IoError "<path>: cannot open: <reason>" (missing, unreadable, a directory) or
///         "<path>: read error: <reason>".
inline std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  // An ifstream opens a directory without complaint on Linux and then fails to read; say why.
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError(garrt::detail::concat(path.string(), ": cannot open: ", detail::errno_message(EISDIR)));
  }
  errno = 0;
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in.is_open()) {
    const int error = errno;
    throw IoError(garrt::detail::concat(path.string(), ": cannot open: ", detail::errno_message(error)));
  }
  std::string contents;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec) contents.reserve(static_cast<std::size_t>(size));
  // Read in chunks rather than trusting the size: pipes and /proc files report none or a wrong one.
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    contents.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) {
    const int error = errno;
    throw IoError(garrt::detail::concat(path.string(), ": read error: ", detail::errno_message(error)));
  }
  return contents;
}

}  // namespace garrt::io
