#include "garrt/io/atomic_file.hpp"
#include "garrt/io/output_files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
#include <mutex>
#include <random>
#include <system_error>
#include <utility>

namespace garrt::io {

namespace {

/// Message text for an errno value (errno 0: no reason known).
std::string errno_message(int error) {
  return error != 0 ? std::string(std::strerror(error)) : std::string("the system gave no reason");
}

/// The error a buffered stream lost: std::ofstream sets its failbit when a buffered write fails
/// (ENOSPC on a full disk) and errno is gone by the time the stream is flushed. One byte written to
/// the file again gives the reason. Only temporaries and character devices are probed (a FIFO's
/// reader must not see a stray byte).
int probe_write_error(const std::filesystem::path& path, bool temporary) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno;
  if (!temporary && !S_ISCHR(st.st_mode)) return 0;
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) return errno;
  const char byte = 0;
  const int error = ::write(fd, &byte, 1) == 1 ? 0 : errno;
  ::close(fd);
  return error;
}

/// A 64-bit value that differs between calls, processes and runs, for temporary-file names.
/// This is not a statistical random stream (nothing computed depends on it), which is why it may
/// use std::random_device instead of a caller-supplied URBG.
std::uint64_t unique_token() {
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
std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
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

// ---- the temporaries the signal handlers remove ----
// A fixed table (no allocation, no locks: the handler may interrupt any code). A slot's state is
// 0 free, 1 being filled, 2 holding the path of a live temporary.

constexpr int kSignalSlots = 256;
constexpr std::size_t kSlotPathSize = 4096;

struct SignalSlot {
  std::atomic<int> state{0};
  char path[kSlotPathSize];
};
SignalSlot g_slots[kSignalSlots];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (auto& slot : g_slots)
    if (slot.state.load() == 2) ::unlink(slot.path);  // async-signal-safe
  ::signal(sig, SIG_DFL);
  ::raise(sig);  // delivered with the default action when the handler returns
}

/// Installs the handler for SIGINT, SIGTERM, SIGHUP and SIGPIPE where their disposition is the default.
void install_signal_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0 || (old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
      struct sigaction sa {};
      sa.sa_handler = remove_temporaries_and_reraise;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

/// Lists a temporary for the signal handlers; returns its slot, or −1 when none is free (the
/// temporary is then removed only by the destructor).
int register_temporary(const std::filesystem::path& path) {
  install_signal_handlers();
  const std::string& text = path.native();
  if (text.size() >= kSlotPathSize) return -1;
  for (int i = 0; i < kSignalSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_slots[i].path, text.c_str(), text.size() + 1);
      g_slots[i].state.store(2);
      return i;
    }
  }
  return -1;
}

void unregister_temporary(int& slot) {
  if (slot >= 0) g_slots[slot].state.store(0);
  slot = -1;
}

