#include "garrt/dpmm/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "garrt/density/density_json.hpp"
#include "garrt/density/sampling.hpp"
#include "garrt/io/pose_csv.hpp"

namespace {

using garrt::dpmm::FitOptions;

std::vector<garrt::geometry::Pose> sample(const std::string& name, std::size_t n, std::uint64_t seed,
                                          std::vector<std::size_t>* labels = nullptr) {
  const auto m = garrt::density::read_density(std::string(GARRT_DATA_DIR) + "/synthetic/" + name + ".json").mixture;
  garrt::density::SampleOptions so;
  so.count = n;
  so.seed = seed;
  std::vector<garrt::geometry::Pose> p;
  for (const auto& s : garrt::density::sample_poses(m, so).samples) {
    p.push_back(s.pose);
    if (labels) labels->push_back(s.component);
  }
  return p;
}

void expect_same(const garrt::dpmm::FitResult& a, const garrt::dpmm::FitResult& b) {
  ASSERT_EQ(a.summary.mixture.size(), b.summary.mixture.size());
  for (std::size_t j = 0; j < a.summary.mixture.size(); ++j) {
    const auto& x = a.summary.mixture.component(j);
    const auto& y = b.summary.mixture.component(j);
    EXPECT_EQ(x.weight(), y.weight());
    EXPECT_EQ(x.position().mean(), y.position().mean());
    EXPECT_EQ(x.position().covariance(), y.position().covariance());
    EXPECT_EQ(x.orientation().mean(), y.orientation().mean());
    EXPECT_EQ(x.kappa(), y.kappa());
  }
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) EXPECT_EQ(a.trace[i].log_posterior, b.trace[i].log_posterior);
}

FitOptions quick() {
  FitOptions o;
  o.summary = garrt::dpmm::Summary::kFinal;
  o.iterations = 300;
  o.chains = 2;
  return o;
}

TEST(Fit, FindsTheThreeValidationClusters) {
  const auto poses = sample("validation", 300, 3);
  const auto r = garrt::dpmm::fit(poses, quick());
  ASSERT_EQ(r.summary.mixture.size(), 3u);
  // Every true mean is matched by a fitted one within 0.5 cm (σ = 1 cm, ~100 points each).
  for (const Eigen::Vector3d& truth : {Eigen::Vector3d(200, 200, 200), Eigen::Vector3d(100, 100, 100), Eigen::Vector3d(1, 1, 1)}) {
    double best = 1e9;
    for (const auto& c : r.summary.mixture.components()) best = std::min(best, (c.position().mean() - truth).norm());
    EXPECT_LT(best, 0.5) << truth.transpose();
  }
  for (const auto& c : r.summary.mixture.components()) {
    EXPECT_NEAR(c.weight(), 1.0 / 3.0, 0.1);
    EXPECT_GT(c.kappa(), 100.0);
    EXPECT_LT(c.kappa(), 400.0);
  }
  EXPECT_EQ(r.iterations, 300);
  EXPECT_EQ(r.burn_in, 150);
  EXPECT_EQ(r.trace.size(), 600u);
}

TEST(Fit, SameResultWhateverTheThreads) {
  const auto poses = sample("op", 200, 4);
  FitOptions o = quick();
  o.iterations = 100;
  o.threads = 1;
  const auto a = garrt::dpmm::fit(poses, o);
  o.threads = 2;
  const auto b = garrt::dpmm::fit(poses, o);
  expect_same(a, b);
  o.seed = 2;
  const auto c = garrt::dpmm::fit(poses, o);
  EXPECT_NE(a.trace.back().log_posterior, c.trace.back().log_posterior);
}

TEST(Fit, FlippingQuaternionSignsChangesNothing) {
  auto poses = sample("oo", 200, 5);
  FitOptions o = quick();
  o.iterations = 100;
  const auto a = garrt::dpmm::fit(poses, o);
  for (std::size_t i = 0; i < poses.size(); i += 3) poses[i].orientation = -poses[i].orientation;
  const auto b = garrt::dpmm::fit(poses, o);
  expect_same(a, b);
}

