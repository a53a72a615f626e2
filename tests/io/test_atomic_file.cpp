#include "garrt/io/atomic_file.hpp"
#include "garrt/io/output_files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <thread>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using garrt::io::AtomicFile;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

/// A fresh directory under the system temporary directory, unique per test, removed afterwards.
class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device device;
    dir_ = fs::temp_directory_path() /
           (std::string("garrt-io-") + info->test_suite_name() + "-" + info->name() + "-" + std::to_string(device()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Names of the entries of dir_.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    return names;
  }

  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  static void put(const fs::path& p, const std::string& contents) {
    std::ofstream out(p, std::ios::binary);
    out << contents;
  }

  fs::path dir_;
};

TEST_F(AtomicFileTest, TargetNotCreatedUntilCommit) {
  const fs::path target = dir_ / "out.txt";
  AtomicFile file(target);
  EXPECT_EQ(file.target(), target);
  file.stream() << "hello\n";
  file.stream().flush();
  EXPECT_FALSE(fs::exists(target));
  // The data is in the temporary, beside the target.
  const std::vector<std::string> before = entries();
  ASSERT_EQ(before.size(), 1u);
  EXPECT_THAT(before[0], StartsWith("out.txt.tmp-"));
  EXPECT_EQ(file.temporary().parent_path(), dir_);
  EXPECT_EQ(file.temporary().filename().string(), before[0]);
  file.commit();
  ASSERT_TRUE(fs::exists(target));
  EXPECT_EQ(slurp(target), "hello\n");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, TemporaryNameHasSixteenHexDigits) {
  AtomicFile file(dir_ / "a.csv");
  const std::string name = file.temporary().filename().string();
  ASSERT_EQ(name.size(), std::string("a.csv.tmp-").size() + 16);
  EXPECT_EQ(name.find_first_not_of("0123456789abcdef", std::string("a.csv.tmp-").size()), std::string::npos);
}

TEST_F(AtomicFileTest, TemporaryNamesDiffer) {
  std::set<fs::path> names;
  std::vector<std::unique_ptr<AtomicFile>> files;
  for (int i = 0; i < 50; ++i) {
    files.push_back(std::make_unique<AtomicFile>(dir_ / "same.txt"));
    names.insert(files.back()->temporary());
  }
  EXPECT_EQ(names.size(), 50u);
}

TEST_F(AtomicFileTest, TemporaryRemovedOnDestructionWithoutCommit) {
  const fs::path target = dir_ / "out.txt";
  {
    AtomicFile file(target);
    file.stream() << "partial";
    file.stream().flush();
    EXPECT_EQ(entries().size(), 1u);
  }
  EXPECT_TRUE(entries().empty());
  EXPECT_FALSE(fs::exists(target));
}

