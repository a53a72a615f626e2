#include "garrt/planning/experiment.hpp"

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <unistd.h>

#include "garrt/error.hpp"
#include "garrt/grasp/grade_lookup.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/planning/goal_sampler.hpp"
#include "planning_test_util.hpp"

namespace garrt::planning {
namespace {

ExperimentInputs handle_inputs() {
  ExperimentInputs in;
  in.density = density::DensityDocument{testing::handle_density(), {{"object", "mug"}}};
  in.density_source = "handle.json";
  in.map = testing::test_map();
  in.map_source = "test_map.csv";
  return in;
}

// The handle density plus an equal component 20 cm above the mug, approached from above (−z): its
// draws miss the mug (map grade and measure 0).
ExperimentInputs handle_and_above_inputs() {
  ExperimentInputs in = handle_inputs();
  const geometry::Quaternion down(0.0, 1.0, 0.0, 0.0);
  in.density->mixture = density::Mixture(
      {testing::handle_density().component(0),
       density::Component(1.0, Eigen::Vector3d(0.0, 0.0, 20.0), Eigen::Matrix3d::Identity() * 0.04, down, 200.0)});
  return in;
}

ExperimentOptions small_options(int threads) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ExperimentOptions o;
  o.planners = {"ga-rrt", "rrtconnect-density", "rrtconnect-best"};
  o.runs = 4;
  o.seed = 5;
  o.threads = threads;
  return o;
}

TEST(PlannerRegistry, ListsThePlannersInRegistryOrder) {
  const std::vector<std::string> first = {"ga-rrt", "rrtconnect-best", "gr-rrt", "rrtconnect-density"};
  const auto names = registered_planner_names();
  ASSERT_GE(names.size(), first.size());
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4), first);
  EXPECT_EQ(planner_info("ga-rrt").log_name, "geometric_GA-RRT");
  EXPECT_TRUE(planner_info("ga-rrt").needs_density);
  EXPECT_TRUE(planner_info("rrtconnect-best").needs_map);
  EXPECT_EQ(registered_planner_list().rfind("ga-rrt, rrtconnect-best, gr-rrt", 0), 0u);
  try {
    planner_info("rrt*");
    ADD_FAILURE() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown planner 'rrt*' (expected ga-rrt, rrtconnect-best"), std::string::npos)
        << e.what();
  }
}

TEST(Experiment, UnknownPlannerIsInvalidArgument) {
  ExperimentOptions o = small_options(1);
  o.planners = {"rrt*"};
  EXPECT_THROW(run_experiment(testing::load_test_scene("env1"), handle_inputs(), o), InvalidArgument);
}

TEST(Experiment, OpenSceneAllPlannersSucceedAndGradesComeFromTheMap) {
  const auto scene = testing::load_test_scene("env1");
  const auto r = run_experiment(scene, handle_inputs(), small_options(1));
  ASSERT_EQ(r.planners.size(), 3u);
  EXPECT_EQ(r.grasp_success_by, "map");
  for (const auto& pr : r.planners) {
    ASSERT_EQ(pr.runs.size(), 4u);
    for (const auto& run : pr.runs) {
      SCOPED_TRACE(pr.planner + " run " + std::to_string(run.run));
      ASSERT_TRUE(run.success());
      EXPECT_TRUE(run.path_valid_fine);
      EXPECT_EQ(run.path.front(), scene.start);
      ASSERT_TRUE(run.grade_map.has_value());
      EXPECT_EQ(*run.grade_map, 0.9);  // the nearest map entry is a handle grasp
      EXPECT_TRUE(run.grasp_success);
      ASSERT_TRUE(run.grade_measure.has_value());
      EXPECT_GE(*run.grade_measure, 0.0);
      EXPECT_LE(*run.grade_measure, 1.0);
      EXPECT_GT(run.collision_checks, 0u);
      EXPECT_GE(run.iterations, pr.planner == "rrtconnect-best" ? 0u : 1u);
      EXPECT_NEAR(run.metrics.nd_e, path_metrics(run.path).nd_e, 0.0);
      EXPECT_GE(run.raw_vertices, run.path.size());
    }
  }
  // The single best grasp: every run ends at the first 0.9 row of the map (or its roll).
  const auto& best = r.planners[2];
  const Eigen::Isometry3d row0 = to_metres(testing::test_map().poses[0], 0.01);
  for (const auto& run : best.runs) {
    const Eigen::Isometry3d& t = *run.object_T_tcp;
    const double e = std::min((t.matrix() - row0.matrix()).norm(), (t.matrix() - rolled_180(row0).matrix()).norm());
    EXPECT_LT(e, 1e-9);
  }
  EXPECT_EQ(best.goal_model["best_grasp"]["map_row"].get<int>(), 0);
}

