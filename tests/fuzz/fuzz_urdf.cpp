// Fuzz target: URDF loading (robot::RobotModel::load, docs/robot.md): kinematic loops, missing
// links, odd joint types and non-numbers must be refused, never loop or crash.
#include "fuzz_driver.hpp"
#include "fuzz_file_readers.hpp"
#include "garrt/robot/robot_model.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    "<", ">", "/>", "\"", "=", " ", "</link>", "<joint name=\"j\" type=\"revolute\">", "</joint>", "<link name=\"x\"/>",
    "<parent link=\"base_link\"/>", "<child link=\"base_link\"/>", "type=\"planar\"", "type=\"continuous\"",
    "lower=\"1\"", "upper=\"-1\"", "xyz=\"nan 0 0\"", "rpy=\"1e308 0 0\"", "axis", "&amp;", "<!--", "-->"};

void garrt::fuzz::one_input(std::string_view input) { robot::RobotModel::load(write_input(input, ".urdf")); }
