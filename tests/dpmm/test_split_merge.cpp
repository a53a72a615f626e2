// The split–merge chain (chain.hpp, split_merge.cpp, proposal.cpp): every new move keeps the
// posterior invariant, its proposal densities are what its sampler draws, its allocation
// probability is what a direct computation gives, and the chain does not depend on the thread
// count or on the signs of the input quaternions.

#include "garrt/dpmm/chain.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>
#include <type_traits>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/density/sampling.hpp"
#include "garrt/dpmm/fit.hpp"
#include "garrt/stats/wishart.hpp"
#include "stat_test_util.hpp"

namespace {

using garrt::dpmm::Chain;
using garrt::dpmm::FitData;
using garrt::dpmm::FitOptions;
using garrt::dpmm::GibbsSampler;
using garrt::dpmm::KappaPrior;
using garrt::geometry::Pose;

std::vector<Pose> sample(const std::string& spec, std::size_t n, std::uint64_t seed) {
  const auto m = garrt::density::read_density(std::string(GARRT_DATA_DIR) + "/synthetic/" + spec + ".json").mixture;
  garrt::density::SampleOptions so;
  so.count = n;
  so.seed = seed;
  std::vector<Pose> p;
  for (const auto& s : garrt::density::sample_poses(m, so).samples) p.push_back(s.pose);
  return p;
}

/// Five poses in two loose groups, so that the posterior spreads over many partitions.
std::vector<Pose> tiny() {
  auto q = [](double w, double x, double y, double z) { return Eigen::Vector4d(w, x, y, z).normalized(); };
  return {{Eigen::Vector3d(0.0, 0.0, 0.0), q(1.0, 0.1, 0.0, 0.0)},
          {Eigen::Vector3d(0.6, 0.2, 0.0), q(1.0, -0.1, 0.1, 0.0)},
          {Eigen::Vector3d(1.3, 0.9, 0.4), q(0.8, 0.5, 0.1, 0.1)},
          {Eigen::Vector3d(2.4, 0.1, 0.3), q(0.7, 0.7, 0.0, 0.1)},
          {Eigen::Vector3d(2.9, 0.5, 0.0), q(0.6, 0.8, -0.1, 0.0)}};
}

/// The partition as a number: labels renamed by first occurrence, read as base-n digits.
int partition_code(const std::vector<std::int32_t>& assign) {
  std::map<std::int32_t, int> name;
  int code = 0;
  for (std::int32_t a : assign) {
    const auto it = name.try_emplace(a, static_cast<int>(name.size())).first;
    code = code * static_cast<int>(assign.size()) + it->second;
  }
  return code;
}

/// Counts of the final partition of `replicates` independent chains of `iterations` steps each
/// (iid draws once every chain has mixed), hyperparameters held at their start values.
template <class Step>
std::vector<double> partition_counts(int replicates, int iterations, std::uint64_t seed, Step step) {
  std::map<int, double> counts;
  for (int r = 0; r < replicates; ++r) {
    garrt::stats::Engine g = garrt::stats::make_engine(seed, static_cast<std::uint64_t>(r));
    counts[step(g, iterations)] += 1.0;
  }
  std::vector<double> out(3125, 0.0);  // 5⁵ codes
  for (const auto& [code, c] : counts) out[static_cast<std::size_t>(code)] = c;
  return out;
}

/// The tiny data set under the thesis's prior of the mean orientations, vMF(m₀, t), whose terms
/// every ratio must then carry (and under which the single-site reference mixes within
/// kIterations), or under the uniform prior (the default; TinyUniform).
struct Tiny {
  explicit Tiny(garrt::density::OrientationModel model = garrt::density::OrientationModel::kAntipodalVmf,
                garrt::dpmm::MeanPrior mean_prior = garrt::dpmm::MeanPrior::kData)
      : data(garrt::dpmm::make_fit_data(tiny(), model, mean_prior)) {
    opt.orientation_model = model;
    opt.mean_prior = mean_prior;
  }
  FitData data;
  FitOptions opt;
  KappaPrior prior{1.0, 0.99};
};

constexpr int kReplicates = 2500;
constexpr double kAlpha = 0.6;  // held fixed; not 1, so that a missing α in a ratio would show
constexpr int kIterations = 50;  // the single-site reference mixes from the one-component start by ~40

std::vector<double> gibbs_reference(const Tiny& t, int replicates, int iterations) {
  FitOptions o = t.opt;
  o.moves = garrt::dpmm::Moves::kGibbs;
  return partition_counts(replicates, iterations, 11, [&](garrt::stats::Engine& g, int its) {
    GibbsSampler s(t.data, o, t.prior);
    s.initialize();
    s.state().hyper.alpha = kAlpha;
    for (int it = 0; it < its; ++it) {
      s.sweep_assignments(g);
      s.update_components(g);
    }
    return partition_code(s.state().assign);
  });
}

/// Partition counts of chains under `moves` whose iteration is the component draws, `split_merges`
/// split–merge moves, `peels` peel moves, then `steps(chain, engine)`; α held at kAlpha.
template <class Steps>
std::vector<double> chain_counts(const Tiny& t, std::uint64_t seed, Steps steps, int split_merges = 3, int peels = 0,
                                 garrt::dpmm::Moves moves = garrt::dpmm::Moves::kSplitMerge) {
  FitOptions o = t.opt;
  o.moves = moves;
  return partition_counts(kReplicates, kIterations, seed, [&](garrt::stats::Engine& g, int its) {
    Chain c(t.data, o, t.prior, 0);
    c.initialize(g, 1);
    c.state().hyper.alpha = kAlpha;
    for (int it = 0; it < its; ++it) {
      c.gibbs().update_components(g);
      for (int a = 0; a < split_merges; ++a) c.split_merge(g);
      for (int a = 0; a < peels; ++a) c.peel(g);
      steps(c, g);
    }
    return partition_code(c.state().assign);
  });
}

TEST(SplitMerge, MovesAloneKeepThePartitionPosterior) {
  // Split–merge moves and the component draws only: the moves are then the only way the partition
  // changes, so a wrong ratio shows in the partition frequencies.
  const Tiny t;
  const auto reference = gibbs_reference(t, kReplicates, kIterations);
  const auto moves = chain_counts(t, 12, [](Chain&, garrt::stats::Engine&) {});
  EXPECT_TRUE(garrt::testing::same_distribution(reference, moves));
}

TEST(SplitMerge, MovesAloneKeepThePartitionPosteriorUnderTheUniformMeanPrior) {
  // The default prior (t = 0). From the one-component start, the single-site reference opens a
  // component only when an auxiliary draw, a uniform orientation at a prior κ, fits a point: it has
  // not mixed by kIterations (the all-in-one partition 301 times in 2,500 against 9 for the moves;
  // also with m = 40), it has by 300 (checked at 2,500 replicates); 1,000 replicates keep it short.
  const Tiny t(garrt::density::OrientationModel::kAntipodalVmf, garrt::dpmm::MeanPrior::kUniform);
  ASSERT_EQ(t.data.prior_t, 0.0);
  ASSERT_GT(t.data.t, 1.0);
  const auto reference = gibbs_reference(t, 1000, 300);
  const auto moves = chain_counts(t, 12, [](Chain&, garrt::stats::Engine&) {});
  EXPECT_TRUE(garrt::testing::same_distribution(reference, moves));
}

TEST(SplitMerge, WholeIterationKeepsThePartitionPosterior) {
  // Every step of a split–merge iteration but the hyperparameters: components, moves, direction
  // flips, single-point updates, restricted sweep.
  const Tiny t;
  const auto reference = gibbs_reference(t, kReplicates, kIterations);
  const auto chain = chain_counts(t, 13, [](Chain& c, garrt::stats::Engine& g) {
    c.flip_directions(g);
    c.point_updates(g);
    c.singleton_moves(g);
    c.restricted_sweep(g);
  });
  EXPECT_TRUE(garrt::testing::same_distribution(reference, chain));
}

TEST(SplitMerge, PeelMovesKeepThePartitionPosterior) {
  // Peel moves alone (eight per iteration) and the component draws: the peels are then the only way
  // the partition changes, so a wrong ratio shows in the partition frequencies (the test fails
  // with the size probability P(m) or half of G₀(θ_B) left out of the ratio: checked by editing).
  const Tiny t;
  const auto reference = gibbs_reference(t, kReplicates, kIterations);
  long accepted = 0;
  const auto moves = chain_counts(
      t, 14, [&](Chain& c, garrt::stats::Engine&) { accepted = c.peel_counts()[1] + c.peel_counts()[3]; }, 0, 8,
      garrt::dpmm::Moves::kSplitMergePeel);
  EXPECT_GT(accepted, 0);
  EXPECT_TRUE(garrt::testing::same_distribution(reference, moves));
}

TEST(SplitMerge, WholePeelIterationKeepsThePartitionPosterior) {
  // A whole iteration of --moves split-merge-peel but the hyperparameters.
  const Tiny t;
  const auto reference = gibbs_reference(t, kReplicates, kIterations);
  const auto chain = chain_counts(
      t, 15,
      [](Chain& c, garrt::stats::Engine& g) {
        c.flip_directions(g);
        c.point_updates(g);
        c.singleton_moves(g);
        c.restricted_sweep(g);
      },
      3, 3, garrt::dpmm::Moves::kSplitMergePeel);
  EXPECT_TRUE(garrt::testing::same_distribution(reference, chain));
}

class SingletonMoves : public ::testing::TestWithParam<garrt::density::OrientationModel> {};

INSTANTIATE_TEST_SUITE_P(BothOrientationModels, SingletonMoves,
                         ::testing::Values(garrt::density::OrientationModel::kAntipodalVmf,
                                           garrt::density::OrientationModel::kVmf));

TEST_P(SingletonMoves, KeepThePartitionPosterior) {
  // Singleton births and deaths alone (singleton(), ten per iteration) and the component draws:
  // they are then the only way the partition changes (every partition is reachable: a birth takes
  // a point out, a death puts a singleton into another component). Both orientation models: the
  // plain vMF's proposal resultant is q itself, the antipodal one's q on a fixed side.
  const Tiny t(GetParam());
  const auto reference = gibbs_reference(t, kReplicates, kIterations);
  long births = 0, deaths = 0;
  const auto moves = chain_counts(
      t, 17,
      [&](Chain& c, garrt::stats::Engine& g) {
        for (int a = 0; a < 10; ++a) c.singleton(static_cast<std::size_t>(garrt::stats::uniform_index(g, 5)), g);
        births = c.singleton_counts()[1];
        deaths = c.singleton_counts()[3];
      },
      0);
  EXPECT_GT(births, 0);
  EXPECT_GT(deaths, 0);
  EXPECT_TRUE(garrt::testing::same_distribution(reference, moves));
}

TEST(SplitMerge, PeelShedsOneFamilyOfABroadComponent) {
  // Two tight orientation families at the same positions in one component: an accepted peel split
  // takes points of one family only (its nearest by orientation, the metric's w large), and is
  // accepted although A keeps the broad component's parameters.
  std::vector<Pose> poses;
  garrt::stats::Engine g = garrt::stats::make_engine(3, 0);
  const Eigen::Vector4d qa = Eigen::Vector4d(1, 0, 0, 0), qb = Eigen::Vector4d(0, 1, 0, 0);
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d y(garrt::stats::standard_normal(g), garrt::stats::standard_normal(g), garrt::stats::standard_normal(g));
    Eigen::Vector4d q = (i < 40 ? qa : qb) + 0.01 * Eigen::Vector4d(garrt::stats::standard_normal(g), garrt::stats::standard_normal(g),
                                                                     garrt::stats::standard_normal(g), garrt::stats::standard_normal(g));
    poses.push_back({y, q.normalized()});
  }
  FitOptions o;
  o.moves = garrt::dpmm::Moves::kSplitMergePeel;
  const FitData d = garrt::dpmm::make_fit_data(poses, o.orientation_model);
  const KappaPrior prior(1.0, 0.99);
  Chain c(d, o, prior, 0);
  c.initialize(g, 1);
  int peeled = 0;
  for (int a = 0; a < 400 && peeled == 0; ++a) {
    c.gibbs().update_components(g);
    if (c.peel(g).accepted && c.state().k() == 2) peeled = 1;
  }
  ASSERT_EQ(peeled, 1);
  // The peeled component holds points of one family only (all of it, or a part).
  std::map<std::int32_t, std::set<bool>> families;
  for (int i = 0; i < 60; ++i) families[c.state().assign[i]].insert(i < 40);
  ASSERT_EQ(families.size(), 2u);
  int pure = 0;
  for (const auto& [slot, f] : families) pure += f.size() == 1 ? 1 : 0;
  EXPECT_GE(pure, 1);
}

