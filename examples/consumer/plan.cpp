// The planning problem of a scene with garrt::planning (OMPL, found by this project's own
// find_package(garrt)): the state space's dimension and whether the start is valid.
//   garrt-consumer-plan scene.yaml

#include <garrt/planning/planning_context.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: garrt-consumer-plan SCENE.yaml\n";
    return 2;
  }
  try {
    const garrt::scene::Scene scene = garrt::scene::load_scene(argv[1]);
    garrt::planning::PlanningContext context(scene);
    const bool valid = context.is_valid(scene.start);
    std::cout << "planning: " << context.space_information()->getStateDimension() << " joints, start "
              << (valid ? "valid" : "invalid") << '\n';
    return valid ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "garrt-consumer-plan: " << e.what() << '\n';
    return 2;
  }
}
