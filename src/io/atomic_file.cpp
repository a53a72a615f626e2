#include "garrt/io/atomic_file.hpp"
#include "garrt/io/output_files.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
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

/// True for the errors of a file system or a user namespace that cannot give a file that owner or
/// mode (EPERM: not root; EINVAL: an owner the namespace does not map; ENOTSUP: CIFS, some FUSE).
bool cannot_change_owner_or_mode(int error) {
  return error == EPERM || error == EINVAL || error == ENOTSUP || error == EOPNOTSUPP;
}

/// Gives the new temporary `fd` the mode bits of the regular file `previous` it is to replace, and
/// that file's owner and group where the process may (as root; else the group alone where the
/// process is in it). The temporary was created 0600, so its contents are never readable by
/// others before this; where the file system refuses the change it stays 0600. Returns 0, or the
/// errno of another failure.
int keep_owner_and_mode(const struct stat& previous, int fd) {
  struct stat now {};
  if (::fstat(fd, &now) != 0) return errno;
  if ((now.st_uid != previous.st_uid || now.st_gid != previous.st_gid) &&
      ::fchown(fd, previous.st_uid, previous.st_gid) != 0) {
    if (!cannot_change_owner_or_mode(errno)) return errno;
    if (now.st_gid != previous.st_gid && ::fchown(fd, static_cast<uid_t>(-1), previous.st_gid) != 0 &&
        !cannot_change_owner_or_mode(errno))
      return errno;
  }
  // After the owner: a change of owner clears the set-user-ID and set-group-ID bits.
  if (::fchmod(fd, previous.st_mode & 07777) != 0 && !cannot_change_owner_or_mode(errno)) return errno;
  return 0;
}

/// Creates the temporary (never an existing file): 0600 when it replaces the regular file `file`,
/// then that file's owner and mode (keep_owner_and_mode); else 0666 less the umask, as a new file.
/// Returns 0, or the errno of the failure (EEXIST: the name is taken).
int create_temporary(const std::filesystem::path& file, const std::filesystem::path& temporary) {
  struct stat previous {};
  const bool replacing = ::stat(file.c_str(), &previous) == 0 && S_ISREG(previous.st_mode);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, replacing ? 0600 : 0666);
  if (fd < 0) return errno;
  const int error = replacing ? keep_owner_and_mode(previous, fd) : 0;
  ::close(fd);
  return error;
}

/// "standard output", "standard error", "standard input" or "file descriptor N".
std::string descriptor_name(int fd) {
  switch (fd) {
    case 0: return "standard input";
    case 1: return "standard output";
    case 2: return "standard error";
    default: return "file descriptor " + std::to_string(fd);
  }
}

/// Why descriptor `fd` cannot be written: "standard output is closed", "file descriptor 7 is not
/// open", "... is open for reading only"; empty when it can.
std::string descriptor_problem(int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0) return descriptor_name(fd) + (fd <= 2 ? " is closed" : " is not open");
#ifdef O_PATH
  if ((flags & O_PATH) != 0) return descriptor_name(fd) + " is open for reading only";
#endif
  if ((flags & O_ACCMODE) == O_RDONLY) return descriptor_name(fd) + " is open for reading only";
  return {};
}

