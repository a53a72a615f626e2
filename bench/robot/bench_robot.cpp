// Micro-benchmarks of robot kinematics and collision checking (docs/benchmarks.md records them).
//   build/bench/robot/bench_robot --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Every benchmark cycles through 1024 precomputed inputs, so that no single easy case dominates.
// The counter "allocs" is the number of heap allocations per call (operator new is counted below).

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <variant>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "garrt/robot/inverse_kinematics.hpp"
#include "garrt/robot/numerical_ik.hpp"
#include "garrt/robot/opw_kinematics.hpp"
#include "garrt/robot/robot_model.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/shape/mesh_file.hpp"
#include "garrt/shape/shape.hpp"
#include "garrt/scene/sphere_checker.hpp"
#include "garrt/scene/scene.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

// GCC sees operator delete's std::free inlined next to calls of the replaced operator new and
// cannot tell that the latter allocates with std::malloc: the pair is consistent.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

// Counting replacements of the global allocation functions (the benchmark's own allocations happen
// outside the timed loops).
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr std::size_t kInputs = 1024;

const garrt::robot::RobotModel& up6() {
  static const garrt::robot::RobotModel m = garrt::robot::RobotModel::load(std::string(GARRT_DATA_DIR) + "/robots/up6/up6.urdf");
  return m;
}

std::vector<Eigen::VectorXd> random_configurations(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (std::size_t k = 0; k < kInputs; ++k) {
    Eigen::VectorXd q(6);
    for (std::size_t i = 0; i < 6; ++i) {
      std::uniform_real_distribution<double> u(up6().active_joint(i).lower, up6().active_joint(i).upper);
      q[static_cast<Eigen::Index>(i)] = u(rng);
    }
    out.push_back(q);
  }
  return out;
}

void report_allocations(benchmark::State& state, std::size_t before) {
  state.counters["allocs"] =
      benchmark::Counter(static_cast<double>(g_allocations.load() - before), benchmark::Counter::kAvgIterations);
}

void BM_OpwSolve(benchmark::State& state) {
  const auto opw = *garrt::robot::OpwKinematics::from_model(up6());
  std::vector<Eigen::Isometry3d> targets;
  for (const auto& q : random_configurations(1)) targets.push_back(up6().tip_pose(q));
  garrt::robot::IkSolutions sols;
  std::size_t i = 0, found = 0;
  const std::size_t before = g_allocations.load();
  for (auto _ : state) {
    found += opw.solve(targets[i++ % kInputs], sols);
    benchmark::DoNotOptimize(sols);
  }
  report_allocations(state, before);
  state.counters["solutions"] = benchmark::Counter(static_cast<double>(found), benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OpwSolve);

/// The UP6 with one joint frame turned by 5e-6 rad (as π/2 rounded in a URDF turns it): nearly OPW,
/// so InverseKinematics solves the ideal arm and refines each solution on the exact chain.
const garrt::robot::InverseKinematics& nearly_opw_up6() {
  static const garrt::robot::InverseKinematics ik = [] {
    std::ifstream in(std::string(GARRT_DATA_DIR) + "/robots/up6/up6.urdf");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string joint = "<origin xyz=\"0.15 0 0.45\" rpy=\"0 0 0\"/>";
    const std::size_t at = text.find(joint);
    if (at == std::string::npos) std::abort();
    text.replace(at, joint.size(), "<origin xyz=\"0.15 0 0.45\" rpy=\"0.000005 0 0\"/>");
    return garrt::robot::InverseKinematics(garrt::robot::RobotModel::parse(text, "up6_nearly_opw.urdf"));
  }();
  return ik;
}

/// Refined IK of the nearly OPW UP6: all solutions of a pose; arg 0: random configurations, arg k > 0:
/// their wrists set to q5 = 10^-k (nearly singular: the wrist is seeded on the exact chain).
void BM_RefinedIk(benchmark::State& state) {
  const auto& ik = nearly_opw_up6();
  if (!ik.refined()) std::abort();
  std::vector<Eigen::Isometry3d> targets;
  for (auto q : random_configurations(5)) {
    if (state.range(0) > 0) q[4] = std::pow(10.0, -static_cast<double>(state.range(0)));
    targets.push_back(ik.model().tip_pose(q));
  }
  garrt::robot::IkSolutions sols;
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    found += ik.solve(targets[i++ % kInputs], sols);
    benchmark::DoNotOptimize(sols);
  }
  state.counters["solutions"] = benchmark::Counter(static_cast<double>(found), benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RefinedIk)->ArgName("minus_log10_q5")->Arg(0)->Arg(2)->Arg(3)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMicrosecond);

