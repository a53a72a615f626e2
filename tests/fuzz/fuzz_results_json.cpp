// Fuzz target: the garrt-plan results JSON as garrt-scene --path reads it (scene::parse_plan_path)
// in env1 (results that name env1.yaml get as far as their waypoints).
#include "fuzz_driver.hpp"
#include "garrt/scene/scene.hpp"
#include "garrt/scene/scene_file.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    "{", "}", "[", "]", ",", ":", "\"", "null", "true", "false", "1e308", "-1", "\"runs\"", "\"path\"", "\"success\"",
    "\"scene\"", "\"" GARRT_DATA_DIR "/scenes/env1.yaml\"", "[0, 0, 0, 0, -90, 0]"};

void garrt::fuzz::one_input(std::string_view input) {
  static const scene::Scene env1 = scene::load_scene(std::filesystem::path(GARRT_DATA_DIR) / "scenes" / "env1.yaml");
  for (int run : {-1, 0, 2}) {
    int chosen = 0;
    try {
      scene::parse_plan_path(input, "fuzz.json", run, env1, chosen);
    } catch (const ParseError&) {
    }
  }
}