TEST_F(AtomicFileTest, ExistingTargetUntouchedWhenAbandoned) {
  const fs::path target = dir_ / "density.json";
  put(target, "old contents");
  try {
    AtomicFile file(target);
    file.stream() << "new contents, half written";
    throw std::runtime_error("interrupted");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(slurp(target), "old contents");
  EXPECT_EQ(entries(), std::vector<std::string>{"density.json"});
}

TEST_F(AtomicFileTest, ExistingTargetReplacedOnCommit) {
  const fs::path target = dir_ / "density.json";
  put(target, "old contents that are longer than the new ones");
  AtomicFile file(target);
  file.stream() << "new";
  EXPECT_EQ(slurp(target), "old contents that are longer than the new ones");
  file.commit();
  EXPECT_EQ(slurp(target), "new");
  EXPECT_EQ(entries(), std::vector<std::string>{"density.json"});
}

TEST_F(AtomicFileTest, ErrorWhenDirectoryDoesNotExist) {
  const fs::path target = dir_ / "no-such-dir" / "out.csv";
  try {
    AtomicFile file(target);
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_THAT(e.what(), StartsWith(target.string() + ": cannot create temporary file '"));
    EXPECT_THAT(e.what(), HasSubstr(std::strerror(ENOENT)));
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFileTest, EmptyTargetIsInvalid) {
  EXPECT_THROW({ AtomicFile file{fs::path{}}; }, garrt::InvalidArgument);
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFileTest, CommitReportsStreamFailureAndLeavesNothing) {
  const fs::path target = dir_ / "out.txt";
  put(target, "old");
  AtomicFile file(target);
  file.stream() << "data";
  file.stream().setstate(std::ios::badbit);  // what a full disk does to the stream
  try {
    file.commit();
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_THAT(e.what(), StartsWith(target.string() + ": write failed"));
  }
  EXPECT_EQ(slurp(target), "old");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, CommitReportsRenameFailure) {
  // A non-empty directory put in the way during the work: rename(2) cannot replace it.
  const fs::path target = dir_ / "taken";
  AtomicFile file(target);
  fs::create_directory(target);
  put(target / "inside", "x");
  file.stream() << "data";
  try {
    file.commit();
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_THAT(e.what(), StartsWith(target.string() + ": cannot rename '" + file.temporary().string() + "' onto it: "));
  }
  EXPECT_EQ(entries(), std::vector<std::string>{"taken"});
  EXPECT_TRUE(fs::is_directory(target));
}

TEST_F(AtomicFileTest, ADirectoryIsRefusedBeforeTheWork) {
  // Python's save("/tmp") wrote the whole file, then failed "cannot rename '/tmp.tmp-…' onto it:
  // Is a directory"; a path ending in '/' failed the same way with "Not a directory".
  const fs::path taken = dir_ / "taken";
  fs::create_directory(taken);
  for (const auto& [target, why] : {std::pair{taken, std::string("is a directory, not a file")},
                                    std::pair{fs::path(taken.string() + "/"), std::string("is a directory, not a file")},
                                    std::pair{fs::path((dir_ / "new").string() + "/"),
                                              std::string("names a directory (the path ends in '/'), not a file")}}) {
    try {
      AtomicFile file(target);
      FAIL() << "expected IoError for " << target;
    } catch (const garrt::IoError& e) {
      EXPECT_EQ(std::string(e.what()), target.string() + ": " + why);
    }
    EXPECT_EQ(garrt::io::output_file_problem(target), why.substr(0, why.find(", not")) == "is a directory"
                                                          ? std::string("is a directory") : why);
  }
  EXPECT_EQ(entries(), std::vector<std::string>{"taken"});
}

TEST_F(AtomicFileTest, CommitTwiceIsMisuse) {
  AtomicFile file(dir_ / "out.txt");
  file.commit();
  EXPECT_THROW(file.commit(), garrt::InvalidArgument);
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, WriteFileAtomicallyKeepsBytes) {
  const std::string contents("a\r\nb\0c\n\xff", 9);
  const fs::path target = dir_ / "bytes.bin";
  garrt::io::write_file_atomically(target, contents);
  EXPECT_EQ(slurp(target), contents);
  EXPECT_EQ(garrt::io::read_text_file(target), contents);
  EXPECT_EQ(entries(), std::vector<std::string>{"bytes.bin"});
}

TEST_F(AtomicFileTest, WriteFileAtomicallyMissingDirectory) {
  EXPECT_THROW(garrt::io::write_file_atomically(dir_ / "missing" / "f.txt", "x"), garrt::IoError);
}

TEST_F(AtomicFileTest, ReadLargeFile) {
  std::string contents;
  for (int i = 0; i < 200000; ++i) contents += std::to_string(i) + "\n";  // > several read chunks
  put(dir_ / "big.txt", contents);
  EXPECT_EQ(garrt::io::read_text_file(dir_ / "big.txt"), contents);
}

TEST_F(AtomicFileTest, ReadEmptyFile) {
  put(dir_ / "empty.txt", "");
  EXPECT_EQ(garrt::io::read_text_file(dir_ / "empty.txt"), "");
}

TEST_F(AtomicFileTest, ReadMissingFileNamesPathAndReason) {
  const fs::path path = dir_ / "missing.csv";
  try {
    garrt::io::read_text_file(path);
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": cannot open: " + std::strerror(ENOENT));
  }
}

TEST_F(AtomicFileTest, ReadDirectoryIsAnError) {
  try {
    garrt::io::read_text_file(dir_);
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_EQ(std::string(e.what()), dir_.string() + ": cannot open: " + std::strerror(EISDIR));
  }
}

}  // namespace

// ---- symbolic links, non-regular files, signals (issue 15) ----

