// Micro-benchmarks of the statistical kernels (docs/benchmarks.md records the results).
//   build/bench/bench_stats --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/stats/bessel.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/von_mises_fisher.hpp"

namespace {

void BM_LogC4(benchmark::State& state) {
  const double kappa = static_cast<double>(state.range(0));
  double k = kappa, s = 0.0;
  for (auto _ : state) {
    s += garrt::stats::log_vmf_normalizer(4, k);
    benchmark::DoNotOptimize(k);
  }
  benchmark::DoNotOptimize(s);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LogC4)->Arg(1)->Arg(20)->Arg(200)->Arg(10000)->Arg(1000000);

void BM_VmfSample4(benchmark::State& state) {
  const double kappa = static_cast<double>(state.range(0));
  const garrt::stats::VonMisesFisher<4> vmf(Eigen::Vector4d(0.462, 0.191, -0.845, -0.191), kappa);
  garrt::stats::Engine g(1);
  Eigen::Vector4d acc = Eigen::Vector4d::Zero();
  for (auto _ : state) acc += vmf.sample(g);
  benchmark::DoNotOptimize(acc);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VmfSample4)->Arg(1)->Arg(200)->Arg(10000);

struct Points {
  std::vector<Eigen::Vector3d> y;
  std::vector<Eigen::Vector4d> q;
  explicit Points(int n) {
    garrt::stats::Engine g(2);
    for (int i = 0; i < n; ++i) {
      y.emplace_back(garrt::stats::standard_normal(g), garrt::stats::standard_normal(g), garrt::stats::standard_normal(g));
      q.push_back(Eigen::Vector4d(garrt::stats::standard_normal(g), garrt::stats::standard_normal(g),
                                  garrt::stats::standard_normal(g), garrt::stats::standard_normal(g))
                      .normalized());
    }
  }
};

// One Gaussian × vMF log kernel: −½(y−μ)ᵀΣ⁻¹(y−μ) + κ mᵀq (plain) or + log cosh(κ mᵀq) (antipodal).
template <bool kAntipodal>
void BM_GaussianVmfLogKernel(benchmark::State& state) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Constant(0.1);
  cov.diagonal().setConstant(1.0);
  const garrt::stats::MultivariateNormal<3> gauss(Eigen::Vector3d(0.1, 0.2, 0.3), cov);
  const garrt::stats::VonMisesFisher<4> vmf(Eigen::Vector4d(0, 0.707, 0.707, 0), 200.0);
  const Points pts(1024);
  double s = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 1024; ++i) {
      const double t = vmf.log_kernel(pts.q[i]);
      s += gauss.log_kernel(pts.y[i]) + (kAntipodal ? garrt::stats::log_cosh(t) : t);
    }
  }
  benchmark::DoNotOptimize(s);
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(BM_GaussianVmfLogKernel<false>)->Name("BM_GaussianVmfLogKernel/vmf");
BENCHMARK(BM_GaussianVmfLogKernel<true>)->Name("BM_GaussianVmfLogKernel/antipodal");

void BM_MixtureLogPdf3(benchmark::State& state) {
  using garrt::density::Component;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Constant(0.1);
  cov.diagonal().setConstant(1.0);
  const garrt::density::Mixture m({Component(1, Eigen::Vector3d(0, 0, 0), cov, Eigen::Vector4d(0, 1, 0, 0), 200),
                                   Component(1, Eigen::Vector3d(1, 1, 1), cov, Eigen::Vector4d(1, 0, 0, 0), 50),
                                   Component(1, Eigen::Vector3d(2, 0, 1), cov, Eigen::Vector4d(0, 0, 1, 0), 20)});
  const Points pts(1024);
  double s = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 1024; ++i) s += m.log_pdf(pts.y[i], pts.q[i]);
  }
  benchmark::DoNotOptimize(s);
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(BM_MixtureLogPdf3);

}  // namespace

BENCHMARK_MAIN();
