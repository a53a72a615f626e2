// Grade look-up on a graspability map: GradeLookup::nearest on a 20,000-entry map of random poses
// (positions in a 20 cm cube, uniform orientations), queries near the map (an entry moved by up to
// ±0.5 cm per axis and turned by up to 10°) and anywhere in the cube; and the time to build the tree.
// Target (issue 5): ≥ 1 million queries/s on one core.

#include <benchmark/benchmark.h>

#include <vector>

#include "garrt/grasp/grade_lookup.hpp"
#include "garrt/stats/random.hpp"

namespace {

using garrt::geometry::Pose;
using garrt::grasp::GradeLookup;

constexpr std::size_t kMapSize = 20000;
constexpr std::size_t kQueries = 1 << 14;

Pose random_pose(garrt::stats::Engine& g) {
  Pose p;
  for (int k = 0; k < 3; ++k) p.position[k] = garrt::stats::uniform(g, -10.0, 10.0);
  garrt::stats::standard_normals(g, p.orientation, 4);
  p.orientation.normalize();
  return p;
}

struct Map {
  std::vector<Pose> poses;
  std::vector<double> quality;
};

const Map& map() {
  static const Map m = [] {
    auto g = garrt::stats::make_engine(1);
    Map out;
    for (std::size_t i = 0; i < kMapSize; ++i) {
      out.poses.push_back(random_pose(g));
      out.quality.push_back(garrt::stats::uniform01(g));
    }
    return out;
  }();
  return m;
}

std::vector<Pose> near_queries() {
  auto g = garrt::stats::make_engine(2);
  constexpr double kMaxAngle = 10.0 * 3.14159265358979323846 / 180.0;
  std::vector<Pose> q;
  for (std::size_t i = 0; i < kQueries; ++i) {
    Pose p = map().poses[garrt::stats::uniform_index(g, kMapSize)];
    for (int k = 0; k < 3; ++k) p.position[k] += garrt::stats::uniform(g, -0.5, 0.5);
    Eigen::Vector3d axis;
    garrt::stats::standard_normals(g, axis, 3);
    p.orientation = garrt::geometry::multiply(
        p.orientation, garrt::geometry::from_axis_angle(axis, garrt::stats::uniform(g, 0.0, kMaxAngle)));
    q.push_back(p);
  }
  return q;
}

std::vector<Pose> uniform_queries() {
  auto g = garrt::stats::make_engine(3);
  std::vector<Pose> q;
  for (std::size_t i = 0; i < kQueries; ++i) q.push_back(random_pose(g));
  return q;
}

void run_queries(benchmark::State& state, const GradeLookup& lookup, const std::vector<Pose>& queries,
                 bool linear) {
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const auto m = linear ? lookup.nearest_linear(queries[i]) : lookup.nearest(queries[i]);
    sum += m.distance;
    i = (i + 1) & (kQueries - 1);
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_LookupNearest_NearMap(benchmark::State& state) {
  const GradeLookup lookup(map().poses, map().quality);
  const auto queries = near_queries();
  run_queries(state, lookup, queries, false);
}
BENCHMARK(BM_LookupNearest_NearMap);

void BM_LookupNearest_Uniform(benchmark::State& state) {
  const GradeLookup lookup(map().poses, map().quality);
  const auto queries = uniform_queries();
  run_queries(state, lookup, queries, false);
}
BENCHMARK(BM_LookupNearest_Uniform);

void BM_LookupLinearScan(benchmark::State& state) {
  const GradeLookup lookup(map().poses, map().quality);
  const auto queries = near_queries();
  run_queries(state, lookup, queries, true);
}
BENCHMARK(BM_LookupLinearScan);

void BM_LookupBuild(benchmark::State& state) {
  const Map& m = map();
  for (auto _ : state) {
    GradeLookup lookup(m.poses, m.quality);
    benchmark::DoNotOptimize(lookup.size());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kMapSize));
}
BENCHMARK(BM_LookupBuild)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