namespace {

TEST_F(AtomicFileTest, SymlinkIsFollowedAndStaysALink) {
  const fs::path real = dir_ / "real.txt", link = dir_ / "link.txt";
  put(real, "old");
  fs::create_symlink("real.txt", link);  // relative, as `ln -s` makes them
  garrt::io::write_file_atomically(link, "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(slurp(real), "new");
  // A link to a link into another directory, and a dangling one: the file they name is written.
  fs::create_directory(dir_ / "sub");
  fs::create_symlink(dir_ / "sub" / "made.txt", dir_ / "dangling");
  fs::create_symlink("dangling", dir_ / "chain");
  garrt::io::write_file_atomically(dir_ / "chain", "made");
  EXPECT_EQ(slurp(dir_ / "sub" / "made.txt"), "made");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir_ / "chain")));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir_ / "dangling")));
}

TEST_F(AtomicFileTest, SymlinkLoopIsAnError) {
  fs::create_symlink("b", dir_ / "a");
  fs::create_symlink("a", dir_ / "b");
  try {
    garrt::io::write_file_atomically(dir_ / "a", "x");
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("symbolic links"));
  }
}

TEST_F(AtomicFileTest, FifoIsWrittenThroughNotReplaced) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  {
    AtomicFile file(fifo);  // opening blocks until the reader has opened its end
    EXPECT_TRUE(file.direct());
    file.stream() << "through the pipe";
    file.commit();
  }
  reader.join();
  EXPECT_EQ(received, "through the pipe");
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
  EXPECT_EQ(entries(), std::vector<std::string>{"pipe"});
}

// A failed run (no commit()) wrote what was still buffered into the FIFO when the stream was
// closed: the reader got a truncated output. It is dropped, as for a descriptor.
TEST_F(AtomicFileTest, AFifoGetsNothingBufferedWhenTheRunFails) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::string received = "not read";
  std::thread reader([&] { received = slurp(fifo); });
  {
    AtomicFile file(fifo);
    file.stream() << "half of a run";
  }
  reader.join();
  EXPECT_EQ(received, "");
}

// `-o /dev/stdout | cat`: /dev/stdout leads to /proc/self/fd/1, a link to "pipe:[N]" that names no
// file; it was followed there and the temporary "pipe:[N].tmp-..." could not be created.
TEST_F(AtomicFileTest, AnAnonymousPipeReachedThroughProcFdIsWrittenThrough) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0) << std::strerror(errno);
  const fs::path through = "/proc/self/fd/" + std::to_string(fds[1]);
  {
    AtomicFile file(through);
    EXPECT_TRUE(file.direct());
    file.stream() << "down the pipe";
    file.commit();
  }
  ::close(fds[1]);
  std::string received;
  char buffer[64];
  for (ssize_t got; (got = ::read(fds[0], buffer, sizeof buffer)) > 0;) received.append(buffer, static_cast<std::size_t>(got));
  ::close(fds[0]);
  EXPECT_EQ(received, "down the pipe");
}

