#pragma once
/// @file
/// All-or-nothing file output and whole-file input.
///
/// Every output of the tools goes through AtomicFile: the contents are written to a temporary file
/// beside the target and renamed onto it only once everything was written, so a failed or
/// interrupted run leaves either the old file or the complete new one, never a half-written file.
/// The rename is atomic on POSIX file systems. Durability against power loss (fsync) is not
/// attempted.
///
/// - A symbolic link is followed: the file it names is replaced (the temporary goes beside that
///   file), and the link stays a link.
/// - The file that replaces a regular file keeps its permission bits (a 0600 file stays private, a
///   0664 one group-writable) and, where the process may (as root, or as the owner for a group it
///   is in), its owner and group; the temporary gets them before anything is written into it. A
///   new file has the default mode (0666 less the umask).
/// - A target that exists and is not a regular file or a directory — a character device such as
///   the null device or a terminal, a FIFO, a socket — is written straight through: it has no
///   previous contents to keep, and replacing it would destroy it.
/// - A target that names one of the process's open descriptors — /dev/stdout, /dev/stderr,
///   /dev/fd/N, /proc/self/fd/N, /proc/thread-self/fd/N, /proc/<own pid>/fd/N, or a symbolic link
///   leading to one — is written straight through to that descriptor (a duplicate of it: its
///   offset and O_APPEND are respected, nothing is truncated), whatever it is open on: a file the
///   shell opened for `>` or `>>` is written at the descriptor's position, never replaced (which
///   would leave the shell's descriptor on the deleted file and lose its contents). A closed
///   descriptor, or one open for reading only, is an error naming it ("standard output is closed").
/// - Written straight through, the data goes out as a 64 KiB buffer fills and at commit(); what is
///   still buffered when the file is destroyed without commit() (a failed run) is dropped, what
///   went out already cannot be taken back. Before each write C's and C++'s standard output is
///   flushed, so a program's own writes to stdout and the file's data keep their order.
/// - SIGINT, SIGTERM, SIGHUP and SIGPIPE (a reader of stdout or stderr gone, `tool | head`) remove
///   every temporary file still open in the process, then end it
///   as the signal would have (the handlers are installed by the first AtomicFile, for the signals
///   whose disposition is still the default: a program's own handler, Python's for SIGINT say, is
///   left alone, and its exception unwinding removes the temporaries instead).

#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/error.hpp"  // IoError, InvalidArgument thrown here

namespace garrt::io {

/// Output file that appears under its name only when complete.
///
/// Writes go to "<file>.tmp-<random>" in the directory of the file the target names (the target, or
/// what its symbolic links lead to); commit() flushes, checks the stream, closes it and renames the
/// temporary onto that file (replacing an existing one). If commit() is not called (an exception,
/// an early return) the destructor removes the temporary and an existing file is left untouched.
/// A target that is not a regular file, or that names an open descriptor of the process (see the
/// file comment), is written directly.
class AtomicFile {
 public:
  /// Creates the temporary file beside `target`.
  /// @param target the file to write; its directory must exist.
  /// @throws InvalidArgument if `target` is empty.
  /// @throws IoError "<target>: cannot create temporary file '<temp>': <reason>" (e.g. the
  ///         directory does not exist or is not writable), or "<target>: cannot give temporary
  ///         file '<temp>' the mode of the file it replaces: <reason>"), or "<target>: cannot
  ///         write: standard output is closed" (a descriptor that is not open, or not for writing).
  explicit AtomicFile(std::filesystem::path target);

  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Removes the temporary file unless commit() succeeded. Never throws.
  ~AtomicFile();

  /// The stream writing the temporary file (binary mode: "\n" is written as is).
  std::ostream& stream() { return direct_ ? direct_stream_ : static_cast<std::ostream&>(stream_); }