TEST(Fit, BinderSummaryRefitsThePartition) {
  std::vector<std::size_t> truth;
  const auto poses = sample("validation", 240, 6, &truth);
  FitOptions o = quick();
  o.summary = garrt::dpmm::Summary::kBinder;
  const auto r = garrt::dpmm::fit(poses, o);
  ASSERT_EQ(r.summary.mixture.size(), 3u);
  // The Binder partition reproduces the true labels up to renaming.
  std::map<std::pair<int, std::size_t>, int> pairs;
  for (std::size_t i = 0; i < truth.size(); ++i) pairs[{r.summary.labels[i], truth[i]}]++;
  EXPECT_EQ(pairs.size(), 3u);
  EXPECT_EQ(r.record["summary"]["kind"], "binder");
}

// Positions in other units give the same fit in those units: the regularisation of a nearly singular
// Σ_y and the covariance floor are relative to the data's own scale (they were absolute below a
// variance of 1: at ×1e-5 δ was ~10⁴ times the variance across the validation set's line of clusters).
TEST(Fit, ScaledPositionsGiveTheScaledFit) {
  const auto poses = sample("validation", 240, 6);
  FitOptions o = quick();
  o.summary = garrt::dpmm::Summary::kBinder;
  o.iterations = 200;
  const auto ref = garrt::dpmm::fit(poses, o);
  for (double scale : {1e-5, 1e-12, 1e5}) {
    auto scaled = poses;
    for (auto& p : scaled) p.position *= scale;
    const auto r = garrt::dpmm::fit(scaled, o);
    ASSERT_EQ(r.summary.mixture.size(), ref.summary.mixture.size()) << scale;
    EXPECT_EQ(r.summary.labels, ref.summary.labels) << scale;
    EXPECT_EQ(r.record["data_regularisation"].get<double>(), 0.0) << scale;
    for (std::size_t j = 0; j < r.summary.mixture.size(); ++j) {
      const auto& a = ref.summary.mixture.component(j);
      const auto& b = r.summary.mixture.component(j);
      EXPECT_EQ(a.weight(), b.weight());
      EXPECT_LT((b.position().mean() - scale * a.position().mean()).norm(), 1e-9 * scale * a.position().mean().norm());
      const Eigen::Matrix3d ca = scale * scale * a.position().covariance();
      EXPECT_LT((b.position().covariance() - ca).norm(), 1e-9 * ca.norm()) << scale;
      EXPECT_NEAR(b.kappa(), a.kappa(), 1e-12 * a.kappa());
    }
  }
}

TEST(Fit, AutoStopsOnRhat) {
  const auto poses = sample("validation", 300, 7);
  FitOptions o;
  o.min_iterations = 200;
  o.max_iterations = 3000;
  o.check_every = 100;
  o.rhat_target = 1.02;
  const auto r = garrt::dpmm::fit(poses, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.iterations, 3000);
  EXPECT_EQ(r.iterations % 100, 0);
  for (const char* q : {"k", "log_posterior", "alpha"}) EXPECT_LT(r.record["diagnostics"]["rhat"][q].get<double>(), 1.02) << q;
}

