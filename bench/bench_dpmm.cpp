// Micro-benchmark of the Gibbs sampler's hot loop: the assignment sweep.
//   build/bench/bench_dpmm --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Throughput is counted in point × candidate evaluations (candidates = occupied + auxiliary).

#include <benchmark/benchmark.h>

#include "garrt/density/density_json.hpp"
#include "garrt/density/sampling.hpp"
#include "garrt/dpmm/gibbs.hpp"

namespace {

void BM_AssignmentSweep(benchmark::State& state) {
  const auto m = garrt::density::read_density(std::string(GARRT_DATA_DIR) + "/synthetic/validation.json").mixture;
  garrt::density::SampleOptions so;
  so.count = static_cast<std::size_t>(state.range(0));
  std::vector<garrt::geometry::Pose> poses;
  for (const auto& s : garrt::density::sample_poses(m, so).samples) poses.push_back(s.pose);
  garrt::dpmm::FitOptions opt;
  opt.combine = state.range(1) ? garrt::dpmm::Combine::kThesis : garrt::dpmm::Combine::kProduct;
  const auto data = garrt::dpmm::make_fit_data(poses, opt.orientation_model);
  const garrt::dpmm::KappaPrior prior(opt.kappa_prior_a, opt.kappa_prior_b);
  garrt::dpmm::GibbsSampler sampler(data, opt, prior);
  sampler.initialize();
  auto g = garrt::stats::make_engine(1);
  for (int i = 0; i < 50; ++i) sampler.iterate(g);  // settle at K ≈ 3
  double evaluations = 0.0;
  for (auto _ : state) {
    evaluations += static_cast<double>(data.size()) * (sampler.state().k() + opt.auxiliary);
    sampler.sweep_assignments(g);
  }
  state.counters["evaluations_per_s"] = benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
  state.counters["K"] = sampler.state().k();
}
BENCHMARK(BM_AssignmentSweep)->Args({1500, 0})->Args({1500, 1})->Args({100000, 0})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