/// The whole contents of the file `fd` is open on, read from its start through a descriptor of its own.
std::string contents_of_descriptor(int fd) {
  const int reader = ::open(("/proc/self/fd/" + std::to_string(fd)).c_str(), O_RDONLY | O_CLOEXEC);
  if (reader < 0) return "<cannot open: " + std::string(std::strerror(errno)) + ">";
  std::string text;
  char buffer[256];
  for (ssize_t got; (got = ::read(reader, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(got));
  ::close(reader);
  return text;
}

// `tool -o /dev/stdout >> log.txt`: /dev/stdout leads to /proc/self/fd/1, a link to log.txt; the file
// was followed there and replaced — its previous contents lost, the shell's descriptor left on the
// deleted file. A descriptor of the process is written through to it, at its offset.
TEST_F(AtomicFileTest, AFileOpenForAppendingThroughProcFdKeepsItsContents) {
  const fs::path log = dir_ / "log.txt";
  put(log, "keep\n");
  const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  struct stat before {};
  ASSERT_EQ(::stat(log.c_str(), &before), 0);
  for (const std::string& through : {"/proc/self/fd/" + std::to_string(fd), "/dev/fd/" + std::to_string(fd),
                                     "/proc/thread-self/fd/" + std::to_string(fd),
                                     "/proc/" + std::to_string(::getpid()) + "/fd/" + std::to_string(fd)}) {
    AtomicFile file(through);
    EXPECT_TRUE(file.direct()) << through;
    EXPECT_EQ(file.descriptor(), fd) << through;
    file.stream() << "line\n";
    file.commit();
  }
  // A symbolic link of our own to one of them is followed to the descriptor too.
  fs::create_symlink("/dev/fd/" + std::to_string(fd), dir_ / "out");
  garrt::io::write_file_atomically(dir_ / "out", "linked\n");
  EXPECT_EQ(contents_of_descriptor(fd), "keep\nline\nline\nline\nline\nlinked\n");
  EXPECT_EQ(slurp(log), "keep\nline\nline\nline\nline\nlinked\n");
  struct stat st {};
  ASSERT_EQ(::stat(log.c_str(), &st), 0);
  EXPECT_EQ(st.st_ino, before.st_ino) << "the file was replaced";
  EXPECT_EQ(entries().size(), 2u);  // log.txt and the link: no temporary
  ::close(fd);
}

// `{ echo header; tool -o /dev/stdout; } > out.txt`: the data goes at the descriptor's offset, after
// what was written through it before; nothing is truncated.
TEST_F(AtomicFileTest, ADescriptorIsWrittenAtItsOffsetAndNothingWhenTheRunFails) {
  const fs::path out = dir_ / "out.txt";
  const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  ASSERT_EQ(::write(fd, "# header\n", 9), 9);
  const std::string through = "/proc/self/fd/" + std::to_string(fd);
  {
    AtomicFile file(through);
    file.stream() << "data\n";
    file.commit();
  }
  {
    AtomicFile failed(through);  // destroyed without commit(): what is buffered is dropped
    failed.stream() << "half of a run\n";
  }
  ASSERT_EQ(::write(fd, "# footer\n", 9), 9);
  EXPECT_EQ(slurp(out), "# header\ndata\n# footer\n");
  ::close(fd);
}

// `tool -o /dev/stdout >&-`: the temporary "/proc/self/fd/1.tmp-..." could not be created. A closed
// descriptor, or one open for reading only, is named.
TEST_F(AtomicFileTest, AClosedDescriptorIsNamed) {
  const int fd = ::dup(STDERR_FILENO);
  ASSERT_GE(fd, 0);
  ::close(fd);
  const std::string through = "/proc/self/fd/" + std::to_string(fd);
  try {
    AtomicFile file(through);
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_EQ(std::string(e.what()), through + ": cannot write: file descriptor " + std::to_string(fd) + " is not open");
  }
  EXPECT_EQ(garrt::io::output_file_problem(through), "names file descriptor " + std::to_string(fd) + ", which is not open");
  EXPECT_EQ(garrt::io::output_file_problem("/dev/fd/" + std::to_string(fd)),
            "names file descriptor " + std::to_string(fd) + ", which is not open");
  const fs::path input = dir_ / "in.txt";
  put(input, "input");
  const int reader = ::open(input.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(reader, 0);
  EXPECT_THROW(AtomicFile("/dev/fd/" + std::to_string(reader)), garrt::IoError);
  EXPECT_EQ(garrt::io::output_file_problem("/dev/fd/" + std::to_string(reader)),
            "names file descriptor " + std::to_string(reader) + ", which is open for reading only");
  ::close(reader);
  EXPECT_EQ(slurp(input), "input");
  EXPECT_EQ(entries(), std::vector<std::string>{"in.txt"});
}

/// output_file_problem as a process of user `nobody` sees it when the test runs as root (whose
/// permissions nothing denies), as the test's own user otherwise; "|"-joined, one per path.
std::string problems_without_privileges(const std::vector<fs::path>& paths) {
  int channel[2];
  if (::pipe(channel) != 0) return "pipe failed";
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(channel[0]);
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(3);
    std::string joined;
    for (const auto& p : paths) joined += garrt::io::output_file_problem(p) + "|";
    const bool ok = ::write(channel[1], joined.data(), joined.size()) == static_cast<ssize_t>(joined.size());
    ::_exit(ok ? 0 : 4);
  }
  ::close(channel[1]);
  std::string got;
  char buffer[512];
  for (ssize_t n; (n = ::read(channel[0], buffer, sizeof buffer)) > 0;) got.append(buffer, static_cast<std::size_t>(n));
  ::close(channel[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? got : "child failed: " + std::to_string(status);
}

TEST_F(AtomicFileTest, AFolderOrDeviceThatCannotBeWrittenIsNamedBeforeTheWork) {
  fs::permissions(dir_, fs::perms::all);  // others may search it (the child may run as nobody)
  const fs::path locked = dir_ / "locked";
  const fs::path open = dir_ / "open";
  fs::create_directory(locked);
  fs::create_directory(open);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(open, fs::perms::all);
  put(open / "read-only.json", "{}");  // its mode goes to the temporary, which could not be written
  fs::permissions(open / "read-only.json", fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0444), 0);
  ::chmod(fifo.c_str(), 0444);
  const std::string got = problems_without_privileges(
      {locked / "fit.json", locked / "old.json", open / "fit.json", open / "read-only.json", fifo});
  EXPECT_EQ(got, "is in '" + locked.string() + "', where no file can be created (Permission denied)|" +
                     "is in '" + locked.string() + "', where no file can be created (Permission denied)||" +
                     "cannot be written (Permission denied)|cannot be written (Permission denied)|");
  EXPECT_EQ(garrt::io::output_file_problem(open / "fit.json"), "");  // this process: root or the owner
}

TEST_F(AtomicFileTest, NamesOfOneDescriptorAreOneOutput) {
  const fs::path log = dir_ / "log.txt";
  put(log, "");
  const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  const std::string n = std::to_string(fd);
  EXPECT_EQ(garrt::io::named_descriptor("/dev/fd/" + n), fd);
  EXPECT_EQ(garrt::io::named_descriptor("/proc/thread-self/fd/" + n), fd);
  EXPECT_EQ(garrt::io::named_descriptor("/dev/stdout"), 1);
  EXPECT_EQ(garrt::io::named_descriptor("/dev/stderr"), 2);
  EXPECT_EQ(garrt::io::named_descriptor(log), -1);
  EXPECT_EQ(garrt::io::named_descriptor(dir_ / "7"), -1);
  const fs::path key = garrt::io::output_identity(log);
  EXPECT_EQ(garrt::io::output_identity("/proc/self/fd/" + n), key);
  EXPECT_EQ(garrt::io::output_identity("/dev/fd/" + n), key);
  EXPECT_EQ(garrt::io::output_identity("/proc/thread-self/fd/" + n), key);
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string w = std::to_string(fds[1]);
  EXPECT_EQ(garrt::io::output_identity("/dev/fd/" + w), garrt::io::output_identity("/proc/thread-self/fd/" + w));
  EXPECT_NE(garrt::io::output_identity("/dev/fd/" + w), key);
  ::close(fds[0]);
  ::close(fds[1]);
  ::close(fd);
}

TEST_F(AtomicFileTest, NullDeviceStaysADevice) {
  const fs::path null_device = "/dev/null";
  ASSERT_EQ(fs::status(null_device).type(), fs::file_type::character);
  {
    AtomicFile file(null_device);
    EXPECT_TRUE(file.direct());
    file.stream() << "discarded";
    file.commit();
  }
  garrt::io::write_file_atomically(null_device, "again");
  EXPECT_EQ(fs::status(null_device).type(), fs::file_type::character);
  EXPECT_FALSE(fs::exists("/dev/null.tmp-0000000000000000"));
}

/// Forks a child that opens an AtomicFile in `dir`, writes, and receives `sig` before committing;
/// returns the child's wait status.
int child_killed_while_writing(const fs::path& dir, int sig) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    AtomicFile file(dir / "out.csv");
    file.stream() << std::string(1 << 20, 'x');
    file.stream().flush();
    ::raise(sig);
    ::_exit(0);  // not reached: the default action ends the process
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST_F(AtomicFileTest, SignalsRemoveTemporariesAndStillEndTheProcess) {
  for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGPIPE}) {
    put(dir_ / "out.csv", "old");
    const int status = child_killed_while_writing(dir_, sig);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "signal " << sig << ", status " << status;
    EXPECT_EQ(entries(), std::vector<std::string>{"out.csv"}) << "signal " << sig;
    EXPECT_EQ(slurp(dir_ / "out.csv"), "old");
  }
}

}  // namespace

