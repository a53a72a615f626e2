// Fuzz target: the recordings CSV (motion::parse_recording, docs/motion.md).
#include "fuzz_driver.hpp"
#include "garrt/motion/recording.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    ",", "\n", "\"", "#", "# sampling_rate_hz: 120\n", "# units: cm\n", "nan", "1e308", "-1", "0", "M1", "M5",
    "patient", "control", "\r\n"};

void garrt::fuzz::one_input(std::string_view input) { motion::parse_recording(input, "fuzz.csv"); }