TEST(Experiment, GrRrtGoalsComeFromTheMapsSuccessfulGrasps) {
  const auto scene = testing::load_test_scene("env1");
  ExperimentOptions o = small_options(1);
  o.planners = {"gr-rrt"};
  o.gr_rrt_max_components = 2;
  const auto r = run_experiment(scene, handle_inputs(), o);
  ASSERT_EQ(r.planners.size(), 1u);
  EXPECT_EQ(r.planners[0].goal_model["fitted_rows"].get<int>(), 9);  // the 0.9 rows of the test map
  for (const auto& run : r.planners[0].runs) {
    ASSERT_TRUE(run.success());
    EXPECT_EQ(*run.grade_map, 0.9);
    EXPECT_TRUE(run.path_valid_fine);
  }
}

TEST(Experiment, GoalFilterByMapGradeRedrawsBadGoals) {
  // Half the density's mass is on a pose the map grades 0 (the top of the mug, approached from
  // above); with the filter every run ends at a handle grasp.
  const auto scene = testing::load_test_scene("env1");
  ExperimentInputs in = handle_and_above_inputs();
  ExperimentOptions o = small_options(1);
  o.planners = {"ga-rrt"};
  o.runs = 6;
  const auto plain = run_experiment(scene, in, o);
  o.goal_min_map_grade = 0.7;
  const auto filtered = run_experiment(scene, in, o);
  std::size_t plain_good = 0;
  for (const auto& run : plain.planners[0].runs) plain_good += run.grasp_success ? 1 : 0;
  EXPECT_LT(plain_good, 6u);  // without the filter some runs end above the mug (P = 1 − 2^−6 per seed set)
  for (const auto& run : filtered.planners[0].runs) {
    ASSERT_TRUE(run.success());
    EXPECT_TRUE(run.grasp_success);
  }
  ExperimentInputs no_map = in;
  no_map.map.reset();
  EXPECT_THROW(run_experiment(scene, no_map, o), InvalidArgument);
}

TEST(Experiment, MapScreeningWithADistanceCapRedrawsGoalsFarFromTheMap) {
  // Half the mass 3 cm outside the handle grasps, same orientation: the nearest map entries are the
  // handle grid (grade 0.9) at d ≥ 2.5, so the map alone passes those draws; with the cap at 1 no
  // goal lies farther than 1 from an entry.
  const auto scene = testing::load_test_scene("env1");
  ExperimentInputs in = handle_inputs();
  const density::Component handle = testing::handle_density().component(0);
  in.density->mixture = density::Mixture(
      {handle, density::Component(1.0, Eigen::Vector3d(9.9, 0.0, 5.0), Eigen::Matrix3d::Identity() * 0.04,
                                  testing::handle_quaternion(), 200.0)});
  ExperimentOptions o = small_options(1);
  o.planners = {"ga-rrt"};
  o.runs = 8;
  o.goal_min_map_grade = 0.7;
  const grasp::GradeLookup lookup = grasp::GradeLookup::from_table(*in.map);
  const auto distance = [&](const RunResult& run) {
    const Eigen::Isometry3d p = *run.object_T_tcp;
    return std::min(lookup.nearest(from_metres(p, 0.01)).distance, lookup.nearest(from_metres(rolled_180(p), 0.01)).distance);
  };
  const auto uncapped = run_experiment(scene, in, o);
  std::size_t far = 0;
  for (const auto& run : uncapped.planners[0].runs) far += run.success() && distance(run) > 1.0 ? 1 : 0;
  EXPECT_GT(far, 0u);  // P(no run at the outer component) = 2^-8 for a fixed seed set: checked once, it holds
  o.goal_max_map_distance = 1.0;
  const auto capped = run_experiment(scene, in, o);
  for (const auto& run : capped.planners[0].runs) {
    ASSERT_TRUE(run.success());
    EXPECT_LE(distance(run), 1.0);
  }
  EXPECT_EQ(results_to_json(capped)["settings"]["goal_max_map_distance"], 1.0);
  EXPECT_TRUE(results_to_json(uncapped)["settings"]["goal_max_map_distance"].is_null());
  o.goal_max_map_distance = 0.0;
  EXPECT_THROW(run_experiment(scene, in, o), InvalidArgument);
}

