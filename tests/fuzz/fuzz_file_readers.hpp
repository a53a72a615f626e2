#pragma once
// The readers that take a path (object, gripper, URDF, mesh files): the input is written to a file
// of the process's own in a temporary folder.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace garrt::fuzz {

/// The process's own folder under the temporary directory, created once.
inline std::filesystem::path fuzz_directory() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("garrt_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// fuzz_directory() with a copy of `file` in it (for inputs that name it).
inline std::filesystem::path fuzz_directory_with(const std::filesystem::path& file) {
  const auto dir = fuzz_directory();
  std::filesystem::copy_file(file, dir / file.filename(), std::filesystem::copy_options::overwrite_existing);
  return dir;
}

inline std::filesystem::path write_input(std::string_view input, const char* extension,
                                         const std::filesystem::path& dir = fuzz_directory()) {
  const auto path = dir / (std::string("input") + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(input.data(), static_cast<std::streamsize>(input.size()));
  return path;
}

}  // namespace garrt::fuzz
