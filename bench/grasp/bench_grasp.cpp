// GraspQuality::grade over a fixed set of candidate poses with mixed outcomes (collisions, misses,
// good and poor grasps of every type): the standard map's candidates, and the map's generation.
//
//   ninja -C build bench_grasp && build/bench/grasp/bench_grasp

#include <benchmark/benchmark.h>

#include <vector>

#include "garrt/grasp/graspmap.hpp"

namespace {

const garrt::grasp::GraspQuality& measure() {
  static const garrt::grasp::GraspQuality q(garrt::grasp::read_mug(GARRT_DATA_DIR "/objects/mug/mug.yaml"),
                                            garrt::grasp::read_gripper(GARRT_DATA_DIR "/robots/up6/gripper.yaml"));
  return q;
}

// The candidates of the standard map (default GraspMapOptions, seed 1).
const std::vector<Eigen::Isometry3d>& candidates() {
  static const std::vector<Eigen::Isometry3d> poses =
      garrt::grasp::graspmap_candidates(measure().mug(), garrt::grasp::GraspMapOptions{});
  return poses;
}

void BM_GradeMapCandidates(benchmark::State& state) {
  const auto& poses = candidates();
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += measure().quality(poses[i]);
    if (++i == poses.size()) i = 0;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GradeMapCandidates);

// Only the candidates that pass the open-gripper check (the expensive path: closing both pads).
void BM_GradeCollisionFreeCandidates(benchmark::State& state) {
  static const std::vector<Eigen::Isometry3d> poses = [] {
    std::vector<Eigen::Isometry3d> out;
    for (const auto& p : candidates()) {
      if (measure().grade(p).reason.find("collides") == std::string::npos) out.push_back(p);
    }
    return out;
  }();
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += measure().quality(poses[i]);
    if (++i == poses.size()) i = 0;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
  state.counters["poses"] = static_cast<double>(poses.size());
}
BENCHMARK(BM_GradeCollisionFreeCandidates);

void BM_GenerateStandardMap(benchmark::State& state) {
  garrt::grasp::GraspMapOptions o;
  o.threads = 1;
  std::size_t n = 0;
  for (auto _ : state) {
    const auto entries = garrt::grasp::generate_graspmap(measure(), o);
    n = entries.size();
    benchmark::DoNotOptimize(entries.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_GenerateStandardMap)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