void BM_ForwardKinematicsAllLinks(benchmark::State& state) {
  const auto qs = random_configurations(2);
  std::vector<Eigen::Isometry3d> poses;
  up6().forward_kinematics(qs[0], poses);
  std::size_t i = 0;
  const std::size_t before = g_allocations.load();
  for (auto _ : state) {
    up6().forward_kinematics(qs[i++ % kInputs], poses);
    benchmark::DoNotOptimize(poses.data());
  }
  report_allocations(state, before);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ForwardKinematicsAllLinks);

void BM_NumericalIk(benchmark::State& state) {
  const auto qs = random_configurations(3);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<Eigen::VectorXd> seeds;
  for (const auto& q : qs) {
    Eigen::VectorXd s = q;
    for (Eigen::Index k = 0; k < 6; ++k) s[k] += noise(rng);
    seeds.push_back(s);
  }
  std::size_t i = 0, converged = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kInputs;
    converged += garrt::robot::solve_numerical_ik(up6(), up6().tip_pose(qs[k]), seeds[k]).converged;
  }
  state.counters["converged"] = benchmark::Counter(static_cast<double>(converged), benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NumericalIk);

/// The UR5-like arm's IK front end (multi-start damped least squares, no OPW): all it returns for a
/// reachable TCP pose (FK of a configuration uniform within the limits).
void BM_Ur5MultiStartIk(benchmark::State& state) {
  const garrt::robot::InverseKinematics ik(
      garrt::robot::RobotModel::load(std::string(GARRT_DATA_DIR) + "/robots/ur5/ur5.urdf"));
  std::mt19937_64 rng(6);
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t k = 0; k < kInputs; ++k) {
    Eigen::VectorXd q(6);
    for (std::size_t j = 0; j < 6; ++j) {
      std::uniform_real_distribution<double> u(ik.model().active_joint(j).lower, ik.model().active_joint(j).upper);
      q[static_cast<Eigen::Index>(j)] = u(rng);
    }
    poses.push_back(ik.model().tip_pose(q));
  }
  garrt::robot::IkSolutions out;
  std::size_t i = 0, solutions = 0, solved = 0;
  for (auto _ : state) {
    const std::size_t n = ik.solve(poses[i++ % kInputs], out);
    solutions += n;
    solved += n > 0;
  }
  state.counters["solutions"] = benchmark::Counter(static_cast<double>(solutions), benchmark::Counter::kAvgIterations);
  state.counters["solved"] = benchmark::Counter(static_cast<double>(solved), benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Ur5MultiStartIk);

/// Collision check per state in scene envN; range(1) = 1 keeps only collision-free states.
void BM_CollisionCheck(benchmark::State& state) {
  const auto scene = garrt::scene::load_scene(std::string(GARRT_DATA_DIR) + "/scenes/env" + std::to_string(state.range(0)) + ".yaml");
  garrt::scene::CollisionWorld world(scene);
  std::vector<Eigen::VectorXd> qs;
  for (const auto& q : random_configurations(5)) {
    if (state.range(1) == 0 || !world.in_collision(q)) qs.push_back(q);
  }
  std::size_t i = 0, hits = 0;
  const std::size_t before = g_allocations.load();
  for (auto _ : state) hits += world.in_collision(qs[i++ % qs.size()]);
  report_allocations(state, before);
  state.counters["in_collision"] = benchmark::Counter(static_cast<double>(hits), benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(qs.size()) + " states");
}
BENCHMARK(BM_CollisionCheck)->ArgNames({"env", "free_only"})->Args({1, 0})->Args({1, 1})->Args({3, 0})->Args({3, 1})->Args({5, 0})->Args({5, 1});