// ---- the mode, owner and group of a replaced file ----

namespace {

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p << ": " << std::strerror(errno);
  return st.st_mode & 07777;
}

/// Sets the process's umask for the lifetime of the object.
struct ScopedUmask {
  explicit ScopedUmask(mode_t mask) : previous(::umask(mask)) {}
  ~ScopedUmask() { ::umask(previous); }
  mode_t previous;
};

// Defect of 2026-12-27: the temporary renamed onto a file had the default mode, so a 0600 private
// file became 0644 (readable by everyone) and a 0664 group file lost its group's write bit.
TEST_F(AtomicFileTest, AReplacedFileKeepsItsMode) {
  const ScopedUmask umask(022);
  const fs::path target = dir_ / "out.json";
  for (mode_t mode : {0600, 0664, 0640, 0444, 0755}) {
    put(target, "old");
    ASSERT_EQ(::chmod(target.c_str(), mode), 0);
    {
      AtomicFile file(target);
      EXPECT_EQ(mode_of(file.temporary()), mode) << std::oct << mode << ": before anything is written";
      file.stream() << "new";
      file.commit();
    }
    EXPECT_EQ(slurp(target), "new");
    EXPECT_EQ(mode_of(target), mode) << std::oct << mode;
    {  // the same when a transaction puts it in place
      garrt::io::OutputTransaction tx;
      garrt::io::write_file_atomically(target, "newer");
      tx.commit();
    }
    EXPECT_EQ(mode_of(target), mode) << std::oct << mode << ", in a transaction";
  }
  EXPECT_EQ(entries(), std::vector<std::string>{"out.json"});
}