  /// Flushes, checks for write errors, closes and renames the temporary onto the target — or, inside
  /// an OutputTransaction, hands the finished temporary to it for its commit().
  /// On failure the temporary is removed and the target is left as it was.
  /// @throws InvalidArgument if called a second time.
  /// @throws IoError "<target>: ..." naming the reason (write failed, cannot rename).
  void commit();

  /// The file that commit() creates or replaces.
  const std::filesystem::path& target() const { return target_; }

  /// The temporary file currently being written ("<file>.tmp-<random>"); the target itself when
  /// it is written straight through.
  const std::filesystem::path& temporary() const { return temporary_; }

  /// True when the target is not a regular file, or names a descriptor, and is written directly
  /// (no temporary, no rename).
  bool direct() const { return direct_; }

  /// The process's descriptor the target names (1 for /dev/stdout), written through a duplicate of
  /// it; −1 when the target names none.
  int descriptor() const { return descriptor_; }

 private:
  [[noreturn]] void fail(const std::string& what, int error);
  void open_temporary(const std::filesystem::path& file);
  void open_direct();
  void open_descriptor(int fd);
  void close_direct(bool write_out);

  class DirectBuffer;
  std::filesystem::path target_;
  std::filesystem::path file_;       ///< the regular file that commit() replaces (target_, links followed)
  std::filesystem::path temporary_;
  std::ofstream stream_;                  ///< the temporary
  std::unique_ptr<DirectBuffer> direct_buffer_;  ///< a descriptor written through (devices, FIFOs, /dev/stdout)
  std::ostream direct_stream_{nullptr};
  bool committed_ = false;
  bool direct_ = false;
  int descriptor_ = -1;
  int signal_slot_ = -1;  ///< the temporary's entry in the signal handlers' list, or −1
};

/// All the outputs of a run, put in place together: nothing is replaced unless everything is.
///
/// While an OutputTransaction is open on a thread, AtomicFile::commit() on that thread only finishes
/// its temporary (flushed, checked, closed) and hands it to the transaction; commit() below then
/// renames every temporary onto its file. When one rename fails, the files already replaced get
/// their previous contents back (kept as hard links, or moved aside where links are not possible)
/// and IoError is thrown. Destroyed without commit() — the run failed — it removes the temporaries
/// and every target stays as it was. Two outputs naming the same file are refused when the second
/// is handed over. Targets written straight through (devices, FIFOs) are not part of it.
/// garrt::tools::run() opens one around every tool's work, so every tool commits all its outputs
/// or none. Transactions nest: the innermost open one on the thread receives the files.
class OutputTransaction {
 public:
  OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  /// Removes the temporaries unless commit() succeeded. Never throws.
  ~OutputTransaction();

  /// Puts every staged file in place, or none (see the class comment).
  /// @throws IoError naming the file that could not be put in place; InvalidArgument if called twice.
  void commit();

  /// Files handed over so far.
  std::size_t size() const { return staged_.size(); }

 private:
  friend class AtomicFile;
  struct Staged {
    std::filesystem::path target, file, temporary, backup;
    int signal_slot = -1;
    bool moved_aside = false;  ///< the previous file was renamed to `backup` (no hard link possible)
  };
  /// Takes over a finished temporary. @throws InvalidArgument when `file` is staged already.
  void stage(Staged s);
  void keep_previous(Staged& s, int& backup_slot);
  void roll_back(std::size_t done);

  std::vector<Staged> staged_;
  OutputTransaction* outer_;
  bool committed_ = false;
};

/// Writes `contents` (bytes, unchanged) to `target` through an AtomicFile.
/// @throws IoError as AtomicFile and AtomicFile::commit().
void write_file_atomically(const std::filesystem::path& target, std::string_view contents);

/// The whole contents of a file, bytes unchanged (no newline translation).
/// @param path file to read.
/// @throws IoError "<path>: cannot open: <reason>" (missing, unreadable, a directory) or
///         "<path>: read error: <reason>".
std::string read_text_file(const std::filesystem::path& path);

}  // namespace garrt::io
