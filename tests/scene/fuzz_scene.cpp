/// @file
/// Fuzz driver for the scene, URDF, object and gripper parsers: every input either loads or throws
/// garrt::ParseError whose message starts with the file's name; any other exception or a crash (or a
/// sanitizer report under GARRT_SANITIZE) is a bug. A deterministic mutation loop (fixed seed) runs
/// over seed documents built from the bundled files, so the same check runs under GCC in ctest:
///   fuzz_scene [--runs N]

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <unistd.h>
#include <string>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/grasp/gripper.hpp"
#include "garrt/grasp/mug.hpp"
#include "garrt/robot/robot_model.hpp"
#include "garrt/scene/scene.hpp"

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::vector<std::string> kTokens = {
    ":",  " ", "\n", "- ", "[", "]", "{", "}", ",", "#", "\"", "'", "&a", "*a", "!!str", "~", "null", ".nan", ".inf",
    "-1", "0", "1e400", "1e-400", "999999999", "-90", "0.06", "box: [0.1, 0.1, 0.1]", "pose: { xyz: [0, 0, 0] }",
    "sphere: { radius: 0.1 }", "<", ">", "/>", "</link>", "<joint", "<link name=\"x\"/>", "type=\"planar\"",
    "lower=\"1\"", "xyz=\"nan 0 0\"", "&amp;", "\xff", std::string(1, '\0')};

void mutate(std::string& s, std::mt19937_64& rng) {
  auto below = [&rng](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  switch (rng() % 6) {
    case 0:
      if (!s.empty()) s[below(s.size())] = static_cast<char>(rng() & 0xFF);
      break;
    case 1:
      s.insert(below(s.size() + 1), kTokens[below(kTokens.size())]);
      break;
    case 2:
      if (!s.empty()) {
        const std::size_t at = below(s.size());
        s.erase(at, 1 + below(std::min<std::size_t>(24, s.size() - at)));
      }
      break;
    case 3:
      s.resize(below(s.size() + 1));
      break;
    case 4: {  // duplicate a range
      if (s.empty()) break;
      const std::size_t at = below(s.size());
      s.insert(below(s.size() + 1), s.substr(at, 1 + below(std::min<std::size_t>(64, s.size() - at))));
      break;
    }
    default:  // replace a digit
      for (int tries = 0; tries < 16 && !s.empty(); ++tries) {
        const std::size_t at = below(s.size());
        if (s[at] >= '0' && s[at] <= '9') {
          s[at] = static_cast<char>('0' + rng() % 10);
          break;
        }
      }
  }
}

/// Loads one mutated document of `kind`; returns true if it loaded. Throws std::logic_error on a bug.
bool run_one(int kind, const std::string& text, const std::filesystem::path& dir) {
  static const char* kNames[] = {"fuzz_scene.yaml", "fuzz.urdf", "fuzz_mug.yaml", "fuzz_gripper.yaml"};
  const std::filesystem::path file = dir / kNames[kind];
  try {
    switch (kind) {
      case 0:
        garrt::scene::parse_scene(text, file);
        break;
      case 1:
        garrt::robot::RobotModel::parse(text, file.string());
        break;
      case 2:
        std::ofstream(file, std::ios::binary) << text;
        garrt::grasp::read_mug(file);
        break;
      default:
        std::ofstream(file, std::ios::binary) << text;
        garrt::grasp::read_gripper(file);
    }
  } catch (const garrt::ParseError& e) {
    if (std::strncmp(e.what(), file.string().c_str(), file.string().size()) != 0) {
      throw std::logic_error(std::string("message does not start with the file name: ") + e.what());
    }
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 2000;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--runs") runs = std::stol(argv[i + 1]);
  }
  const std::filesystem::path data(GARRT_DATA_DIR);
  // One folder per process: two runs at once (two build trees) must not remove each other's files.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("garrt_fuzz_scene_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // Seeds: env5 with absolute paths, the UP6 URDF, the mug and the gripper files.
  std::string scene = slurp(data / "scenes" / "env5.yaml");
  for (std::size_t at = scene.find("../"); at != std::string::npos; at = scene.find("../", at)) {
    scene.replace(at, 3, data.string() + "/");
  }
  const std::vector<std::string> seeds = {scene, slurp(data / "robots" / "up6" / "up6.urdf"),
                                          slurp(data / "objects" / "mug" / "mug.yaml"),
                                          slurp(data / "robots" / "up6" / "gripper.yaml")};
  std::mt19937_64 rng(20261214);
  long loaded = 0;
  for (long n = 0; n < runs; ++n) {
    const int kind = static_cast<int>(n % 4);
    std::string text = seeds[static_cast<std::size_t>(kind)];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) mutate(text, rng);
    try {
      loaded += run_one(kind, text, dir);
    } catch (const std::exception& e) {
      std::cerr << "fuzz_scene: run " << n << " (kind " << kind << "): unexpected " << e.what() << "\n--- input ---\n"
                << text << "\n---\n";
      std::filesystem::remove_all(dir);
      return 1;
    }
  }
  std::filesystem::remove_all(dir);
  std::cout << "fuzz_scene: " << runs << " inputs, " << loaded << " loaded, the rest rejected with ParseError\n";
  return 0;
}