TEST_F(AtomicFileTest, ANewFileHasTheDefaultMode) {
  for (mode_t mask : {022, 077, 002}) {
    const ScopedUmask umask(mask);
    const fs::path target = dir_ / ("new-" + std::to_string(mask));
    garrt::io::write_file_atomically(target, "x");
    EXPECT_EQ(mode_of(target), 0666 & ~mask) << "umask " << std::oct << mask;
  }
}

TEST_F(AtomicFileTest, TheFileALinkNamesKeepsItsMode) {
  const ScopedUmask umask(022);
  put(dir_ / "real.txt", "old");
  ASSERT_EQ(::chmod((dir_ / "real.txt").c_str(), 0600), 0);
  fs::create_symlink("real.txt", dir_ / "link.txt");
  garrt::io::write_file_atomically(dir_ / "link.txt", "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir_ / "link.txt")));
  EXPECT_EQ(slurp(dir_ / "real.txt"), "new");
  EXPECT_EQ(mode_of(dir_ / "real.txt"), 0600u);
}

// As root the owner and group are kept; a user who may not give a file away (EPERM) still replaces
// it, as its new owner, with its mode.
TEST_F(AtomicFileTest, TheOwnerAndGroupAreKeptWhereTheProcessMay) {
  const fs::path target = dir_ / "theirs.csv";
  put(target, "old");
  if (::geteuid() != 0) {  // not root: no file of another owner can be made; one's own keeps owner and mode
    ASSERT_EQ(::chmod(target.c_str(), 0640), 0);
    garrt::io::write_file_atomically(target, "new");
    struct stat own {};
    ASSERT_EQ(::stat(target.c_str(), &own), 0);
    EXPECT_EQ(own.st_uid, ::geteuid());
    EXPECT_EQ(own.st_mode & 07777, 0640u);
    EXPECT_EQ(slurp(target), "new");
    return;
  }
  ASSERT_EQ(::chown(target.c_str(), 12345, 23456), 0) << std::strerror(errno);
  ASSERT_EQ(::chmod(target.c_str(), 0640), 0);
  garrt::io::write_file_atomically(target, "new");
  struct stat st {};
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, 12345u);
  EXPECT_EQ(st.st_gid, 23456u);
  EXPECT_EQ(st.st_mode & 07777, 0640u);

  // A user (nobody) replacing root's file in a directory it may write: EPERM from fchown is ignored.
  ASSERT_EQ(::chown(target.c_str(), 0, 0), 0);
  ASSERT_EQ(::chmod(target.c_str(), 0664), 0);
  ASSERT_EQ(::chmod(dir_.c_str(), 0777), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(3);
    try {
      garrt::io::write_file_atomically(target, "by nobody");
    } catch (const std::exception&) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  ASSERT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(slurp(target), "by nobody");
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, 65534u);
  EXPECT_EQ(st.st_mode & 07777, 0664u);
  EXPECT_EQ(entries(), std::vector<std::string>{"theirs.csv"});
}

}  // namespace