TEST(Experiment, GoalScreeningByTheMeasureRedrawsBadGoals) {
  // As above, with the grasp-quality measure as the judge of the drawn goals: the pose 20 cm above
  // the mug grades 0 (both jaws miss), the handle poses high.
  const auto scene = testing::load_test_scene("env1");
  ExperimentInputs in = handle_and_above_inputs();
  ExperimentOptions o = small_options(1);
  o.planners = {"ga-rrt"};
  o.runs = 6;
  const auto plain = run_experiment(scene, in, o);
  o.goal_min_measure_grade = 0.7;
  const auto screened = run_experiment(scene, in, o);
  std::size_t plain_low = 0;
  for (const auto& run : plain.planners[0].runs) plain_low += run.success() && *run.grade_measure < 0.7 ? 1 : 0;
  EXPECT_GT(plain_low, 0u);  // P(no run above the mug) = 2^-6 for a fixed seed set: checked once, it holds
  for (const auto& run : screened.planners[0].runs) {
    ASSERT_TRUE(run.success());
    ASSERT_TRUE(run.grade_measure.has_value());
    EXPECT_GE(*run.grade_measure, 0.7);
  }
  EXPECT_EQ(results_to_json(screened)["settings"]["goal_min_measure_grade"], 0.7);
  in.grade_with_measure = false;
  EXPECT_THROW(run_experiment(scene, in, o), InvalidArgument);
}

TEST(Experiment, APathThatFailsTheFineRecheckIsPlannedAgain) {
  // Motion checks 15 cm of robot displacement apart let paths graze the bridge over the mug in
  // env4; such a run is planned again (up to 3 attempts), and no run reports a solution whose path
  // fails the fine re-check.
  const auto scene = testing::load_test_scene("env4");
  ExperimentOptions o = small_options(1);
  o.planners = {"ga-rrt"};
  o.runs = 16;
  o.motion_step_m = 0.15;
  const auto r = run_experiment(scene, handle_inputs(), o);
  int retried = 0, retried_solved = 0;
  for (const RunResult& run : r.planners[0].runs) {
    EXPECT_GE(run.attempts, 1);
    EXPECT_LE(run.attempts, 3);
    if (run.success()) {
      EXPECT_TRUE(run.path_valid_fine) << run.run;
    }
    if (run.status == PlanStatus::kInvalidPath) {
      EXPECT_EQ(run.attempts, 3) << run.run;
    }
    EXPECT_LE(run.time_s, o.time_limit_s + 0.5) << run.run;
    retried += run.attempts > 1 ? 1 : 0;
    retried_solved += run.attempts > 1 && run.success() ? 1 : 0;
  }
  EXPECT_GT(retried, 0);
  EXPECT_GT(retried_solved, 0);
  const auto j = results_to_json(r);
  EXPECT_TRUE(j["runs"][0].contains("attempts"));
}

