#pragma once
/// @file
/// The fit facade: C chains of the Gibbs sampler on threads, stopping after N iterations or when
/// rank-normalised split-R̂ < 1.01 for K, the log-posterior and α; then the summary density and a
/// JSON record of everything needed to repeat and judge the fit.

#include <chrono>
#include <exception>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/dpmm/data.hpp"
#include "garrt/dpmm/diagnostics.hpp"
#include "garrt/dpmm/gibbs.hpp"
#include "garrt/dpmm/options.hpp"
#include "garrt/dpmm/priors.hpp"
#include "garrt/dpmm/summary.hpp"
#include "garrt/geometry/pose.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::dpmm {

/// One row of the trace: a chain's state after an iteration.
struct TraceRow {
  int iteration = 0;
  int chain = 0;
  int k = 0;
  int k_above = 0;  ///< components with weight ≥ min_weight
  double alpha = 0.0;
  double log_likelihood = 0.0;
  double log_posterior = 0.0;
  double seconds = 0.0;  ///< since the chain started
};

/// Called from the calling thread after every block of iterations.
struct Progress {
  int iteration;      ///< iterations done per chain
  int max_iteration;  ///< the cap (the fixed count, or max_iterations under auto)
  int k;              ///< K of chain 0
  double log_posterior;  ///< of chain 0
  double seconds;
};
using ProgressCallback = std::function<void(const Progress&)>;

/// What a fit returns.
struct FitResult {
  Summarised summary;           ///< the density and each point's component in it
  nlohmann::json record;        ///< settings, seed, iterations, timings, R̂/ESS, posterior of K
  std::vector<TraceRow> trace;  ///< every iteration of every chain
  bool converged = true;        ///< R̂ of K, log-posterior and α below target at the end of the run
  int iterations = 0;           ///< per chain
  int burn_in = 0;
  double seconds = 0.0;
};

namespace detail {

inline std::vector<std::vector<double>> post_burn_in(const std::vector<TraceRow>& trace, int chains, int burn_in,
                                                     int iterations, double TraceRow::*field) {
  std::vector<std::vector<double>> out(chains);
  for (const auto& r : trace)
    if (r.iteration > burn_in && r.iteration <= iterations) out[r.chain].push_back(r.*field);
  return out;
}

inline std::vector<std::vector<double>> post_burn_in_k(const std::vector<TraceRow>& trace, int chains, int burn_in,
                                                       int iterations) {
  std::vector<std::vector<double>> out(chains);
  for (const auto& r : trace)
    if (r.iteration > burn_in && r.iteration <= iterations) out[r.chain].push_back(static_cast<double>(r.k));
  return out;
}

struct ChainRun {
  GibbsSampler sampler;
  stats::Engine rng;
  std::vector<TraceRow> trace;
  std::vector<std::vector<std::int32_t>> partitions;
  std::vector<int> partition_iterations;
  int thin = 1;
  std::chrono::steady_clock::time_point start;
  double seconds = 0.0;
};

}  // namespace detail