TEST(Fit, AutoStartsSingletonMovesAfterAFailedCheck) {
  // An ESS no chain reaches: every check fails, so under the default (auto) the singleton moves
  // start at the first check at FitOptions::kSingletonsAfter iterations or later, and the draws
  // before are burn-in, with half of those after; with them on from the start, or off, nothing
  // switches.
  constexpr int kAfter = garrt::dpmm::FitOptions::kSingletonsAfter;
  const auto poses = sample("opo", 150, 7);
  FitOptions o;
  o.chains = 2;
  o.max_iterations = kAfter + 150;
  o.check_every = 50;
  o.min_ess = 1e9;
  const auto r = garrt::dpmm::fit(poses, o);
  EXPECT_FALSE(r.converged);
  ASSERT_TRUE(r.singletons_from.has_value());
  EXPECT_EQ(*r.singletons_from, kAfter);
  EXPECT_EQ(r.burn_in, kAfter + 75);
  EXPECT_EQ(r.record["singletons_from"], kAfter);
  EXPECT_EQ(r.record["settings"]["singletons"], "auto");
  EXPECT_GT(r.record["moves"]["births_proposed"].get<long>(), 0);
  // An explicit burn-in below the switch is raised to it.
  o.burn_in = 100;
  EXPECT_EQ(garrt::dpmm::fit(poses, o).burn_in, kAfter);
  o.burn_in.reset();
  o.singletons = garrt::dpmm::Singletons::kOn;
  const auto on = garrt::dpmm::fit(poses, o);
  EXPECT_EQ(on.singletons_from, 0);
  EXPECT_EQ(on.burn_in, on.iterations / 2);
  o.singletons = garrt::dpmm::Singletons::kOff;
  const auto off = garrt::dpmm::fit(poses, o);
  EXPECT_FALSE(off.singletons_from.has_value());
  EXPECT_FALSE(off.record["moves"].contains("births_proposed"));
  EXPECT_FALSE(off.record.contains("singletons_from"));
  // Until the switch the chains are those of --no-singletons, draw for draw; after it they differ.
  ASSERT_EQ(r.trace.size(), off.trace.size());
  std::size_t differ = 0;
  for (std::size_t t = 0; t < r.trace.size(); ++t) {
    if (r.trace[t].iteration <= kAfter)
      ASSERT_EQ(r.trace[t].log_posterior, off.trace[t].log_posterior) << t;
    else
      differ += r.trace[t].log_posterior != off.trace[t].log_posterior;
  }
  EXPECT_GT(differ, 0u);
  // No switch when fewer than kSingletonsMinDraws iterations would remain after it.
  o.singletons = garrt::dpmm::Singletons::kAuto;
  o.max_iterations = kAfter + garrt::dpmm::FitOptions::kSingletonsMinDraws - 50;
  const auto late = garrt::dpmm::fit(poses, o);
  EXPECT_FALSE(late.singletons_from.has_value());
  EXPECT_EQ(late.burn_in, late.iterations / 2);
}

TEST(Fit, AutoConvergesAfterTheSwitchWhateverTheMinimum) {
  // 500 OPO poses (the validation table's, garrt-sample seed 4) do not meet the rule by 1,000
  // iterations without singleton moves; with them from the switch on they do, judged on the draws
  // after it — also under a --min-iterations of 1,000, which counts from the start: the same
  // chains and checks, so the same stop.
  const auto poses = sample("opo", 500, 4);
  std::vector<int> stops;
  for (int min_iterations : {0, 1000}) {
    FitOptions o;
    if (min_iterations) o.min_iterations = min_iterations;
    o.max_iterations = 6000;
    const auto r = garrt::dpmm::fit(poses, o);
    EXPECT_TRUE(r.converged) << min_iterations;
    ASSERT_TRUE(r.singletons_from.has_value()) << min_iterations;
    EXPECT_EQ(*r.singletons_from, garrt::dpmm::FitOptions::kSingletonsAfter);
    EXPECT_EQ(r.burn_in, (r.iterations + *r.singletons_from) / 2);
    EXPECT_GE(r.iterations - *r.singletons_from, garrt::dpmm::FitOptions::kSingletonsMinDraws);
    for (const char* q : {"k", "log_posterior", "alpha"})
      EXPECT_LT(r.record["diagnostics"]["rhat"][q].get<double>(), 1.01) << q;
    stops.push_back(r.iterations);
  }
  EXPECT_EQ(stops[0], stops[1]);
}