TEST(SplitMerge, LaunchAllocationMatchesADirectComputation) {
  // Merges of two components holding 3000 points (more than kSequentialMax: the launch path): the
  // reverse split's allocation probability is the launch's probability of the current sides,
  // recomputed here from fit_launch on the same hashed subsample (the move's key is the first draw
  // of its engine).
  const auto poses = sample("op", 3000, 5);
  const FitData d = garrt::dpmm::make_fit_data(poses, garrt::density::OrientationModel::kAntipodalVmf);
  const FitOptions opt;
  const KappaPrior prior(1.0, 0.99);
  Chain c(d, opt, prior, 0);
  garrt::stats::Engine g = garrt::stats::make_engine(3, 0);
  c.initialize(g, 2);
  ASSERT_EQ(c.state().k(), 2);
  int checked = 0;
  for (std::size_t i = 0; i < d.size() && checked < 4; i += 97) {
    const std::size_t j = (i * 31 + 17) % d.size();
    const auto& st = c.state();
    if (st.assign[i] == st.assign[j]) continue;
    garrt::stats::Engine copy = g;
    const std::uint64_t key = garrt::stats::detail::bits64(copy);
    const auto threshold = static_cast<std::uint64_t>(std::ldexp(static_cast<double>(Chain::kLaunchPoints) / d.size(), 64));
    std::vector<std::uint32_t> idx = {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)};
    for (std::size_t k = 0; k < d.size(); ++k)
      if (k != i && k != j && garrt::stats::detail::splitmix64(k ^ key) < threshold) idx.push_back(static_cast<std::uint32_t>(k));
    const garrt::dpmm::Launch l = garrt::dpmm::fit_launch(d, idx, true);
    double expect = 0.0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (k == i || k == j) continue;
      double la, lb;
      l.allocation(d.y[k], d.q[k], la, lb);
      EXPECT_NEAR(std::exp(la) + std::exp(lb), 1.0, 1e-12);
      expect += st.assign[k] == st.assign[i] ? la : lb;
    }
    const auto before = st.assign;
    const garrt::dpmm::MoveOutcome out = c.attempt(i, j, g);
    ASSERT_FALSE(out.split);
    EXPECT_NEAR(out.log_allocation, expect, 1e-9 * (1.0 + std::fabs(expect)));
    if (!out.accepted) {
      EXPECT_EQ(c.state().assign, before);
    }
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