/// The file a path names once its symbolic links are followed (a dangling link gives the path it
/// points to, which commit() then creates).
std::filesystem::path follow_links(const std::filesystem::path& target) {
  std::filesystem::path p = target;
  for (int depth = 0; depth < 40; ++depth) {
    std::error_code ec;
    if (!std::filesystem::is_symlink(std::filesystem::symlink_status(p, ec))) return p;
    const std::filesystem::path next = std::filesystem::read_symlink(p, ec);
    if (ec) return p;
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  throw IoError(garrt::detail::concat(target.string(), ": cannot write: ", errno_message(ELOOP)));
}

/// Gives a new temporary the mode bits of the regular file `file` it is to replace, and that file's
/// owner and group where the process may (as root, or as the owner for a group it is in: EPERM is
/// ignored). Done before anything is written into it, so the contents of a 0600 file are never
/// readable by others. Nothing to replace: the temporary keeps the default mode (0666 less the
/// umask). Returns 0, or the errno of the failure.
int keep_owner_and_mode(const std::filesystem::path& file, const std::filesystem::path& temporary) {
  struct stat previous {};
  if (::stat(file.c_str(), &previous) != 0 || !S_ISREG(previous.st_mode)) return 0;
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return errno;
  int error = 0;
  if (::fchown(fd, previous.st_uid, previous.st_gid) != 0 && errno != EPERM) error = errno;
  // After the owner: a change of owner clears the set-user-ID and set-group-ID bits.
  if (error == 0 && ::fchmod(fd, previous.st_mode & 07777) != 0) error = errno;
  ::close(fd);
  return error;
}

/// The innermost open OutputTransaction of this thread.
thread_local OutputTransaction* g_transaction = nullptr;

/// Files remove_on_commit() handed to an open transaction of this thread; its commit() stages them
/// as removals (a Staged entry without a temporary).
struct PendingRemoval {
  const OutputTransaction* transaction;
  std::filesystem::path target, file;
};
thread_local std::vector<PendingRemoval> g_removals;

/// Drops the removals handed to `t` (its commit() took them, or it is destroyed).
void forget_removals(const OutputTransaction* t) {
  g_removals.erase(std::remove_if(g_removals.begin(), g_removals.end(),
                                  [t](const PendingRemoval& r) { return r.transaction == t; }),
                   g_removals.end());
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  check_arg(!target_.empty(), "garrt::io::AtomicFile", "empty target path");
  std::error_code ec;
  // The kernel's view first: /dev/stdout on a pipe leads to /proc/self/fd/1, a link to "pipe:[N]",
  // which names no file that follow_links() could find, but is a FIFO to write through.
  const auto through = std::filesystem::status(target_, ec);
  if (!ec && std::filesystem::exists(through) && !std::filesystem::is_regular_file(through) &&
      !std::filesystem::is_directory(through)) {
    file_ = target_;
    open_direct();
    return;
  }
  file_ = follow_links(target_);
  const auto st = std::filesystem::status(file_, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) &&
      !std::filesystem::is_directory(st)) {
    open_direct();
  } else {
    open_temporary(file_);
  }
}

void AtomicFile::open_temporary(const std::filesystem::path& file) {
  // A name collision needs two identical 64-bit tokens; retry a few times anyway rather than
  // truncate someone else's temporary.
  for (int attempt = 0; attempt < 8; ++attempt) {
    temporary_ = temporary_path_for(file);
    std::error_code ec;
    if (!std::filesystem::exists(temporary_, ec)) break;
  }
  signal_slot_ = register_temporary(temporary_);
  errno = 0;
  stream_.open(temporary_, std::ios::out | std::ios::binary | std::ios::trunc);
  if (!stream_.is_open()) {
    const int error = errno;
    unregister_temporary(signal_slot_);
    throw IoError(garrt::detail::concat(target_.string(), ": cannot create temporary file '", temporary_.string(),
                                        "': ", errno_message(error)));
  }
  if (const int error = keep_owner_and_mode(file, temporary_); error != 0) {
    fail(garrt::detail::concat("cannot give temporary file '", temporary_.string(), "' the mode of the file it replaces"),
         error);
  }
}