TEST(Fit, DegenerateInputGivesAWellDefinedFit) {
  const garrt::geometry::Pose p{Eigen::Vector3d(1, 2, 3), Eigen::Vector4d(0, 1, 0, 0)};
  const garrt::geometry::Pose p2{Eigen::Vector3d(2, 3, 4), Eigen::Vector4d(0, 0, 1, 0)};
  FitOptions o = quick();
  o.iterations = 60;
  // The Binder summary refits by maximum likelihood: its means are averages of the points, so they
  // can be checked to rounding (a `final` summary's means are posterior draws, as wide as the
  // posterior: ~1e-3 here for one point).
  o.summary = garrt::dpmm::Summary::kBinder;
  for (const auto& set : {std::vector<garrt::geometry::Pose>{p}, std::vector<garrt::geometry::Pose>{p, p},
                          std::vector<garrt::geometry::Pose>(50, p), std::vector<garrt::geometry::Pose>{p, p2, p, p2}}) {
    const auto r = garrt::dpmm::fit(set, o);
    ASSERT_GE(r.summary.mixture.size(), 1u);
    for (const auto& c : r.summary.mixture.components()) {
      EXPECT_TRUE(c.position().mean().allFinite());
      EXPECT_TRUE(c.position().covariance().allFinite());
      EXPECT_TRUE(std::isfinite(c.kappa()));
      EXPECT_TRUE(c.orientation().mean().allFinite());
    }
    // All points at p, or each component's mean an average of p's and p2's (within √3 of p).
    EXPECT_LT((r.summary.mixture.component(0).position().mean() - Eigen::Vector3d(1, 2, 3)).norm(),
              set.size() == 4 ? 1.7321 : 1e-9);
    for (const auto& row : r.trace) EXPECT_TRUE(std::isfinite(row.log_posterior));
  }
  EXPECT_THROW(garrt::dpmm::fit({}, o), garrt::InvalidArgument);
}

TEST(Fit, ComponentsOnLinesAndPlanesStayWellDefined) {
  // The mug's graspability map places its grasps on a few lines and planes (the body axis, the
  // handle's plane): components whose points are collinear drove S_j and W to singular matrices
  // and the fit failed ("a scale matrix is not positive definite") within 200 iterations.
  const auto table = garrt::io::read_pose_csv(std::string(GARRT_DATA_DIR) + "/objects/mug/graspmap.csv");
  std::vector<garrt::geometry::Pose> good;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table.quality[i] >= 0.7) good.push_back(table.poses[i]);
  }
  ASSERT_GT(good.size(), 500u);
  FitOptions o = quick();
  o.iterations = 200;
  o.threads = 2;
  const auto r = garrt::dpmm::fit(good, o);
  ASSERT_GE(r.summary.mixture.size(), 2u);
  for (const auto& c : r.summary.mixture.components()) {
    EXPECT_TRUE(c.position().covariance().allFinite());
    EXPECT_GT(c.position().covariance().determinant(), 0.0);
  }
  for (const auto& row : r.trace) EXPECT_TRUE(std::isfinite(row.log_posterior));
  // A collinear cluster on its own, with spread orientations.
  std::vector<garrt::geometry::Pose> line;
  for (int i = 0; i < 60; ++i) {
    const double a = 0.05 * i;
    line.push_back({Eigen::Vector3d(0, 0, 1.0 + (i % 3)), Eigen::Vector4d(std::cos(a), 0, 0, std::sin(a))});
  }
  const auto l = garrt::dpmm::fit(line, o);
  for (const auto& c : l.summary.mixture.components()) EXPECT_TRUE(c.position().covariance().allFinite());
}

TEST(Fit, TwoPosesAndCollinearPositionsConvergeWithTheDefaults) {
  // With the defaults, two poses failed for most seeds and collinear positions for every seed
  // ("log density at the current point is not finite": log |W| of a nearly singular W, BetaGivenW).
  std::vector<garrt::geometry::Pose> two{{Eigen::Vector3d(1.36, 5.48, -6.10), Eigen::Vector4d(-0.59, -0.33, -0.74, 0.04).normalized()},
                                         {Eigen::Vector3d(0.51, 6.33, -5.38), Eigen::Vector4d(-0.58, -0.36, -0.73, 0.03).normalized()}};
  std::vector<garrt::geometry::Pose> line;
  for (int i = 0; i < 120; ++i) {
    const double t = std::sin(1.7 * i) * 2.0, a = 0.02 * std::cos(2.3 * i);
    line.push_back({Eigen::Vector3d(t, 2.0 * t, -t), Eigen::Vector4d(std::cos(a), std::sin(a), 0.1, 0.0).normalized()});
  }
  // Seeds for which the old code failed (two poses: 6 of seeds 1–8; the line: all).
  for (const auto& [set, seed] : {std::pair{&two, 2u}, std::pair{&line, 1u}}) {
    FitOptions o;
    o.seed = seed;
    const auto r = garrt::dpmm::fit(*set, o);
    EXPECT_TRUE(r.converged) << set->size() << " poses, seed " << seed;
    ASSERT_GE(r.summary.mixture.size(), 1u);
    for (const auto& c : r.summary.mixture.components()) EXPECT_TRUE(c.position().covariance().allFinite());
  }
}

