// Fuzz target: the gripper YAML (grasp::read_gripper, docs/formats.md).
#include "fuzz_driver.hpp"
#include "fuzz_file_readers.hpp"
#include "garrt/grasp/gripper.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    ":", " ", "\n", "- ", "[", "]", "{", "}", ",", "#", "&a", "*a", "~", ".nan", ".inf", "-1", "0", "1e400",
    "format: garrt-gripper\n", "version: 1\n", "box: [0.1, 0.1, 0.1]"};

void garrt::fuzz::one_input(std::string_view input) { grasp::read_gripper(write_input(input, ".yaml")); }
