// Fuzz target: the object model YAML (grasp::read_mug, docs/scenes.md).
#include "fuzz_driver.hpp"
#include "fuzz_file_readers.hpp"
#include "garrt/grasp/mug.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    ":", " ", "\n", "- ", "[", "]", "{", "}", ",", "#", "&a", "*a", "~", ".nan", ".inf", "-1", "0", "1e400",
    "format: garrt-object\n", "type: mug\n", "version: 1\n", "units: cm\n"};

void garrt::fuzz::one_input(std::string_view input) { grasp::read_mug(write_input(input, ".yaml")); }