TEST(Fit, BroadPeelsLeaveTheOneComponentTrapOfAPlanarGraspFamily) {
  // The box's grasps across its ±x faces whose TCP lies on the mid-plane x = 0 (within 1e-9; 794 of
  // data/objects/box/graspmap.csv at quality >= 0.7): a continuous family, anywhere on the face at
  // every roll. Without broad peels every chain keeps all of them in one component of near-uniform
  // orientation (κ ≈ 2) and the four chains agree, so the rule declares convergence at K = 1 after
  // 150 iterations — while tilings of ~30 tight components score ~1,400 log-posterior units
  // higher (docs/benchmarks.md, "Broad peels"). With them the chains leave that state.
  const auto table = garrt::io::read_pose_csv(std::string(GARRT_DATA_DIR) + "/objects/box/graspmap.csv");
  std::vector<garrt::geometry::Pose> poses;
  for (std::size_t r = 0; r < table.poses.size(); ++r)
    if (table.quality[r] >= 0.7 && std::fabs(table.poses[r].position.x()) < 1e-9) poses.push_back(table.poses[r]);
  ASSERT_EQ(poses.size(), 794u);
  FitOptions o;
  o.max_iterations = 400;
  o.threads = 2;
  o.broad_peels = false;
  const auto trapped = garrt::dpmm::fit(poses, o);
  EXPECT_TRUE(trapped.converged);
  EXPECT_EQ(trapped.summary.mixture.size(), 1u);
  o.broad_peels = true;
  const auto r = garrt::dpmm::fit(poses, o);
  EXPECT_GE(r.summary.mixture.size(), 10u);
  const auto last_mean = [](const garrt::dpmm::FitResult& f) {
    double s = 0.0, n = 0.0;
    for (const auto& t : f.trace)
      if (t.iteration == f.iterations) {
        s += t.log_posterior;
        n += 1.0;
      }
    return s / n;
  };
  EXPECT_GT(last_mean(r), last_mean(trapped) + 500.0);
}

TEST(Fit, BinderFallsBackToFinalForLargeN) {
  const auto poses = sample("validation", 120, 9);
  FitOptions o = quick();
  o.iterations = 40;
  o.summary = garrt::dpmm::Summary::kBinder;
  o.max_binder_points = 100;
  const auto r = garrt::dpmm::fit(poses, o);
  EXPECT_EQ(r.record["summary"]["kind"], "final");
  EXPECT_TRUE(r.record["summary"].contains("note"));
}

TEST(FitOptions, ParsesIterationCounts) {
  EXPECT_EQ(garrt::dpmm::parse_iterations("auto"), std::nullopt);
  EXPECT_EQ(garrt::dpmm::parse_iterations("15000"), 15000);
  for (const char* bad : {"0", "-3", "12x", "", "many", "1e3"}) {
    EXPECT_THROW(garrt::dpmm::parse_iterations(bad), garrt::InvalidArgument) << bad;
  }
}

TEST(Fit, RejectsBadOptions) {
  const auto poses = sample("validation", 10, 8);
  FitOptions o = quick();
  o.kappa_prior_a = 1.0;
  o.kappa_prior_b = 2.0;
  EXPECT_THROW(garrt::dpmm::fit(poses, o), garrt::InvalidArgument);
  o = quick();
  o.chains = 0;
  EXPECT_THROW(garrt::dpmm::fit(poses, o), garrt::InvalidArgument);
}