/// env1 with a 10,000-triangle mesh obstacle (a 2500-gon prism, radius 6 cm, 50 cm tall, beside the
/// mug, written as binary STL) — the mesh-obstacle cost the mesh issue asks for.
garrt::scene::Scene env1_with_mesh_post() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("garrt_bench_mesh_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const garrt::shape::TriangleMesh post = garrt::shape::tessellate(garrt::shape::Cylinder{0.06, 0.5}, 2500);
  {
    std::ofstream os(dir / "post.stl", std::ios::binary);
    garrt::shape::write_mesh(os, {{"post", post}}, garrt::shape::MeshFormat::kStlBinary);
  }
  std::ifstream in(std::string(GARRT_DATA_DIR) + "/scenes/env1.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t at = text.find("../"); at != std::string::npos; at = text.find("../", at)) {
    text.replace(at, 3, std::string(GARRT_DATA_DIR) + "/");
  }
  text += "  - { name: post, mesh: " + (dir / "post.stl").string() + ", pose: { xyz: [0.85, 0.25, 0.65] } }\n";
  std::ofstream(dir / "env1_post.yaml") << text;
  auto scene = garrt::scene::load_scene(dir / "env1_post.yaml");
  fs::remove_all(dir);
  return scene;
}

/// Collision check per random state against env1 plus the 10,000-triangle post: range(0) = 0 FCL
/// alone, 1 the sphere broad phase first (FCL for the undecided).
void BM_CollisionCheckMeshObstacle(benchmark::State& state) {
  const auto scene = env1_with_mesh_post();
  garrt::scene::CollisionWorld world(scene);
  garrt::scene::SphereChecker checker(world);
  const auto qs = random_configurations(5);
  std::size_t i = 0, hits = 0, fcl = 0;
  for (auto _ : state) {
    const auto& q = qs[i++ % qs.size()];
    hits += state.range(0) == 0 ? world.in_collision(q) : garrt::scene::in_collision_broad_first(checker, world, q, &fcl);
  }
  state.counters["in_collision"] = benchmark::Counter(static_cast<double>(hits), benchmark::Counter::kAvgIterations);
  state.counters["to_fcl"] = benchmark::Counter(state.range(0) == 0 ? static_cast<double>(state.iterations()) : static_cast<double>(fcl),
                                                benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
  const auto* mesh = std::get_if<garrt::shape::TriangleMesh>(&scene.obstacles.back().shape.geometry);
  state.SetLabel(std::to_string(mesh != nullptr ? mesh->triangles.size() : 0) + " triangles in the post");
}
BENCHMARK(BM_CollisionCheckMeshObstacle)->ArgName("broad_phase")->Arg(0)->Arg(1);

garrt::scene::Scene bench_scene(std::int64_t env) {
  return garrt::scene::load_scene(std::string(GARRT_DATA_DIR) + "/scenes/env" + std::to_string(env) + ".yaml");
}

/// The states of short motions (8 states 1 cm of robot motion apart, as the planner checks them) from
/// random configurations, as columns of 6 × 8 blocks.
std::vector<Eigen::MatrixXd> motion_batches(std::uint64_t seed) {
  std::vector<Eigen::MatrixXd> out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> dir(0.0, 1.0);
  for (const auto& q : random_configurations(seed)) {
    Eigen::VectorXd d(6);
    for (Eigen::Index k = 0; k < 6; ++k) d[k] = dir(rng);
    d *= 0.01 / d.norm();  // ~0.6 deg per step
    Eigen::MatrixXd b(6, garrt::scene::SphereChecker::kBatch);
    for (Eigen::Index k = 0; k < b.cols(); ++k) b.col(k) = q + static_cast<double>(k) * d;
    out.push_back(b);
  }
  return out;
}

/// The sphere broad phase alone, one state per call (its verdict, no FCL).
void BM_BroadPhaseState(benchmark::State& state) {
  const auto scene = bench_scene(state.range(0));
  garrt::scene::CollisionWorld world(scene);
  garrt::scene::SphereChecker checker(world);
  const auto qs = random_configurations(5);
  std::size_t i = 0, undecided = 0;
  for (auto _ : state) undecided += checker.classify(qs[i++ % qs.size()]) == garrt::scene::BroadVerdict::kUnknown;
  state.counters["to_fcl"] = benchmark::Counter(static_cast<double>(undecided), benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BroadPhaseState)->ArgName("env")->Arg(1)->Arg(4)->Arg(5);

/// A batch of 8 states of a motion per call: range(1) = 0 the broad phase alone, 1 broad phase and FCL
/// for the undecided states on their undecided pairs (the planner's answer), 2 FCL for every state.
/// Items = states.
void BM_MotionBatch(benchmark::State& state) {
  const auto scene = bench_scene(state.range(0));
  garrt::scene::CollisionWorld world(scene);
  garrt::scene::SphereChecker checker(world);
  const auto batches = motion_batches(7);
  std::array<garrt::scene::BroadVerdict, garrt::scene::SphereChecker::kBatch> v{};
  std::size_t i = 0, hits = 0, fcl = 0;
  for (auto _ : state) {
    const Eigen::MatrixXd& b = batches[i++ % batches.size()];
    if (state.range(1) == 2) {
      for (Eigen::Index k = 0; k < b.cols(); ++k) hits += world.in_collision(b.col(k));
      continue;
    }
    checker.classify(b, v.data());
    for (Eigen::Index k = 0; k < b.cols() && state.range(1) == 1; ++k) {
      const auto vk = v[static_cast<std::size_t>(k)];
      fcl += vk == garrt::scene::BroadVerdict::kUnknown;
      hits += vk == garrt::scene::BroadVerdict::kCollision ||
              (vk == garrt::scene::BroadVerdict::kUnknown && garrt::scene::fcl_undecided(checker, world, static_cast<std::size_t>(k), b.col(k)));
    }
  }
  const double states = static_cast<double>(state.iterations()) * garrt::scene::SphereChecker::kBatch;
  state.counters["in_collision"] = benchmark::Counter(static_cast<double>(hits) / states);
  state.counters["to_fcl"] = benchmark::Counter(static_cast<double>(fcl) / states);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(garrt::scene::SphereChecker::kBatch));
}
BENCHMARK(BM_MotionBatch)->ArgNames({"env", "mode"})->ArgsProduct({{1, 4, 5}, {0, 1, 2}});

/// Joint boxes, as motion checks use them: per call 8 spans of 8 states 1 cm of joint motion apart
/// (the motion_batches() directions), each lane the box around a span's middle state that holds
/// the span. Items = the 64 states the boxes cover; `free` = the share of boxes cleared whole.
void BM_MotionSpans(benchmark::State& state) {
  const auto scene = bench_scene(state.range(0));
  garrt::scene::CollisionWorld world(scene);
  garrt::scene::SphereChecker checker(world);
  constexpr Eigen::Index kB = garrt::scene::SphereChecker::kBatch;
  std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> spans;
  for (const Eigen::MatrixXd& b : motion_batches(7)) {
    const Eigen::VectorXd step = b.col(1) - b.col(0);
    Eigen::MatrixXd centres(6, kB), half(6, kB);
    for (Eigen::Index k = 0; k < kB; ++k) {
      centres.col(k) = b.col(0) + static_cast<double>(8 * k + 4) * step;  // states 8k … 8k + 7
      half.col(k) = 4.0 * step.cwiseAbs();
    }
    spans.emplace_back(centres, half);
  }
  std::array<garrt::scene::BroadVerdict, garrt::scene::SphereChecker::kBatch> v{};
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    const auto& [centres, half] = spans[i++ % spans.size()];
    checker.classify(centres, half, v.data());
    for (const auto vk : v) free += vk == garrt::scene::BroadVerdict::kFree;
  }
  state.counters["free"] = benchmark::Counter(static_cast<double>(free) / (static_cast<double>(state.iterations()) * kB));
  state.SetItemsProcessed(state.iterations() * kB * 8);
}
BENCHMARK(BM_MotionSpans)->ArgName("env")->Arg(1)->Arg(4)->Arg(5);

void BM_Clearance(benchmark::State& state) {
  const auto scene = garrt::scene::load_scene(std::string(GARRT_DATA_DIR) + "/scenes/env" + std::to_string(state.range(0)) + ".yaml");
  garrt::scene::CollisionWorld world(scene);
  std::vector<Eigen::VectorXd> qs;
  for (const auto& q : random_configurations(6)) {
    if (!world.in_collision(q)) qs.push_back(q);
  }
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) sum += world.clearance(qs[i++ % qs.size()]);
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Clearance)->ArgName("env")->Arg(1)->Arg(5);

}  // namespace

BENCHMARK_MAIN();