/// True when `dir` (canonical) is this process's descriptor directory: /proc/<pid>/fd, or
/// /proc/<tid>/fd or /proc/<pid>/task/<tid>/fd for one of its threads (which share the table).
bool own_descriptor_directory(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (dir.filename() != "fd") return false;
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self", ec);  // /proc/<pid>
  if (ec) return false;
  const fs::path owner = dir.parent_path();
  if (owner == self) return true;
  const std::string tid = owner.filename().string();
  if (tid.empty() || !std::all_of(tid.begin(), tid.end(), [](char c) { return c >= '0' && c <= '9'; })) return false;
  if (owner.parent_path() == self / "task") return true;
  return owner.parent_path() == self.parent_path() && fs::is_directory(self / "task" / tid, ec);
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

/// The buffer of a target written through: 64 KiB, written out with write(2) to a descriptor it
/// owns (a device opened by its name, or a duplicate of a descriptor of the process) when full and
/// when the stream is flushed; the first error is kept (errno) and later writes fail.
class AtomicFile::DirectBuffer : public std::streambuf {
 public:
  explicit DirectBuffer(int fd) : fd_(fd), buffer_(1 << 16) { reset(); }
  ~DirectBuffer() override { close(false); }
  DirectBuffer(const DirectBuffer&) = delete;
  DirectBuffer& operator=(const DirectBuffer&) = delete;

  /// Writes out what is buffered when `write_out` (else drops it) and closes the descriptor;
  /// returns 0 or the errno of the first failure.
  int close(bool write_out) {
    if (fd_ < 0) return error_;
    if (write_out) drain();
    reset();
    if (::close(fd_) != 0 && write_out && error_ == 0 && errno != EINTR) error_ = errno;
    fd_ = -1;
    return error_;
  }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  void reset() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  bool drain() {
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    reset();
    if (error_ != 0 || fd_ < 0) return false;
    if (left == 0) return true;
    // What the program wrote to stdout before this goes out first (`-o /dev/stdout` and messages).
    std::cout.flush();
    std::fflush(stdout);
    while (left > 0) {
      const ssize_t written = ::write(fd_, p, left);
      if (written < 0 && errno == EINTR) continue;
      if (written < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {  // a descriptor left non-blocking
        struct pollfd ready = {fd_, POLLOUT, 0};
        ::poll(&ready, 1, -1);
        continue;
      }
      if (written <= 0) {  // 0 for a non-empty write: nothing will go out
        error_ = written < 0 ? errno : EIO;
        return false;
      }
      p += written;
      left -= static_cast<std::size_t>(written);
    }
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

namespace {
/// Why `target` cannot be a file's name because it is, or ends as, a directory's; empty otherwise.
std::string directory_problem(const std::filesystem::path& target, const std::filesystem::file_status& st) {
  if (std::filesystem::is_directory(st)) return "is a directory, not a file";
  if (target.filename().empty()) return "names a directory (the path ends in '/'), not a file";
  return {};
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  check_arg(!target_.empty(), "garrt::io::AtomicFile", "empty target path");
  // A descriptor of the process (/dev/stdout, /proc/self/fd/N) is written through to it, before
  // anything else: followed, its magic link would name the file the shell opened, which must not
  // be replaced (the shell's descriptor would keep the deleted file) nor opened anew (O_TRUNC).
  if (const int fd = named_descriptor(target_); fd >= 0) {
    file_ = target_;
    open_descriptor(fd);
    return;
  }
  std::error_code ec;
  // The kernel's view first: /dev/stdout on a pipe leads to /proc/self/fd/1, a link to "pipe:[N]",
  // which names no file that follow_links() could find, but is a FIFO to write through.
  const auto through = std::filesystem::status(target_, ec);
  // A directory is refused before a temporary is made (the rename failed after the whole write,
  // "cannot rename '/tmp.tmp-…' onto it: Is a directory", for Python's save("/tmp")).
  if (const std::string problem = directory_problem(target_, through); !problem.empty())
    throw IoError(garrt::detail::concat(target_.string(), ": ", problem));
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
  // Registered with the signal handlers before it is created, so that a signal between the two
  // cannot leave it behind (the handler's unlink of a name not yet made does nothing).
  int error = EEXIST;
  for (int attempt = 0; attempt < 8 && error == EEXIST; ++attempt) {
    temporary_ = temporary_path_for(file);
    signal_slot_ = register_temporary(temporary_);
    error = create_temporary(file, temporary_);
    if (error != 0) unregister_temporary(signal_slot_);
  }
  errno = 0;
  if (error == 0) stream_.open(temporary_, std::ios::out | std::ios::binary | std::ios::trunc);
  if (error == 0 && !stream_.is_open()) {
    error = errno;
    unregister_temporary(signal_slot_);
  }
  if (error != 0) {
    std::error_code ec;
    if (error != EEXIST) std::filesystem::remove(temporary_, ec);
    throw IoError(garrt::detail::concat(target_.string(), ": cannot create temporary file '", temporary_.string(),
                                        "': ", errno_message(error)));
  }
}

void AtomicFile::open_direct() {
  temporary_ = target_;
  int fd = -1;
  do {
    fd = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);  // a device or FIFO: nothing to create or truncate
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    const int error = errno;
    throw IoError(garrt::detail::concat(target_.string(), ": cannot open for writing: ", errno_message(error)));
  }
  direct_buffer_ = std::make_unique<DirectBuffer>(fd);
  direct_stream_.rdbuf(direct_buffer_.get());
  direct_ = true;
}

void AtomicFile::open_descriptor(int fd) {
  temporary_ = target_;
  if (const std::string problem = descriptor_problem(fd); !problem.empty())
    throw IoError(garrt::detail::concat(target_.string(), ": cannot write: ", problem));
  const int copy = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);  // shares the offset and O_APPEND of `fd`
  if (copy < 0) {
    const int error = errno;
    throw IoError(garrt::detail::concat(target_.string(), ": cannot write to ", descriptor_name(fd), ": ",
                                        errno_message(error)));
  }
  direct_buffer_ = std::make_unique<DirectBuffer>(copy);
  direct_stream_.rdbuf(direct_buffer_.get());
  direct_ = true;
  descriptor_ = fd;
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (direct_) {
    direct_buffer_->close(false);  // a failed run: what is still buffered is dropped
    return;
  }
  if (stream_.is_open()) stream_.close();
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
  unregister_temporary(signal_slot_);
}

void AtomicFile::commit() {
  check_arg(!committed_, "garrt::io::AtomicFile::commit", "'", target_.string(), "' was already committed");
  if (direct_) {
    direct_stream_.flush();
    const bool ok = static_cast<bool>(direct_stream_);
    const int error = direct_buffer_->close(true);
    if (!ok || error != 0) fail("write failed", error);
    committed_ = true;
    return;
  }
  errno = 0;
  stream_.flush();
  if (!stream_) fail("write failed", errno != 0 ? errno : probe_write_error(temporary_, true));
  errno = 0;
  stream_.close();
  if (stream_.fail()) fail("write failed on close", errno != 0 ? errno : probe_write_error(temporary_, true));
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
  if (direct_) direct_buffer_->close(false);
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

/// Keeps the previous contents of s.file under s.backup: a hard link (the file stays in place),
/// registered with the signal handler in `backup_slot` before it is made (a SIGTERM between the
/// link and its registration left the link behind), or, where links are not possible, the file
/// itself moved aside (not registered: it is then the only copy).
void OutputTransaction::keep_previous(Staged& s, int& backup_slot) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s.file, ec)) return;
  s.backup = temporary_path_for(s.file);
  s.backup += ".old";
  backup_slot = register_temporary(s.backup);
  if (::link(s.file.c_str(), s.backup.c_str()) == 0) return;
  unregister_temporary(backup_slot);
  backup_slot = -1;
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
      keep_previous(staged_[i], backup_slots[i]);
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

int named_descriptor(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  fs::path p = target;
  for (int depth = 0; depth < 40; ++depth) {
    const std::string name = p.filename().string();
    std::error_code ec;
    if (!name.empty() && name.size() <= 9 &&
        std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      // The entry's directory resolved canonically: /dev/fd, /proc/self/fd, /proc/thread-self/fd
      // all lead to /proc/<pid>/fd or /proc/<pid>/task/<tid>/fd. (The entry itself is not
      // resolved: it is a link to the file the descriptor is open on.)
      const fs::path dir = fs::canonical(p.has_parent_path() ? p.parent_path() : fs::path("."), ec);
      if (!ec && own_descriptor_directory(dir)) return std::stoi(name);
    }
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return -1;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) return -1;
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  return -1;  // a loop of links: AtomicFile names it
}

std::filesystem::path output_identity(const std::filesystem::path& target) {
  if (target.empty()) return target;
  if (const int fd = named_descriptor(target); fd >= 0) {
    // The file the descriptor is open on, as the kernel names it: a path ("/work/log.txt",
    // "/dev/pts/0"), or "pipe:[N]", "socket:[N]" kept under /proc/<pid>/fd.
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::canonical("/proc/self", ec) / "fd";
    const std::filesystem::path entry = self / std::to_string(fd);
    const std::filesystem::path link = std::filesystem::read_symlink(entry, ec);
    if (ec) return entry;  // closed: check_outputs and AtomicFile refuse it
    if (!link.is_absolute()) return self / link;
    const std::filesystem::path key = std::filesystem::weakly_canonical(link, ec);
    return ec ? link : key;
  }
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

namespace {
/// Why the process cannot write `path` (a device, a FIFO) or create and rename files in it (a
/// directory: write and search permission), by the effective IDs; empty when it can.
std::string access_problem(const std::filesystem::path& path, bool directory) {
  const int mode = directory ? (W_OK | X_OK) : W_OK;
  if (::faccessat(AT_FDCWD, path.c_str(), mode, AT_EACCESS) == 0) return {};
  const int error = errno;
  if (error == ENOENT || error == ENOTDIR || error == ELOOP) return {};  // the caller names these
  return errno_message(error);
}
}  // namespace

bool written_through(const std::filesystem::path& target) {
  if (named_descriptor(target) >= 0) return true;
  std::error_code ec;
  const auto st = std::filesystem::status(target, ec);  // links followed, as AtomicFile's first look
  return !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) &&
         !std::filesystem::is_directory(st);
}

std::string output_file_problem(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  if (const int fd = named_descriptor(target); fd >= 0) {
    const std::string problem = descriptor_problem(fd);  // "standard output is closed"
    if (problem.empty()) return {};
    const std::size_t is = problem.rfind(" is ");
    return "names " + problem.substr(0, is) + ", which" + problem.substr(is);
  }
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);  // the kernel's view, as the constructor's first look
  if (fs::is_directory(st)) return "is a directory";
  if (target.filename().empty()) return directory_problem(target, st);
  if (fs::exists(st) && !fs::is_regular_file(st)) {  // a device or FIFO to write through
    const std::string denied = access_problem(target, false);
    return denied.empty() ? std::string() : "cannot be written (" + denied + ")";
  }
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
  // A file is written as a temporary beside it, renamed over the old one: the directory must let
  // this process create and rename entries; the temporary takes an existing file's mode, so a file
  // the process may not write (0444) is refused, as the shell's `>` refuses it.
  if (const std::string denied = access_problem(dir, true); !denied.empty())
    return "is in '" + dir.string() + "', where no file can be created (" + denied + ")";
  if (fs::is_regular_file(fs::status(file, ec))) {
    if (const std::string denied = access_problem(file, false); !denied.empty()) return "cannot be written (" + denied + ")";
  }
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