TEST(FitOptions, TheDefaultMinimumFollowsTheMaximum) {
  // Issue 15: --iterations auto --max-iterations 200 under gibbs (default minimum 400) was refused
  // with "need 1 <= min_iterations <= max_iterations"; the default floor now follows the cap, and a
  // floor the user set above the cap is refused naming both options and the defaults.
  FitOptions o;
  o.moves = garrt::dpmm::Moves::kGibbs;
  o.max_iterations = 200;
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.min_iterations_or_default(), 200);
  o.max_iterations = 20000;
  EXPECT_EQ(o.min_iterations_or_default(), 400);
  o.moves = garrt::dpmm::Moves::kSplitMerge;
  o.max_iterations = 60;
  EXPECT_EQ(o.min_iterations_or_default(), 60);
  o.min_iterations = 300;
  o.max_iterations = 200;
  try {
    o.validate();
    ADD_FAILURE() << "a floor above the cap was accepted";
  } catch (const garrt::InvalidArgument& e) {
    const std::string m = e.what();
    // The fields, for C++ callers (garrt-fit names its options: tests/tools).
    for (const char* part : {"min_iterations", "max_iterations", "300", "200", "100"})
      EXPECT_NE(m.find(part), std::string::npos) << part << " in: " << m;
  }
  // And a fit with the cap below the default floor runs to the cap.
  const auto poses = sample("validation", 30, 4);
  FitOptions f;
  f.iterations = std::nullopt;
  f.max_iterations = 20;
  f.chains = 2;
  f.summary = garrt::dpmm::Summary::kFinal;
  const auto r = garrt::dpmm::fit(poses, f);
  EXPECT_LE(r.iterations, 20);
}

TEST(FitOptions, KappaPriorBeyondItsRangeIsRefusedNamingTheOption) {
  // Issue 15: --kappa-prior 1e300,1 ended in "slice_sample: shrinkage did not terminate".
  FitOptions o;
  o.kappa_prior_a = 1e300;
  o.kappa_prior_b = 1.0;
  try {
    o.validate();
    ADD_FAILURE() << "a = 1e300 was accepted";
  } catch (const garrt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("garrt::dpmm::FitOptions: kappa_prior: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at most"), std::string::npos) << e.what();
  }
  o.kappa_prior_a = std::numeric_limits<double>::infinity();
  EXPECT_THROW(o.validate(), garrt::InvalidArgument);
  // The largest a accepted fits (the prior then pulls κ towards 0, which the sampler must survive),
  // under both samplers.
  const auto poses = sample("validation", 40, 5);
  for (auto moves : {garrt::dpmm::Moves::kSplitMerge, garrt::dpmm::Moves::kGibbs}) {
    FitOptions f = quick();
    f.iterations = 30;
    f.moves = moves;
    f.kappa_prior_a = FitOptions::kMaxKappaPriorA;
    f.kappa_prior_b = 1.0;
    const auto r = garrt::dpmm::fit(poses, f);
    ASSERT_GE(r.summary.mixture.size(), 1u);
    for (std::size_t j = 0; j < r.summary.mixture.size(); ++j) EXPECT_TRUE(std::isfinite(r.summary.mixture.component(j).kappa()));
  }
}

TEST(FitData, PositionsTooLargeToFitAreRefusedNamingThePose) {
  // Issue 15: x = 1e200 ended in "MultivariateNormal: covariance is not finite".
  auto poses = sample("validation", 5, 6);
  poses[3].position.x() = 1e200;
  try {
    garrt::dpmm::make_fit_data(poses, garrt::density::OrientationModel::kAntipodalVmf);
    ADD_FAILURE() << "1e200 accepted";
  } catch (const garrt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("pose 3"), std::string::npos) << e.what();
  }
  // At the bound the data are still usable: a fit gives finite numbers.
  poses[3].position.x() = garrt::dpmm::kMaxPositionCoordinate;
  FitOptions f = quick();
  f.iterations = 20;
  const auto r = garrt::dpmm::fit(poses, f);
  for (std::size_t j = 0; j < r.summary.mixture.size(); ++j) {
    EXPECT_TRUE(r.summary.mixture.component(j).position().mean().allFinite());
    EXPECT_TRUE(r.summary.mixture.component(j).position().covariance().allFinite());
  }
}

}  // namespace