TEST(SplitMerge, SequentialAllocationIsNormalised) {
  // Six points, seeds 0 and 5 in different components: the merge's reverse-split probability of
  // each of the 2⁴ ways to place points 1–4 with one seed or the other, computed by the move with
  // the same engine (so the same random order), must sum to 1.
  auto poses = tiny();
  poses.push_back({Eigen::Vector3d(1.9, -0.4, 0.2), Eigen::Vector4d(0.9, 0.4, 0.0, 0.1).normalized()});
  const FitData d = garrt::dpmm::make_fit_data(poses, garrt::density::OrientationModel::kAntipodalVmf);
  const FitOptions opt;
  const KappaPrior prior(1.0, 0.99);
  Chain c(d, opt, prior, 0);
  garrt::stats::Engine g = garrt::stats::make_engine(6, 0);
  c.initialize(g, 1);
  const garrt::dpmm::ClusterParams p = c.state().cluster(c.state().active[0]).params;
  const garrt::dpmm::Hyper h = c.state().hyper;
  double total = 0.0;
  for (int mask = 0; mask < 16; ++mask) {
    garrt::dpmm::ChainState& st = c.state();
    st = garrt::dpmm::ChainState{};
    st.hyper = h;
    const std::int32_t s0 = st.open(p), s1 = st.open(p);
    st.assign.assign(d.size(), s0);
    st.sign.assign(d.size(), 1);
    for (std::size_t k = 0; k < d.size(); ++k) {
      const bool second = k == 5 || (k >= 1 && k <= 4 && (mask >> (k - 1)) & 1);
      st.assign[k] = second ? s1 : s0;
      st.cluster(st.assign[k]).stats.add(d.y[k], d.q[k]);
    }
    garrt::stats::Engine copy = g;
    const garrt::dpmm::MoveOutcome out = c.attempt(0, 5, copy);
    ASSERT_FALSE(out.split);
    total += std::exp(out.log_allocation);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(SplitMerge, ProposalDensityIsTheLawOfItsSampler) {
  // E_q[q₂(θ)/q(θ)] = 1 for any density q₂ when q's log_density is the normalised density of what
  // q.sample draws. q: the proposal for 9 points; q₂: for 12 points (narrower, so the ratio has a
  // finite variance). The bound is 5 standard errors of the mean of the ratios.
  const auto poses = sample("opo", 12, 9);
  const FitData d = garrt::dpmm::make_fit_data(poses, garrt::density::OrientationModel::kAntipodalVmf);
  const KappaPrior prior(1.0, 0.99);
  garrt::dpmm::Hyper h;
  h.r = d.cov_inv;
  h.w = d.cov;
  h.beta = 5.0;
  auto proposal = [&](int n) {
    garrt::dpmm::SetStats s;
    for (int k = 0; k < n; ++k) s.add(d.y[k], d.q[k]);
    const Eigen::Vector4d e = garrt::dpmm::principal_direction(s, true);
    Eigen::Vector4d r = Eigen::Vector4d::Zero();
    for (int k = 0; k < n; ++k) r += garrt::dpmm::aligned(e, d.q[k]);
    return garrt::dpmm::ComponentProposal(s, r, h, d, prior, true);
  };
  const auto q = proposal(9), q2 = proposal(12);
  garrt::stats::Engine g = garrt::stats::make_engine(4, 0);
  std::vector<double> w;
  for (int k = 0; k < 40000; ++k) {
    garrt::dpmm::ClusterParams p;
    if (!q.sample(g, p)) continue;
    w.push_back(std::exp(q2.log_density(p) - q.log_density(p)));
  }
  ASSERT_GT(w.size(), 39000u);
  double mean = 0.0, var = 0.0;
  for (double x : w) mean += x;
  mean /= w.size();
  for (double x : w) var += (x - mean) * (x - mean);
  const double se = std::sqrt(var / (w.size() - 1.0) / w.size());
  EXPECT_NEAR(mean, 1.0, 5.0 * se) << "se " << se;
  EXPECT_LT(se, 0.1);  // the check has power: a factor of 2 anywhere in a density would show
}

TEST(SplitMerge, KappaLaplaceFindsTheMode) {
  const Eigen::Vector4d r(30.0, 4.0, -2.0, 1.0), m0t(3.0, 0.5, 0.0, 0.0);
  double ell, sigma;
  garrt::dpmm::kappa_laplace(32, r, m0t, 1.0, 0.99, ell, sigma);
  const double h = 1e-4;
  const double f0 = garrt::dpmm::kappa_log_marginal(ell, 32, r, m0t, 1.0, 0.99);
  EXPECT_GE(f0, garrt::dpmm::kappa_log_marginal(ell + h, 32, r, m0t, 1.0, 0.99));
  EXPECT_GE(f0, garrt::dpmm::kappa_log_marginal(ell - h, 32, r, m0t, 1.0, 0.99));
  const double curv = (garrt::dpmm::kappa_log_marginal(ell + 1e-3, 32, r, m0t, 1.0, 0.99) - 2.0 * f0 +
                       garrt::dpmm::kappa_log_marginal(ell - 1e-3, 32, r, m0t, 1.0, 0.99)) /
                      1e-6;
  EXPECT_NEAR(sigma, 1.0 / std::sqrt(-curv), 1e-3 * sigma);
}

TEST(SplitMerge, BetaGivenWMatchesMonteCarloIntegration) {
  // log p(β | W, μ, y) with the precisions integrated out, against ∫ W(S; β, (βW)⁻¹) Π N(y | μ, S⁻¹) dS
  // by Monte Carlo over S, compared between two values of β (the normaliser cancels).
  Eigen::Matrix3d w;
  w << 1.5, 0.2, 0.0, 0.2, 1.0, 0.1, 0.0, 0.1, 0.8;
  const std::vector<Eigen::Vector3d> y = {{0.3, -0.2, 0.5}, {-0.6, 0.1, 0.2}};
  const Eigen::Vector3d mu(0.1, 0.0, 0.2);
  garrt::dpmm::BetaGivenW bw;
  bw.w = w;
  bw.n = {2};
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  for (const auto& v : y) a += (v - mu) * (v - mu).transpose();
  bw.scatter = {a};
  auto mc = [&](double beta, garrt::stats::Engine& g) {
    const garrt::stats::Wishart<3> prior(beta, (beta * w).inverse());
    double s = 0.0;
    const int n = 200000;
    for (int k = 0; k < n; ++k) {
      const Eigen::Matrix3d prec = prior.sample(g);
      double l = 0.0;
      for (const auto& v : y) l += 0.5 * std::log(prec.determinant()) - 0.5 * (v - mu).dot(prec * (v - mu));
      s += std::exp(l);
    }
    return std::log(s / n);
  };
  garrt::stats::Engine g = garrt::stats::make_engine(8, 0);
  for (double b2 : {4.0, 12.0, 60.0}) {
    const double b1 = 3.5;
    const double exact = (bw(std::log(b2 - 2.0)) - std::log(b2 - 2.0) - garrt::dpmm::log_beta_prior(b2)) -
                         (bw(std::log(b1 - 2.0)) - std::log(b1 - 2.0) - garrt::dpmm::log_beta_prior(b1));
    EXPECT_NEAR(mc(b2, g) - mc(b1, g), exact, 0.02) << "beta " << b2;
  }
}

TEST(SplitMerge, BroadPeelsKeepThePartitionPosterior) {
  // The gate (κ of the component that keeps its parameters, the size of the whole set) is passed
  // by some peels and not by others, and the peels make most of the changes of the partition, so
  // a gate that a move and its reverse did not pass alike would show (the test fails with the gate
  // on n_A instead of n_A + n_B, or on the peeled component's κ: checked by editing).
  const Tiny t;
  const auto reference = gibbs_reference(t, kReplicates, kIterations);
  for (const auto& gate : {std::pair<double, int>{100.0, 2}, {300.0, 3}}) {
    const double kappa = gate.first;  // lambdas may not capture structured bindings in C++17
    const int points = gate.second;
    // chain_counts' iteration (component draws, three split–merge moves), then eight broad peels.
    long gated = 0, calls = 0;
    const auto moves = chain_counts(t, 18, [&](Chain& c, garrt::stats::Engine& g) {
      c.set_broad_peels(kappa, points);
      const long before = c.peel_counts()[0] + c.peel_counts()[2];
      for (int a = 0; a < 8; ++a) c.peel(g);
      gated += c.peel_counts()[0] + c.peel_counts()[2] - before;
      calls += 8;
    });
    EXPECT_GT(gated, calls / 20) << kappa;
    EXPECT_LT(gated, calls - calls / 20) << kappa;
    EXPECT_TRUE(garrt::testing::same_distribution(reference, moves)) << kappa;
  }
}

/// (move set, singleton moves on): both split–merge move sets, each with and without singletons.
class SplitMergeMoves : public ::testing::TestWithParam<std::tuple<garrt::dpmm::Moves, bool>> {
 protected:
  FitOptions options() const {
    FitOptions o;
    o.moves = std::get<0>(GetParam());
    o.singletons = std::get<1>(GetParam()) ? garrt::dpmm::Singletons::kOn : garrt::dpmm::Singletons::kOff;
    return o;
  }
};

INSTANTIATE_TEST_SUITE_P(BothMoveSets, SplitMergeMoves,
                         ::testing::Combine(::testing::Values(garrt::dpmm::Moves::kSplitMerge,
                                                              garrt::dpmm::Moves::kSplitMergePeel),
                                            ::testing::Bool()));

TEST_P(SplitMergeMoves, SameChainForAnyThreadCount) {
  const auto poses = sample("validation", 10000, 3);  // three shards
  const FitData d = garrt::dpmm::make_fit_data(poses, garrt::density::OrientationModel::kAntipodalVmf);
  FitOptions opt = options();
  const KappaPrior prior(1.0, 0.99);
  Chain one(d, opt, prior, 2), two(d, opt, prior, 2);
  ASSERT_EQ(one.shards(), 3u);
  two.set_threads(2);
  garrt::stats::Engine g1 = garrt::stats::make_engine(1, 2), g2 = garrt::stats::make_engine(1, 2);
  one.initialize(g1, 1);
  two.initialize(g2, 1);
  for (int it = 0; it < 12; ++it) {
    one.iterate(g1);
    two.iterate(g2);
    ASSERT_EQ(one.state().assign, two.state().assign) << it;
    ASSERT_EQ(one.state().sign, two.state().sign) << it;
    ASSERT_EQ(one.log_likelihood(), two.log_likelihood()) << it;
    ASSERT_EQ(one.log_posterior(one.log_likelihood()), two.log_posterior(two.log_likelihood())) << it;
  }
  EXPECT_GE(one.state().k(), 3);
}

TEST(SplitMerge, FitIsTheSameForAnyThreadCount) {
  const auto poses = sample("oo", 9000, 4);
  FitOptions o;
  o.iterations = 30;
  o.chains = 1;
  o.threads = 1;
  const auto a = garrt::dpmm::fit(poses, o);
  o.threads = 2;  // one chain: both threads go to its shards
  const auto b = garrt::dpmm::fit(poses, o);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].k, b.trace[i].k);
    EXPECT_EQ(a.trace[i].log_posterior, b.trace[i].log_posterior);
  }
  EXPECT_EQ(a.summary.labels, b.summary.labels);
}

