#pragma once
// Tests' mesh files: a fresh temporary folder per test and meshes written into it with
// shape::write_mesh (so the tests generate every mesh they read).

#include <gtest/gtest.h>
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <functional>
#include <iterator>
#include <fstream>
#include <string>
#include <vector>

#include "garrt/shape/mesh_file.hpp"

namespace garrt::test {

class MeshDir {
 public:
  MeshDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("garrt_mesh_" + std::to_string(::getpid()) + "_" + std::string(info ? info->name() : "x"));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~MeshDir() { std::filesystem::remove_all(dir_); }
  MeshDir(const MeshDir&) = delete;
  MeshDir& operator=(const MeshDir&) = delete;

  std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  /// Writes `parts` to `name` in `format` and returns its path.
  std::filesystem::path write(const std::string& name, const std::vector<shape::MeshPart>& parts, shape::MeshFormat format) const {
    std::ofstream os(path(name), std::ios::binary);
    shape::write_mesh(os, parts, format);
    return path(name);
  }
  std::filesystem::path text(const std::string& name, const std::string& content) const {
    std::ofstream os(path(name), std::ios::binary);
    os << content;
    return path(name);
  }

 private:
  std::filesystem::path dir_;
};

/// The contents of a file.
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The message of what f() throws, or "(no error)".
inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace garrt::test
