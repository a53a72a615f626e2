// Fuzz target: the scene YAML (scene::parse_scene, docs/scenes.md); relative paths resolve against
// data/scenes, so the fuzzed scene loads the shipped robot, gripper and mug.
#include "fuzz_driver.hpp"
#include "garrt/scene/scene.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    ":", " ", "\n", "- ", "[", "]", "{", "}", ",", "#", "&a", "*a", "!!str", "~", ".nan", ".inf", "-90", "1e400",
    "box: [0.1, 0.1, 0.1]", "sphere: { radius: 0.1 }", "pose: { xyz: [0, 0, 0], rpy: [0, 0, 0] }", "obstacles:\n",
    "../robots/up6/up6.urdf", "../objects/mug/mug.yaml", "name: x\n", "start: [0, 0, 0, 0, 0, 0]"};

void garrt::fuzz::one_input(std::string_view input) {
  scene::parse_scene(input, std::filesystem::path(GARRT_DATA_DIR) / "scenes" / "fuzz.yaml");
}
