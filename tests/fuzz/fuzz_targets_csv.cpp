// Fuzz target: the targets CSV (motion::parse_targets, docs/motion.md).
#include "fuzz_driver.hpp"
#include "garrt/motion/targets.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {",", "\n", "\"", "#", "# units: cm\n", "# units: m\n", "nan",
                                                      "1e308", "-1", "0", "NC", "\r\n", "subject,target,x,y,z,qw,qx,qy,qz\n"};

void garrt::fuzz::one_input(std::string_view input) { motion::parse_targets(input, "fuzz.csv"); }