TEST_P(SplitMergeMoves, SignFlippedInputGivesTheSameChain) {
  auto poses = sample("opo", 600, 6);
  auto flipped = poses;
  for (std::size_t i = 0; i < flipped.size(); i += 2) flipped[i].orientation = -flipped[i].orientation;
  FitOptions opt = options();
  const KappaPrior prior(1.0, 0.99);
  const FitData d = garrt::dpmm::make_fit_data(poses, opt.orientation_model);
  const FitData f = garrt::dpmm::make_fit_data(flipped, opt.orientation_model);
  Chain a(d, opt, prior, 0), b(f, opt, prior, 0);
  garrt::stats::Engine ga = garrt::stats::make_engine(5, 0), gb = garrt::stats::make_engine(5, 0);
  a.initialize(ga, 1);
  b.initialize(gb, 1);
  for (int it = 0; it < 40; ++it) {
    a.iterate(ga);
    b.iterate(gb);
    ASSERT_EQ(a.state().assign, b.state().assign) << it;
    ASSERT_EQ(a.log_posterior(a.log_likelihood()), b.log_posterior(b.log_likelihood())) << it;
  }
  EXPECT_GE(a.splits_accepted(), 2);
}

// Both keep pointers to the data and the κ prior: temporaries would dangle, so they do not compile.
TEST(Chain, RefusesTemporaryDataAndPrior) {
  static_assert(std::is_constructible_v<Chain, const FitData&, const FitOptions&, const KappaPrior&, std::uint64_t>);
  static_assert(!std::is_constructible_v<Chain, FitData, const FitOptions&, const KappaPrior&, std::uint64_t>);
  static_assert(!std::is_constructible_v<Chain, const FitData&, const FitOptions&, KappaPrior, std::uint64_t>);
  static_assert(std::is_constructible_v<GibbsSampler, const FitData&, const FitOptions&, const KappaPrior&>);
  static_assert(!std::is_constructible_v<GibbsSampler, FitData, const FitOptions&, const KappaPrior&>);
  static_assert(!std::is_constructible_v<GibbsSampler, const FitData&, const FitOptions&, KappaPrior>);
  EXPECT_FALSE((std::is_constructible_v<GibbsSampler, FitData, const FitOptions&, const KappaPrior&>));
}

}  // namespace