void AtomicFile::open_direct() {
  direct_ = true;
  temporary_ = target_;
  errno = 0;
  stream_.open(target_, std::ios::out | std::ios::binary);
  if (!stream_.is_open()) {
    const int error = errno;
    throw IoError(garrt::detail::concat(target_.string(), ": cannot open for writing: ", errno_message(error)));
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (stream_.is_open()) stream_.close();
  if (direct_) return;
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
  unregister_temporary(signal_slot_);
}

void AtomicFile::commit() {
  check_arg(!committed_, "garrt::io::AtomicFile::commit", "'", target_.string(), "' was already committed");
  errno = 0;
  stream_.flush();
  if (!stream_) fail("write failed", errno != 0 ? errno : probe_write_error(temporary_, !direct_));
  errno = 0;
  stream_.close();
  if (stream_.fail()) fail("write failed on close", errno != 0 ? errno : probe_write_error(temporary_, !direct_));
  if (!direct_ && g_transaction != nullptr) {
    g_transaction->stage({target_, output_identity(file_), temporary_, {}, signal_slot_, false});
    signal_slot_ = -1;  // the transaction owns the temporary now
    committed_ = true;
    return;
  }
  if (!direct_) {
    std::error_code ec;
    std::filesystem::rename(temporary_, file_, ec);
    if (ec) fail(garrt::detail::concat("cannot rename '", temporary_.string(), "' onto it"), ec.value());
    unregister_temporary(signal_slot_);  // after the rename: a signal before it still removes the temporary
  }
  committed_ = true;
}

void AtomicFile::fail(const std::string& what, int error) {
  if (stream_.is_open()) stream_.close();
  if (!direct_) {
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
    unregister_temporary(signal_slot_);
  }
  throw IoError(garrt::detail::concat(target_.string(), ": ", what, ": ", errno_message(error)));
}

// ---- OutputTransaction ----

OutputTransaction::OutputTransaction() : outer_(g_transaction) { g_transaction = this; }

OutputTransaction::~OutputTransaction() {
  g_transaction = outer_;
  forget_removals(this);
  if (committed_) return;
  for (auto& s : staged_) {
    std::error_code ec;
    std::filesystem::remove(s.temporary, ec);
    unregister_temporary(s.signal_slot);
  }
}

void OutputTransaction::stage(Staged s) {
  for (const auto& other : staged_) {
    if (other.file == s.file) {
      std::error_code ec;
      if (!s.temporary.empty()) std::filesystem::remove(s.temporary, ec);
      unregister_temporary(s.signal_slot);
      throw InvalidArgument(garrt::detail::concat(s.target.string(), ": two outputs of this run name the same file",
                                                  other.target != s.target ? " ('" + other.target.string() + "')" : std::string(),
                                                  "; give each output its own file"));
    }
  }
  staged_.push_back(std::move(s));
}

/// Keeps the previous contents of s.file under s.backup: a hard link (the file stays in place) or,
/// where links are not possible, the file itself moved aside.
void OutputTransaction::keep_previous(Staged& s) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s.file, ec)) return;
  s.backup = temporary_path_for(s.file);
  s.backup += ".old";
  if (::link(s.file.c_str(), s.backup.c_str()) == 0) return;
  std::filesystem::rename(s.file, s.backup, ec);
  if (ec) {
    s.backup.clear();
    throw IoError(garrt::detail::concat(s.target.string(), ": cannot keep the previous file: ", ec.message()));
  }
  s.moved_aside = true;
}

/// Undoes the first `done` renames and puts every moved-aside previous file back.
void OutputTransaction::roll_back(std::size_t done) {
  for (std::size_t i = 0; i < staged_.size(); ++i) {
    Staged& s = staged_[i];
    std::error_code ec;
    if (i < done || s.moved_aside) {
      if (!s.backup.empty()) {
        std::filesystem::rename(s.backup, s.file, ec);
      } else if (i < done && !s.temporary.empty()) {  // a new file (not a removal): nothing to restore
        std::filesystem::remove(s.file, ec);
      }
    }
    if (i >= done) {
      if (!s.temporary.empty()) std::filesystem::remove(s.temporary, ec);
      if (!s.moved_aside && !s.backup.empty()) std::filesystem::remove(s.backup, ec);  // an unused link
    }
  }
}

