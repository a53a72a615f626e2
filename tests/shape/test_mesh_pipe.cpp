// Mesh files that are not regular files — a FIFO, a pipe's /dev/fd/N (bash's `<(cat mug.stl)`), a
// device — give their bytes once: they are read once into memory (assimp opened them twice, to
// detect the format and then to read it, and hung on the second open or read nothing).

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <sstream>
#include <string>
#include <thread>

#include "garrt/error.hpp"
#include "garrt/shape/mesh_file.hpp"
#include "shape/mesh_test_util.hpp"

namespace garrt::shape {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using test::message_of;

/// A FIFO at `path` and a thread that opens it for writing (which waits for a reader), writes
/// `bytes` and closes it. The destructor opens the FIFO for reading without waiting, so that a
/// writer no reader came for finishes, and joins it.
class FifoWriter {
 public:
  FifoWriter(const std::filesystem::path& path, std::string bytes) : path_(path) {
    std::signal(SIGPIPE, SIG_IGN);  // a reader that stops early is the test's failure, not the process's end
    EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0) << path;
    writer_ = std::thread([this, bytes = std::move(bytes)] {
      const int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd < 0) return;
      for (std::size_t done = 0; done < bytes.size();) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
      }
      ::close(fd);
    });
  }
  ~FifoWriter() {
    const int fd = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    writer_.join();
    if (fd >= 0) ::close(fd);
  }
  FifoWriter(const FifoWriter&) = delete;
  FifoWriter& operator=(const FifoWriter&) = delete;

 private:
  std::filesystem::path path_;
  std::thread writer_;
};

std::string mesh_text(const TriangleMesh& mesh, MeshFormat format) {
  std::ostringstream os;
  write_mesh(os, {{"box", mesh}}, format);
  return os.str();
}

TEST(MeshPipe, AMeshIsReadThroughAFifo) {
  test::MeshDir dir;
  const TriangleMesh box = tessellate(Box{Eigen::Vector3d(0.1, 0.2, 0.3)});
  for (const MeshFormat f : {MeshFormat::kStlBinary, MeshFormat::kObj}) {
    const auto fifo = dir.path(f == MeshFormat::kObj ? "box.obj" : "box.stl");
    LoadedMesh m;
    {
      FifoWriter writer(fifo, mesh_text(box, f));
      m = read_mesh_file(fifo);
    }
    EXPECT_EQ(m.combined().triangles.size(), 12u) << fifo;
    EXPECT_NEAR(m.combined().volume(), 0.1 * 0.2 * 0.3, 1e-9) << fifo;
    std::filesystem::remove(fifo);
  }
}

// bash's <(cat box.stl) is /dev/fd/63: a pipe, and a name without an extension.
TEST(MeshPipe, APipeWithoutAnExtensionIsReadByItsContent) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string text = mesh_text(tessellate(Box{Eigen::Vector3d(0.1, 0.1, 0.1)}), MeshFormat::kStlAscii);
  ASSERT_LT(text.size(), 4096u);  // fits the pipe's buffer: written before the read
  ASSERT_EQ(::write(fds[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
  ::close(fds[1]);
  const std::string path = "/dev/fd/" + std::to_string(fds[0]);
  std::size_t triangles = 0;
  const std::string error = message_of([&] { triangles = read_mesh_file(path).combined().triangles.size(); });
  ::close(fds[0]);
  EXPECT_EQ(error, "(no error)");
  EXPECT_EQ(triangles, 12u);
}

TEST(MeshPipe, AFifoOfAnUnknownFormatSaysItNeedsAnExtension) {
  test::MeshDir dir;
  const auto fifo = dir.path("blob");
  std::string error;
  {
    FifoWriter writer(fifo, "hello, this is not a mesh\n");
    error = message_of([&] { read_mesh_file(fifo); });
  }
  EXPECT_THAT(error, HasSubstr(fifo.string() + ": not a readable mesh file"));
  EXPECT_THAT(error, Not(HasSubstr("$$$")));  // assimp's name of a file in memory
  EXPECT_THAT(error, HasSubstr("give it a name with the format's extension (.stl, .obj, .ply, ...)"));
}

TEST(MeshPipe, AnEmptyFifoIsAnEmptyFile) {
  test::MeshDir dir;
  const auto fifo = dir.path("empty.stl");
  std::string error;
  {
    FifoWriter writer(fifo, "");
    error = message_of([&] { read_mesh_file(fifo); });
  }
  EXPECT_THAT(error, HasSubstr(fifo.string() + ": empty file (no triangles)"));
}

TEST(MeshPipe, AnEndlessDeviceIsCutOffAtTheLimit) {
  MeshReadOptions o;
  o.max_stream_bytes = 1 << 20;
  EXPECT_THROW(read_mesh_file("/dev/zero", o), ParseError);
  EXPECT_THAT(message_of([&] { read_mesh_file("/dev/zero", o); }),
              HasSubstr("/dev/zero: more than 1048576 bytes from a file that is not a regular file"));
}

}  // namespace
}  // namespace garrt::shape