TEST(Experiment, ResultsDoNotDependOnTheThreadCount) {
  const auto scene = testing::load_test_scene("env4");
  const auto a = run_experiment(scene, handle_inputs(), small_options(1));
  const auto b = run_experiment(scene, handle_inputs(), small_options(2));
  ASSERT_EQ(a.planners.size(), b.planners.size());
  for (std::size_t p = 0; p < a.planners.size(); ++p) {
    for (std::size_t r = 0; r < a.planners[p].runs.size(); ++r) {
      const auto& x = a.planners[p].runs[r];
      const auto& y = b.planners[p].runs[r];
      EXPECT_EQ(x.seed, y.seed);
      EXPECT_EQ(x.status, y.status);
      EXPECT_EQ(x.iterations, y.iterations);
      EXPECT_EQ(x.collision_checks, y.collision_checks);
      ASSERT_EQ(x.path.size(), y.path.size());
      for (std::size_t i = 0; i < x.path.size(); ++i) EXPECT_EQ(x.path[i], y.path[i]);
    }
  }
  // Runs use distinct seeds.
  EXPECT_NE(a.planners[0].runs[0].seed, a.planners[0].runs[1].seed);
}

TEST(Experiment, AFlagThatStaysFalseChangesNothing) {
  const auto scene = testing::load_test_scene("env4");
  const auto a = run_experiment(scene, handle_inputs(), small_options(1));
  std::atomic<bool> cancel{false};
  ExperimentOptions o = small_options(1);
  o.cancel = &cancel;
  const auto b = run_experiment(scene, handle_inputs(), o);
  EXPECT_FALSE(a.cancelled);
  EXPECT_FALSE(b.cancelled);
  EXPECT_EQ(b.options.cancel, nullptr);
  for (std::size_t p = 0; p < a.planners.size(); ++p) {
    for (std::size_t r = 0; r < a.planners[p].runs.size(); ++r) {
      const auto& x = a.planners[p].runs[r];
      const auto& y = b.planners[p].runs[r];
      EXPECT_EQ(x.status, y.status);
      EXPECT_EQ(x.iterations, y.iterations);
      EXPECT_EQ(x.collision_checks, y.collision_checks);
      ASSERT_EQ(x.path.size(), y.path.size());
      for (std::size_t i = 0; i < x.path.size(); ++i) EXPECT_EQ(x.path[i], y.path[i]);
    }
  }
}

TEST(Experiment, CancelEndsTheRunInProgress) {
  // As the reviewer's Scene.plan call: a motion step of 1e-6 m makes every motion check millions
  // of states, so a run would plan for its minute and then smooth for up to another one. The flag,
  // set after 0.5 s, ends it within a second, and no further run starts.
  const auto scene = testing::load_test_scene("env5");
  const ExperimentInputs in = resolve_inputs(scene, {}, {"ga-rrt"});
  ExperimentOptions o = small_options(1);
  o.planners = {"ga-rrt"};
  o.runs = 3;
  o.time_limit_s = 60.0;
  o.motion_step_m = 1e-6;
  o.max_iterations = 1000000000;
  o.goal_min_map_grade = kDefaultGoalMinMapGrade;
  o.goal_max_map_distance = kDefaultGoalMaxMapDistance;
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  std::size_t progress_calls = 0;
  std::thread setter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_experiment(scene, in, o, [&](std::size_t, std::size_t) { ++progress_calls; });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  setter.join();
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(seconds, 2.0);
  EXPECT_EQ(progress_calls, 0u);
  EXPECT_EQ(r.options.cancel, nullptr);
}

TEST(Experiment, EnclosedObjectGivesNoGoalRuns) {
  const auto scene = testing::load_test_scene("env1", testing::kCage);
  ExperimentOptions o = small_options(1);
  o.planners = {"ga-rrt", "rrtconnect-best"};
  o.runs = 2;
  o.max_iterations = 200;
  const auto r = run_experiment(scene, handle_inputs(), o);
  for (const auto& pr : r.planners) {
    for (const auto& run : pr.runs) {
      EXPECT_EQ(run.status, PlanStatus::kNoGoal);
      EXPECT_FALSE(run.grasp_success);
      EXPECT_TRUE(run.path.empty());
    }
  }
  EXPECT_EQ(r.planners[0].runs[0].iterations, 200u);
  const auto s = summarise_runs(r.planners[0].runs).to_json();
  EXPECT_EQ(s["success_rate"].get<double>(), 0.0);
  EXPECT_EQ(s["status"]["no_goal"].get<int>(), 2);
  EXPECT_TRUE(s["nd_e"].is_null());
}