// ---- OutputTransaction: all the outputs of a run, or none ----

namespace {

using garrt::io::OutputTransaction;

TEST_F(AtomicFileTest, TransactionPutsEveryFileInPlaceOnlyAtCommit) {
  put(dir_ / "a.txt", "old a");
  OutputTransaction tx;
  garrt::io::write_file_atomically(dir_ / "a.txt", "new a");
  garrt::io::write_file_atomically(dir_ / "b.txt", "new b");
  EXPECT_EQ(tx.size(), 2u);
  EXPECT_EQ(slurp(dir_ / "a.txt"), "old a");
  EXPECT_FALSE(fs::exists(dir_ / "b.txt"));
  tx.commit();
  EXPECT_EQ(slurp(dir_ / "a.txt"), "new a");
  EXPECT_EQ(slurp(dir_ / "b.txt"), "new b");
  std::vector<std::string> names = entries();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST_F(AtomicFileTest, TransactionAbandonedLeavesEveryFileAsItWas) {
  put(dir_ / "a.txt", "old a");
  {
    OutputTransaction tx;
    garrt::io::write_file_atomically(dir_ / "a.txt", "new a");
    garrt::io::write_file_atomically(dir_ / "b.txt", "new b");
  }
  EXPECT_EQ(slurp(dir_ / "a.txt"), "old a");
  EXPECT_EQ(entries(), std::vector<std::string>{"a.txt"});
  garrt::io::write_file_atomically(dir_ / "c.txt", "c");  // no transaction open any more: direct
  EXPECT_EQ(slurp(dir_ / "c.txt"), "c");
}

TEST_F(AtomicFileTest, TransactionRollsBackWhenOneFileCannotBePutInPlace) {
  put(dir_ / "a.txt", "old a");
  // A non-empty directory put in the way before the commit: rename(2) cannot replace it (one there
  // from the start is refused at once, ADirectoryIsRefusedBeforeTheWork).
  const fs::path blocked = dir_ / "blocked";
  OutputTransaction tx;
  garrt::io::write_file_atomically(dir_ / "a.txt", "new a");
  garrt::io::write_file_atomically(dir_ / "new.txt", "new");
  garrt::io::write_file_atomically(blocked, "cannot go there");
  fs::create_directory(blocked);
  put(blocked / "inside", "x");
  try {
    tx.commit();
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_THAT(e.what(), StartsWith(blocked.string() + ": cannot rename"));
  }
  EXPECT_EQ(slurp(dir_ / "a.txt"), "old a");  // replaced, then given its old contents back
  std::vector<std::string> names = entries();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a.txt", "blocked"}));  // no new file, temporary or backup
}

TEST_F(AtomicFileTest, TransactionRefusesTwoOutputsOfOneFile) {
  put(dir_ / "x.csv", "old");
  OutputTransaction tx;
  garrt::io::write_file_atomically(dir_ / "x.csv", "first");
  try {
    garrt::io::write_file_atomically(dir_ / "." / "x.csv", "second");
    FAIL() << "expected InvalidArgument";
  } catch (const garrt::InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("two outputs of this run name the same file"));
  }
  EXPECT_EQ(slurp(dir_ / "x.csv"), "old");
  EXPECT_EQ(tx.size(), 1u);
}

// Defect of 2026-12-24: the key of a file that did not exist yet was the path as given ("n.json"
// and "./n.json" differed), so the second output silently replaced the first.
TEST_F(AtomicFileTest, TransactionRefusesOneNewFileByTwoNames) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  fs::create_directory("adir");
  for (const std::string& other : {std::string("./n.json"), (dir_ / "n.json").string(), std::string("adir/../n.json")}) {
    OutputTransaction tx;
    garrt::io::write_file_atomically("n.json", "first");
    EXPECT_THROW(garrt::io::write_file_atomically(other, "second"), garrt::InvalidArgument) << other;
    EXPECT_EQ(garrt::io::output_identity(other), garrt::io::output_identity("n.json")) << other;
    EXPECT_EQ(tx.size(), 1u);
  }
  EXPECT_FALSE(fs::exists("n.json"));
  EXPECT_EQ(garrt::io::output_identity("nodir/../n.json"), garrt::io::output_identity("n.json"));
  fs::create_symlink("n.json", "link.json");  // a dangling link names the file it would create
  EXPECT_EQ(garrt::io::output_identity("link.json"), garrt::io::output_identity("n.json"));
  EXPECT_NE(garrt::io::output_identity("m.json"), garrt::io::output_identity("n.json"));
  fs::current_path(cwd);
}

