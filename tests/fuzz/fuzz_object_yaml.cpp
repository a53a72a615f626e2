// Fuzz target: the object model YAML (grasp::read_object: the parametric mug or a mesh object,
// docs/formats.md). The input is written beside a copy of the box's STL, so `mesh: box.stl` loads.
#include "fuzz_driver.hpp"
#include "fuzz_file_readers.hpp"
#include "garrt/grasp/object.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    ":", " ", "\n", "- ", "[", "]", "{", "}", ",", "#", "&a", "*a", "~", ".nan", ".inf", "-1", "0", "1e400",
    "format: garrt-object\n", "type: mug\n", "type: mesh\n", "mesh: box.stl\n", "version: 1\n", "units: cm\n",
    "units: mm\n", "frame: { xyz: [0, 0, 0], rpy: [0, 0, 90] }\n"};

void garrt::fuzz::one_input(std::string_view input) {
  static const auto dir = fuzz_directory_with(std::filesystem::path(GARRT_DATA_DIR) / "objects" / "box" / "box.stl");
  grasp::read_object(write_input(input, ".yaml", dir));
}