/// Fits the DP Gaussian × vMF mixture to poses (units carried into the density).
/// @throws InvalidArgument for invalid options or data.
inline FitResult fit(const std::vector<geometry::Pose>& poses, const FitOptions& opt, const std::string& units = "cm",
                     const ProgressCallback& progress = {}) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const FitData data = make_fit_data(poses, opt.orientation_model);
  const KappaPrior kprior(opt.kappa_prior_a, opt.kappa_prior_b);
  // The Binder summary needs an n × n similarity matrix: past max_binder_points, use `final`.
  const bool binder_fallback = opt.summary == Summary::kBinder && static_cast<int>(data.size()) > opt.max_binder_points;
  const Summary summary_kind = binder_fallback ? Summary::kFinal : opt.summary;
  const bool keep_partitions = summary_kind == Summary::kBinder;
  std::vector<detail::ChainRun> runs;
  runs.reserve(opt.chains);
  for (int c = 0; c < opt.chains; ++c) {
    runs.push_back({GibbsSampler(data, opt, kprior), stats::make_engine(opt.seed, static_cast<std::uint64_t>(c)), {}, {}, {}, 1, {}, 0.0});
    runs.back().sampler.initialize(runs.back().rng, opt.initial_clusters);
  }
  const int cap = opt.iterations ? *opt.iterations : opt.max_iterations;
  const int block = opt.iterations ? std::min(*opt.iterations, 50) : opt.check_every;
  auto run_chain = [&](int c, int from, int to) {
    auto& r = runs[c];
    if (from == 0) r.start = std::chrono::steady_clock::now();
    for (int it = from + 1; it <= to; ++it) {
      r.sampler.iterate(r.rng);
      TraceRow row;
      row.iteration = it;
      row.chain = c;
      row.k = r.sampler.state().k();
      row.k_above = r.sampler.k_above(opt.min_weight);
      row.alpha = r.sampler.state().hyper.alpha;
      row.log_likelihood = r.sampler.log_likelihood();
      row.log_posterior = r.sampler.log_posterior(row.log_likelihood);
      row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
      r.trace.push_back(row);
      if (keep_partitions && it % r.thin == 0) {
        r.partitions.push_back(r.sampler.state().assign);
        r.partition_iterations.push_back(it);
        if (static_cast<int>(r.partitions.size()) >= 2 * opt.max_stored_partitions) {
          // Keep every other stored partition and store half as often: memory stays bounded and
          // the kept ones stay evenly spaced whatever the final length.
          std::vector<std::vector<std::int32_t>> kept;
          std::vector<int> kept_it;
          for (std::size_t i = 1; i < r.partitions.size(); i += 2) {
            kept.push_back(std::move(r.partitions[i]));
            kept_it.push_back(r.partition_iterations[i]);
          }
          r.partitions = std::move(kept);
          r.partition_iterations = std::move(kept_it);
          r.thin *= 2;
        }
      }
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
  };

  std::vector<TraceRow> all;
  int done = 0;
  bool converged = false;
  std::map<std::string, double> rhat, ess;
  auto diagnose = [&](int iterations, int burn_in) {
    std::vector<TraceRow> rows;
    for (const auto& r : runs) rows.insert(rows.end(), r.trace.begin(), r.trace.end());
    const auto k = detail::post_burn_in_k(rows, opt.chains, burn_in, iterations);
    const auto lp = detail::post_burn_in(rows, opt.chains, burn_in, iterations, &TraceRow::log_posterior);
    const auto al = detail::post_burn_in(rows, opt.chains, burn_in, iterations, &TraceRow::alpha);
    rhat = {{"k", split_rhat(k)}, {"log_posterior", split_rhat(lp)}, {"alpha", split_rhat(al)}};
    ess = {{"k", bulk_ess(k)}, {"log_posterior", bulk_ess(lp)}, {"alpha", bulk_ess(al)}};
    bool ok = true;
    for (const auto& [name, v] : rhat) ok = ok && v < opt.rhat_target;
    return ok;
  };
  while (done < cap) {
    const int to = std::min(cap, done + block);
    const int nthreads = std::min(opt.threads, opt.chains);
    std::vector<std::thread> pool;
    // An exception must not escape a worker (std::terminate): keep it and rethrow after the join.
    std::vector<std::exception_ptr> failed(static_cast<std::size_t>(nthreads));
    for (int t = 1; t < nthreads; ++t)
      pool.emplace_back([&, t] {
        try {
          for (int c = t; c < opt.chains; c += nthreads) run_chain(c, done, to);
        } catch (...) {
          failed[static_cast<std::size_t>(t)] = std::current_exception();
        }
      });
    try {
      for (int c = 0; c < opt.chains; c += nthreads) run_chain(c, done, to);
    } catch (...) {
      failed[0] = std::current_exception();
    }
    for (auto& th : pool) th.join();
    for (const auto& e : failed) {
      if (e) std::rethrow_exception(e);
    }
    done = to;
    if (progress) {
      const auto& last = runs[0].trace.back();
      progress({done, cap, last.k, last.log_posterior,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
    }
    if (!opt.iterations && done >= opt.min_iterations && done / 2 >= 4) {
      if (diagnose(done, done / 2)) {
        converged = true;
        break;
      }
    }
  }
  const int iterations = done;
  const int burn_in = opt.burn_in ? std::min(*opt.burn_in, iterations - 1) : iterations / 2;
  if (iterations - burn_in >= 4) {
    const bool ok = diagnose(iterations, burn_in);
    if (opt.iterations) converged = ok;
  }
  for (const auto& r : runs) all.insert(all.end(), r.trace.begin(), r.trace.end());

  // The best chain: highest mean log-posterior after burn-in.
  int best = 0;
  double best_lp = -std::numeric_limits<double>::infinity();
  std::map<int, double> k_posterior;
  double post_draws = 0.0;
  for (int c = 0; c < opt.chains; ++c) {
    double s = 0.0;
    int cnt = 0;
    for (const auto& row : runs[c].trace)
      if (row.iteration > burn_in) {
        s += row.log_posterior;
        ++cnt;
        k_posterior[row.k_above] += 1.0;
        post_draws += 1.0;
      }
    const double m = cnt ? s / cnt : runs[c].trace.back().log_posterior;
    if (m > best_lp) {
      best_lp = m;
      best = c;
    }
  }
  FitResult result{summarise_state(runs[best].sampler.state(), data, opt.orientation_model, opt.min_weight, units),
                   {}, std::move(all), converged, iterations, burn_in, 0.0};
  std::size_t binder_index = 0, binder_candidates = 0;
  if (summary_kind == Summary::kBinder) {
    std::vector<std::vector<std::int32_t>> parts;
    for (auto& r : runs)
      for (std::size_t i = 0; i < r.partitions.size(); ++i)
        if (r.partition_iterations[i] > burn_in) parts.push_back(std::move(r.partitions[i]));
    if (!parts.empty()) {
      binder_candidates = parts.size();
      binder_index = least_binder_loss(parts, data.size());
      // Relabel the slot indices of that partition 0..K−1.
      std::map<std::int32_t, int> relabel;
      std::vector<int> labels(data.size());
      for (std::size_t i = 0; i < data.size(); ++i) {
        const auto [it, inserted] = relabel.try_emplace(parts[binder_index][i], static_cast<int>(relabel.size()));
        labels[i] = it->second;
      }
      result.summary = refit_partition(labels, data, opt.orientation_model, opt.min_weight, units);
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json& j = result.record;
  j["method"] = "Dirichlet-process Gaussian x vMF mixture, Gibbs sampling (Neal 2000 alg. 8, ReUse aux)";
  j["n"] = data.size();
  j["settings"] = {{"mode", std::string(to_string(opt.mode))},
                   {"combine", std::string(to_string(opt.combine))},
                   {"orientation_model", std::string(density::to_string(opt.orientation_model))},
                   {"iterations", opt.iterations ? nlohmann::json(*opt.iterations) : nlohmann::json("auto")},
                   {"min_iterations", opt.min_iterations},
                   {"max_iterations", opt.max_iterations},
                   {"rhat_target", opt.rhat_target},
                   {"burn_in", opt.burn_in ? nlohmann::json(*opt.burn_in) : nlohmann::json("half")},
                   {"chains", opt.chains},
                   {"auxiliary", opt.auxiliary},
                   {"initial_clusters", opt.initial_clusters},
                   {"kappa_prior", {opt.kappa_prior_a, opt.kappa_prior_b}},
                   {"min_weight", opt.min_weight},
                   {"summary", std::string(to_string(opt.summary))}};
  j["seed"] = opt.seed;
  j["iterations_per_chain"] = iterations;
  j["burn_in"] = burn_in;
  j["wall_time_s"] = result.seconds;
  j["chain_seconds"] = nlohmann::json::array();
  for (const auto& r : runs) j["chain_seconds"].push_back(r.seconds);
  j["diagnostics"] = {{"rhat", rhat}, {"ess", ess}, {"converged", converged}};
  nlohmann::json kp = nlohmann::json::object();
  for (const auto& [k, cnt] : k_posterior) kp[std::to_string(k)] = cnt / std::max(post_draws, 1.0);
  j["posterior_k_above_min_weight"] = kp;
  j["summary"] = {{"kind", std::string(to_string(summary_kind))},
                  {"best_chain", best},
                  {"components", result.summary.mixture.size()},
                  {"dropped_below_min_weight", result.summary.dropped}};
  if (summary_kind == Summary::kBinder) j["summary"]["binder_candidates"] = binder_candidates;
  if (binder_fallback) {
    j["summary"]["note"] = "binder requested, but n = " + std::to_string(data.size()) + " > " +
                           std::to_string(opt.max_binder_points) + ": final used instead";
  }
  j["data_regularisation"] = data.regularisation;
  return result;
}

}  // namespace garrt::dpmm
