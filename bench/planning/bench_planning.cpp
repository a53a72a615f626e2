// One GA-RRT plan (planning only, no smoothing) in env1 and env4 (docs/benchmarks.md records them).
//   build/bench/planning/bench_planning --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Each iteration plans with the next seed (1, 2, 3, …), so the time is an average over runs, not
// one lucky draw. The density is data/objects/mug/density.json when it exists, else a one-component
// handle-grasp density built here (the label says which). Counters: iterations and collision checks
// per plan, and the fraction of plans solved.

#include <benchmark/benchmark.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "garrt/density/density_json.hpp"
#include "garrt/planning/density_goal_region.hpp"
#include "garrt/planning/ga_rrt.hpp"
#include "garrt/planning/planning_context.hpp"
#include "garrt/scene/scene.hpp"

namespace {

namespace ob = ompl::base;

std::pair<garrt::density::Mixture, std::string> bench_density() {
  const std::filesystem::path p = std::string(GARRT_DATA_DIR) + "/objects/mug/density.json";
  if (std::filesystem::exists(p)) return {garrt::density::read_density(p).mixture, "density.json"};
  Eigen::Matrix3d r0;
  r0 << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(-M_PI / 6.0, Eigen::Vector3d::UnitY()).toRotationMatrix() * r0;
  const garrt::density::Component c(1.0, Eigen::Vector3d(6.9, 0.0, 5.0), Eigen::Matrix3d::Identity() * 0.04,
                                    garrt::geometry::from_rotation_matrix(r), 200.0);
  return {garrt::density::Mixture({c}), "handle-grasp density"};
}

void plan(benchmark::State& state, const std::string& env) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto scene = garrt::scene::load_scene(std::string(GARRT_DATA_DIR) + "/scenes/" + env + ".yaml");
  const auto [mixture, label] = bench_density();
  garrt::planning::PlanningContext ctx(scene);
  const auto& si = ctx.space_information();
  auto region = std::make_shared<garrt::planning::DensityGoalRegion>(ctx, mixture);
  std::uint64_t seed = 0;
  double iterations = 0, checks = 0, solved = 0;
  for (auto _ : state) {
    ++seed;
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si->getStateSpace());
    garrt::planning::PlanningContext::to_state(scene.start, start.get());
    pdef->addStartState(start);
    region->set_seed(seed);
    pdef->setGoal(region);
    garrt::planning::GaRrt planner(si, {}, seed);
    planner.setProblemDefinition(pdef);
    planner.setup();
    const std::size_t c0 = ctx.collision_checks();
    planner.solve(ob::timedPlannerTerminationCondition(10.0));
    checks += static_cast<double>(ctx.collision_checks() - c0);
    iterations += static_cast<double>(planner.iterations());
    solved += planner.status() == garrt::planning::PlanStatus::kExactSolution ? 1.0 : 0.0;
    benchmark::DoNotOptimize(planner.solution().data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["iterations"] = iterations / n;
  state.counters["collision_checks"] = checks / n;
  state.counters["solved"] = solved / n;
  state.SetLabel(label);
}

void BM_GaRrtPlanEnv1(benchmark::State& state) { plan(state, "env1"); }
void BM_GaRrtPlanEnv4(benchmark::State& state) { plan(state, "env4"); }

}  // namespace

BENCHMARK(BM_GaRrtPlanEnv1)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_GaRrtPlanEnv4)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();