TEST(Experiment, UnreachableObjectIsBadInput) {
  std::string text = testing::scene_text("env1");
  const std::string from = "xyz: [0.85, 0.0, 0.40], rpy: [0, 0, 90]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "xyz: [3.0, 0.0, 0.40], rpy: [0, 0, 90]");
  const auto scene = scene::parse_scene(text, std::string(GARRT_DATA_DIR) + "/scenes/far.yaml");
  ExperimentOptions o = small_options(1);
  o.reachability_draws = 50;
  try {
    run_experiment(scene, handle_inputs(), o);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("object unreachable"), std::string::npos) << e.what();
  }
}

// A map in mm read as cm (every position ten times too far out): no density draw can pass map-grade
// screening, which would keep each goal's last, unscreened draw. Refused before any run, naming the
// map; the right map under the same options plans.
TEST(Experiment, MapThatNoDrawCanPassIsBadInputWhenScreening) {
  const auto scene = testing::load_test_scene("env1");
  ExperimentOptions o = small_options(1);
  o.planners = {"ga-rrt"};
  o.runs = 1;
  o.goal_min_map_grade = 0.7;
  o.goal_max_map_distance = 1.0;
  ExperimentInputs in = handle_inputs();
  EXPECT_NO_THROW(run_experiment(scene, in, o));
  for (auto& pose : in.map->poses) pose.position *= 10.0;
  try {
    run_experiment(scene, in, o);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("test_map.csv: goal screening impossible", 0), 0u) << what;
    EXPECT_NE(what.find("handle.json"), std::string::npos) << what;
  }
  o.goal_min_map_grade = 0.0;  // no screening: the thesis's method plans with any map
  EXPECT_NO_THROW(run_experiment(scene, in, o));
}

TEST(Experiment, MissingInputsAndBadOptions) {
  const auto scene = testing::load_test_scene("env1");
  ExperimentInputs none;
  EXPECT_THROW(run_experiment(scene, none, small_options(1)), InvalidArgument);
  ExperimentOptions o = small_options(1);
  o.runs = 0;
  EXPECT_THROW(run_experiment(scene, handle_inputs(), o), InvalidArgument);
  o = small_options(1);
  o.p_sample = -0.1;
  EXPECT_THROW(run_experiment(scene, handle_inputs(), o), InvalidArgument);
}

TEST(Experiment, DensityMustFitTheScene) {
  const auto scene = testing::load_test_scene("env1");
  const density::Component c(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), testing::handle_quaternion(), 5.0);
  const density::DensityDocument world{density::Mixture({c}, density::OrientationModel::kAntipodalVmf, "cm", "world")};
  EXPECT_THROW(check_density_for_scene(world, scene, "d.json"), ParseError);
  const density::DensityDocument feet{density::Mixture({c}, density::OrientationModel::kAntipodalVmf, "ft", "object")};
  EXPECT_THROW(check_density_for_scene(feet, scene, "d.json"), ParseError);
  const density::DensityDocument cup{density::Mixture({c}), {{"object", "cup"}}};
  try {
    check_density_for_scene(cup, scene, "d.json");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("'cup'"), std::string::npos);
  }
  EXPECT_NO_THROW(check_density_for_scene(density::DensityDocument{density::Mixture({c}), {{"object", "mug"}}}, scene, "d.json"));
  EXPECT_NO_THROW(check_density_for_scene(density::DensityDocument{density::Mixture({c})}, scene, "d.json"));
}

