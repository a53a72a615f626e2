#include "garrt/planning/benchmark_log.hpp"

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <sstream>
#include <string>
#include <vector>

#include "planning_test_util.hpp"

namespace garrt::planning {
namespace {

// Reads the log the way ompl_benchmark_statistics.py (OMPL 1.5) does and checks its structure.
TEST(BenchmarkLog, HasTheLayoutOfOmplBenchmarkLogs) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto scene = testing::load_test_scene("env1");
  ExperimentInputs in;
  in.density = density::DensityDocument{testing::handle_density()};
  in.map = testing::test_map();
  ExperimentOptions o;
  o.planners = {"ga-rrt", "rrtconnect-best"};
  o.runs = 3;
  const auto result = run_experiment(scene, in, o);
  std::ostringstream os;
  write_benchmark_log(os, result);
  std::istringstream is(os.str());
  std::string line;
  auto next = [&] {
    EXPECT_TRUE(static_cast<bool>(std::getline(is, line)));
    return line;
  };
  auto first_number = [](const std::string& s) { return std::stol(s.substr(0, s.find(' '))); };
  EXPECT_EQ(next().rfind("OMPL version 1.5", 0), 0u);
  EXPECT_EQ(next(), "Experiment garrt-plan_env1");
  const long props = first_number(next());
  EXPECT_NE(line.find("experiment properties"), std::string::npos);
  for (long i = 0; i < props; ++i) EXPECT_NE(next().find(" = "), std::string::npos);
  EXPECT_EQ(next().rfind("Running on ", 0), 0u);
  EXPECT_EQ(next().rfind("Starting at ", 0), 0u);
  EXPECT_EQ(next(), "<<<|");
  while (next() != "|>>>") {
  }
  EXPECT_EQ(next(), "<<<|");
  while (next() != "|>>>") {
  }
  EXPECT_EQ(next(), "1 is the random seed");
  EXPECT_EQ(next(), "10 seconds per run");
  EXPECT_NE(next().find("MB per run"), std::string::npos);
  EXPECT_EQ(next(), "3 runs per planner");
  EXPECT_NE(next().find("seconds spent to collect the data"), std::string::npos);
  EXPECT_EQ(next(), "1 enum type");
  EXPECT_EQ(next().rfind("status|Unknown status|Invalid start|Invalid goal", 0), 0u);
  EXPECT_EQ(next(), "2 planners");
  for (const char* name : {"geometric_GA-RRT", "geometric_RRTConnect-best-grasp"}) {
    EXPECT_EQ(next(), name);
    const long common = first_number(next());
    for (long i = 0; i < common; ++i) next();
    const long n = first_number(next());
    EXPECT_NE(line.find("properties for each run"), std::string::npos);
    std::vector<std::string> names;
    for (long i = 0; i < n; ++i) {
      names.push_back(next());
      const std::string type = line.substr(line.rfind(' ') + 1);
      EXPECT_TRUE(type == "REAL" || type == "INTEGER" || type == "BOOLEAN" || type == "ENUM") << line;
    }
    EXPECT_EQ(first_number(next()), 3);
    for (int r = 0; r < 3; ++r) {
      next();
      std::size_t fields = 0;
      for (std::size_t pos = 0; (pos = line.find("; ", pos)) != std::string::npos; pos += 2) ++fields;
      EXPECT_EQ(fields, names.size());
      // "solved" and "status" of a solved run: 1 and EXACT_SOLUTION (6).
      std::vector<std::string> cells;
      std::size_t start = 0;
      for (std::size_t k = 0; k < names.size(); ++k) {
        const std::size_t end = line.find("; ", start);
        cells.push_back(line.substr(start, end - start));
        start = end + 2;
      }
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (names[k] == "solved BOOLEAN") {
          EXPECT_EQ(cells[k], "1");
        } else if (names[k] == "status ENUM") {
          EXPECT_EQ(cells[k], "6");
        } else if (names[k] == "time REAL") {
          EXPECT_GT(std::stod(cells[k]), 0.0);
        }
      }
    }
    EXPECT_EQ(next(), ".");
  }
  EXPECT_FALSE(static_cast<bool>(std::getline(is, line)));
}

}  // namespace
}  // namespace garrt::planning