void OutputTransaction::commit() {
  check_arg(!committed_, "garrt::io::OutputTransaction::commit", "already committed");
  // Removals join as entries without a temporary (refused, as a file, when an output names it too).
  for (const PendingRemoval& r : g_removals)
    if (r.transaction == this) stage({r.target, r.file, {}, {}, -1, false});
  forget_removals(this);
  std::size_t done = 0;
  // Hard-link backups are registered with the signal handler like temporaries (removing one never
  // loses data: the previous file is in place or replaced by the complete new one); a previous
  // file moved aside is not (it is then the only copy).
  std::vector<int> backup_slots(staged_.size(), -1);
  auto release_backups = [&] {
    for (int& slot : backup_slots) unregister_temporary(slot);
  };
  try {
    for (std::size_t i = 0; i < staged_.size(); ++i) {
      keep_previous(staged_[i]);
      if (!staged_[i].backup.empty() && !staged_[i].moved_aside) backup_slots[i] = register_temporary(staged_[i].backup);
    }
    for (; done < staged_.size(); ++done) {
      std::error_code ec;
      if (staged_[done].temporary.empty()) {  // a removal (remove_on_commit)
        // The previous file is kept as a hard link (removed below) or was moved aside already.
        if (!staged_[done].backup.empty() && !staged_[done].moved_aside) std::filesystem::remove(staged_[done].file, ec);
        if (ec)
          throw IoError(garrt::detail::concat(staged_[done].target.string(), ": cannot remove: ", ec.message()));
        continue;
      }
      std::filesystem::rename(staged_[done].temporary, staged_[done].file, ec);
      if (ec)
        throw IoError(garrt::detail::concat(staged_[done].target.string(), ": cannot rename '",
                                            staged_[done].temporary.string(), "' onto it: ", ec.message()));
    }
  } catch (...) {
    roll_back(done);
    release_backups();
    for (auto& s : staged_) unregister_temporary(s.signal_slot);
    committed_ = true;  // nothing left to remove
    throw;
  }
  for (auto& s : staged_) {
    std::error_code ec;
    if (!s.backup.empty()) std::filesystem::remove(s.backup, ec);
    unregister_temporary(s.signal_slot);
  }
  release_backups();
  committed_ = true;
}

std::filesystem::path output_identity(const std::filesystem::path& target) {
  if (target.empty()) return target;
  std::filesystem::path file = target;
  try {
    file = follow_links(target);
  } catch (const IoError&) {
    // A loop of links: AtomicFile refuses it when the file is opened; compare the path as given.
  }
  std::error_code ec;
  std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  if (ec) absolute = file;
  std::filesystem::path key = std::filesystem::weakly_canonical(absolute, ec);
  if (ec) key = absolute.lexically_normal();
  return key;
}

std::string output_file_problem(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);  // the kernel's view, as the constructor's first look
  if (fs::is_directory(st)) return "is a directory";
  if (fs::exists(st)) return {};  // a file to replace or a device to write through
  fs::path file = target;
  try {
    file = follow_links(target);
  } catch (const IoError&) {
    return {};  // a loop of links: AtomicFile names it
  }
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const fs::file_status dir_status = fs::status(dir, ec);
  if (dir_status.type() == fs::file_type::not_found) return "is in a directory that does not exist ('" + dir.string() + "')";
  if (fs::exists(dir_status) && !fs::is_directory(dir_status)) return "is in '" + dir.string() + "', which is not a directory";
  return {};
}

void remove_on_commit(const std::filesystem::path& target) {
  check_arg(!target.empty(), "garrt::io::remove_on_commit", "empty target path");
  // A symbolic link is removed itself, never the file it points to (which may lie anywhere).
  std::error_code ec;
  if (g_transaction == nullptr) {
    const auto st = std::filesystem::symlink_status(target, ec);
    if (!std::filesystem::is_symlink(st) && !std::filesystem::is_regular_file(st)) return;
    std::filesystem::remove(target, ec);
    if (ec) throw IoError(garrt::detail::concat(target.string(), ": cannot remove: ", ec.message()));
    return;
  }
  std::filesystem::path absolute = std::filesystem::absolute(target, ec);
  if (ec) absolute = target;
  const std::filesystem::path link = output_identity(absolute.parent_path()) / absolute.filename();
  g_removals.push_back({g_transaction, target, link});
}

void write_file_atomically(const std::filesystem::path& target, std::string_view contents) {
  AtomicFile file(target);
  file.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  file.commit();
}

std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  // An ifstream opens a directory without complaint on Linux and then fails to read; say why.
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError(garrt::detail::concat(path.string(), ": cannot open: ", errno_message(EISDIR)));
  }
  errno = 0;
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in.is_open()) {
    const int error = errno;
    throw IoError(garrt::detail::concat(path.string(), ": cannot open: ", errno_message(error)));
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
    throw IoError(garrt::detail::concat(path.string(), ": read error: ", errno_message(error)));
  }
  return contents;
}

}  // namespace garrt::io