TEST(Experiment, ResultsJsonFollowsTheFormat) {
  const auto scene = testing::load_test_scene("env1");
  ExperimentOptions o = small_options(1);
  o.runs = 2;
  const auto r = run_experiment(scene, handle_inputs(), o);
  const auto j = results_to_json(r);
  EXPECT_EQ(j["format"], "garrt-plan-results");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["planner"], "ga-rrt");
  EXPECT_EQ(j["settings"]["p_sample"].get<double>(), 0.15);
  EXPECT_EQ(j["settings"]["max_iterations"].get<int>(), 20000);
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const char* key : {"seed", "status", "success", "time_s", "iterations", "collision_checks", "goal_draws", "path",
                          "length_deg", "nd_e", "nd_cb", "line_of_sight", "final_pose", "grade_map", "grade_measure",
                          "grasp_success"}) {
    EXPECT_TRUE(j["runs"][0].contains(key)) << key;
  }
  const auto& run = j["runs"][0];
  EXPECT_EQ(run["status"], "exact_solution");
  for (const char* key : {"drawn", "ik_solved", "valid"}) EXPECT_TRUE(run["goal_draws"].contains(key)) << key;
  // Paths in degrees: the start is [0, 0, 0, 0, -90, 0].
  EXPECT_NEAR(run["path"][0][4].get<double>(), -90.0, 1e-9);
  EXPECT_EQ(run["final_pose"]["orientation"].size(), 4u);
  EXPECT_GE(run["final_pose"]["orientation"][0].get<double>(), 0.0);  // w ≥ 0
  EXPECT_EQ(j["summary"]["success_rate"].get<double>(), 1.0);
  EXPECT_EQ(j["summary"]["grasp_success_rate"].get<double>(), 1.0);
  EXPECT_TRUE(j["summary"]["time_s"].contains("median"));
  ASSERT_EQ(j["baselines"].size(), 2u);
  EXPECT_EQ(j["baselines"][0]["planner"], "rrtconnect-density");
  EXPECT_EQ(j["baselines"][1]["planner"], "rrtconnect-best");
  EXPECT_EQ(j["baselines"][1]["runs"].size(), 2u);

  const auto path = std::filesystem::temp_directory_path() / ("garrt_test_results_" + std::to_string(::getpid()) + ".json");
  write_results(path, r);
  EXPECT_EQ(nlohmann::json::parse(io::read_text_file(path))["runs"].size(), 2u);
  std::filesystem::remove(path);
}

TEST(Summary, MediansAndRates) {
  std::vector<RunResult> runs(3);
  runs[0].status = PlanStatus::kExactSolution;
  runs[0].time_s = 1.0;
  runs[0].grasp_success = true;
  runs[0].metrics.line_of_sight = true;
  runs[1].status = PlanStatus::kExactSolution;
  runs[1].time_s = 3.0;
  runs[1].metrics.nd_e = 0.5;
  runs[2].status = PlanStatus::kTimeout;
  runs[2].time_s = 10.0;
  const RunSummary summary = summarise_runs(runs);
  EXPECT_EQ(summary.runs, 3u);
  EXPECT_EQ(summary.solved, 2u);
  EXPECT_NEAR(summary.success_rate.value(), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(summary.grasp_success_rate_of_solved.value(), 0.5, 1e-15);
  EXPECT_EQ(summary.time_s.value().median, 3.0);
  EXPECT_EQ(summary.status.at("timeout"), 1u);
  EXPECT_EQ(summary.status.at("exact_solution"), 2u);
  EXPECT_FALSE(summary.grade_map.has_value());
  const auto s = summary.to_json();
  EXPECT_TRUE(s["grade_map"].is_null());
  EXPECT_EQ(s["solved"].get<int>(), 2);
  EXPECT_NEAR(s["success_rate"].get<double>(), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(s["grasp_success_rate"].get<double>(), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(s["line_of_sight_rate"].get<double>(), 0.5, 1e-15);
  EXPECT_EQ(s["time_s"]["median"].get<double>(), 3.0);
  EXPECT_EQ(s["time_s"]["max"].get<double>(), 10.0);
  EXPECT_EQ(s["nd_e"]["median"].get<double>(), 0.25);  // over solved runs: 0 and 0.5
  EXPECT_EQ(s["nd_e_not_line_of_sight"]["n"].get<int>(), 1);
  EXPECT_EQ(s["status"]["timeout"].get<int>(), 1);
}

}  // namespace
}  // namespace garrt::planning
