#pragma once
// Running a command-line tool from a test as a user would: a scratch directory per test, the
// exit status and standard error of a command, small file helpers.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace garrt::testing {

/// Exit status and standard error of one command.
struct CommandResult {
  int code;
  std::string err;
};

/// A fixture with a fresh scratch directory, removed after the test.
class ToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("garrt_tool_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Runs `exe args` with standard output discarded; returns its exit status and standard error.
  CommandResult run_tool(const std::string& exe, const std::string& args) const {
    const std::filesystem::path err = dir_ / ".stderr";
    const std::string cmd = exe + " " + args + " 2>" + err.string() + " >/dev/null";
    const int status = std::system(cmd.c_str());
    std::string text = slurp(err);
    std::filesystem::remove(err);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
  }
  /// Writes `text` to a file of the scratch directory; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return (dir_ / name).string();
  }
  static std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  /// Regular files in the scratch directory.
  std::size_t files_in_dir() const {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) n += e.is_regular_file();
    return n;
  }

  std::filesystem::path dir_;
};

}  // namespace garrt::testing