namespace {

/// n poses of one grasp family: a Gaussian (σ = 1 cm, correlated) × vMF at κ.
std::vector<garrt::geometry::Pose> one_family(std::size_t n, double kappa, std::uint64_t seed) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Constant(0.1);
  cov.diagonal().setOnes();
  const garrt::density::Mixture m({garrt::density::Component(1.0, Eigen::Vector3d(200, 200, 200), cov,
                                                             Eigen::Vector4d(0, 0.707, 0.707, 0).normalized(), kappa)});
  garrt::density::SampleOptions so;
  so.count = n;
  so.seed = seed;
  std::vector<garrt::geometry::Pose> p;
  for (const auto& s : garrt::density::sample_poses(m, so).samples) p.push_back(s.pose);
  return p;
}

}  // namespace

TEST(Fit, OneGraspFamilyIsOneComponentWithTheDefaults) {
  // Under the thesis's prior of the mean orientations, vMF(m₀, t) at the data's own ML direction and
  // concentration, a component of one pose imitates the whole family's orientation distribution:
  // 12 or 30 poses at κ = 100 came out as 12 or 30 one-pose components (κ = 1e6 each) and 100 did
  // not converge within 20,000 iterations (R̂ of K 1.07). The uniform prior (the default) tells them apart.
  for (const auto& [n, seed] : {std::pair{std::size_t{12}, 5u}, std::pair{std::size_t{30}, 5u}, std::pair{std::size_t{100}, 6u}}) {
    const auto poses = one_family(n, 100.0, seed);
    const auto r = garrt::dpmm::fit(poses, FitOptions{});
    EXPECT_TRUE(r.converged) << n << " poses";
    EXPECT_LT(r.iterations, 2000) << n << " poses";
    ASSERT_EQ(r.summary.mixture.size(), 1u) << n << " poses";
    // κ's ML estimate from n points: relative standard error about 1/sqrt(1.5 n) (≤ 24 % at n = 12); 3.5 of them.
    const double kappa = r.summary.mixture.component(0).kappa();
    EXPECT_NEAR(std::log(kappa / 100.0), 0.0, 3.5 / std::sqrt(1.5 * n)) << n << " poses, kappa " << kappa;
  }
  // The thesis's prior, same 30 poses, a fixed 1,000 iterations: the partition of least Binder loss
  // is many one-pose components (the reason for the change; docs/fitting.md).
  FitOptions o;
  o.mean_prior = garrt::dpmm::MeanPrior::kData;
  o.iterations = 1000;
  const auto r = garrt::dpmm::fit(one_family(30, 100.0, 5), o);
  EXPECT_GE(r.summary.mixture.size(), 10u);
}

// FitOptions::validate() names the field for C++ callers (it named garrt-fit's options, which a
// caller of the library has not got); garrt-fit translates them back (tests/tools).
TEST(FitOptions, ValidateNamesTheFields) {
  auto what = [](const FitOptions& o) {
    try {
      o.validate();
    } catch (const garrt::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  FitOptions o;
  EXPECT_EQ(what(o), "(no error)");
  o.burn_in = -1;
  EXPECT_EQ(what(o), "garrt::dpmm::FitOptions: burn_in: must be >= 0, got -1");
  o.burn_in = 20;
  o.iterations = 20;
  EXPECT_EQ(what(o), "garrt::dpmm::FitOptions: burn_in: must be smaller than iterations: got burn_in 20 and iterations 20");
  o = FitOptions();
  o.max_iterations = 0;
  EXPECT_EQ(what(o), "garrt::dpmm::FitOptions: max_iterations: must be >= 1, got 0");
  o = FitOptions();
  o.kappa_prior_a = 4.7;
  o.kappa_prior_b = 5.0;
  EXPECT_EQ(what(o), "garrt::dpmm::FitOptions: kappa_prior: needs a > b > 0 (the prior is improper otherwise), got a = 4.7, b = 5");
  o = FitOptions();
  o.min_weight = 1.5;
  EXPECT_EQ(what(o), "garrt::dpmm::FitOptions: min_weight: must be auto or in [0, 1), got 1.5");
}
