#pragma once
// The readers that take a path (object, gripper, URDF): the input is written to a file of the
// process's own, under data/robots/up6 so that relative references resolve as in the shipped files.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace garrt::fuzz {

inline std::filesystem::path write_input(std::string_view input, const char* extension) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("garrt_fuzz_" + std::to_string(::getpid()) + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(input.data(), static_cast<std::streamsize>(input.size()));
  return path;
}

}  // namespace garrt::fuzz