// A removal takes a symbolic link away, never the file it points to (a report's summary.md linked
// to a file elsewhere lost that file), in a transaction and without one.
TEST_F(AtomicFileTest, RemovingALinkLeavesTheFileItPointsTo) {
  put(dir_ / "elsewhere.md", "keep me");
  fs::create_symlink(dir_ / "elsewhere.md", dir_ / "summary.md");
  {
    OutputTransaction tx;
    garrt::io::remove_on_commit(dir_ / "summary.md");
    tx.commit();
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir_ / "summary.md")));
  EXPECT_EQ(slurp(dir_ / "elsewhere.md"), "keep me");
  fs::create_symlink(dir_ / "elsewhere.md", dir_ / "summary.md");
  garrt::io::remove_on_commit(dir_ / "summary.md");
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir_ / "summary.md")));
  EXPECT_EQ(slurp(dir_ / "elsewhere.md"), "keep me");
}

TEST_F(AtomicFileTest, TransactionRemovesFilesAtCommitAndPutsThemBackOnRollback) {
  put(dir_ / "old.md", "old report");
  put(dir_ / "a.txt", "old a");
  {
    OutputTransaction tx;
    garrt::io::write_file_atomically(dir_ / "a.txt", "new a");
    garrt::io::remove_on_commit(dir_ / "old.md");
    garrt::io::remove_on_commit(dir_ / "missing.md");  // nothing to remove: left alone
    EXPECT_TRUE(fs::exists(dir_ / "old.md"));           // not before the commit
    tx.commit();
  }
  std::vector<std::string> names = entries();
  EXPECT_EQ(names, std::vector<std::string>{"a.txt"});
  EXPECT_EQ(slurp(dir_ / "a.txt"), "new a");

  // A failed commit puts the removed file back.
  put(dir_ / "old.md", "old report");
  const fs::path blocked = dir_ / "blocked";
  {
    OutputTransaction tx;
    garrt::io::remove_on_commit(dir_ / "old.md");
    garrt::io::write_file_atomically(dir_ / "a.txt", "newer a");
    garrt::io::write_file_atomically(blocked, "cannot go there");
    fs::create_directory(blocked);  // in the way of the rename
    put(blocked / "inside", "x");
    EXPECT_THROW(tx.commit(), garrt::IoError);
  }
  EXPECT_EQ(slurp(dir_ / "old.md"), "old report");
  EXPECT_EQ(slurp(dir_ / "a.txt"), "new a");
  // Abandoned: nothing removed. A removal of a file that is also written is refused at commit.
  {
    OutputTransaction tx;
    garrt::io::remove_on_commit(dir_ / "old.md");
  }
  EXPECT_EQ(slurp(dir_ / "old.md"), "old report");
  {
    OutputTransaction tx;
    garrt::io::write_file_atomically(dir_ / "old.md", "new");
    garrt::io::remove_on_commit(dir_ / "." / "old.md");
    EXPECT_THROW(tx.commit(), garrt::InvalidArgument);
  }
  EXPECT_EQ(slurp(dir_ / "old.md"), "old report");
  names = entries();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a.txt", "blocked", "old.md"}));
  // Without a transaction: at once.
  garrt::io::remove_on_commit(dir_ / "old.md");
  EXPECT_FALSE(fs::exists(dir_ / "old.md"));
}

}  // namespace
