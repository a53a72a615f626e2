// The fit driver (fit.hpp): chains on a thread pool, the split-R̂ stopping rule, the summary and
// the JSON record. Every step draws from the chains' own engines in the same order whatever the
// thread count.

#include "garrt/dpmm/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <exception>
#include <limits>
#include <map>
#include <thread>
#include <utility>

#include "garrt/dpmm/data.hpp"
#include "garrt/dpmm/diagnostics.hpp"
#include "garrt/dpmm/chain.hpp"
#include "garrt/dpmm/priors.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::dpmm {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// One chain: its sampler, engine, trace and (for the Binder summary) the partitions it stored.
struct ChainRun {
  Chain sampler;
  stats::Engine rng;
  std::vector<TraceRow> trace;
  std::vector<std::vector<std::int32_t>> partitions;
  std::vector<int> partition_iterations;
  int thin = 1;
  Clock::time_point start;
  double seconds = 0.0;
};

/// The settings every step of the driver needs, fixed before the chains start.
struct Plan {
  const FitOptions& opt;
  int min_iterations;    ///< auto: never stop before
  int cap;               ///< iterations per chain at most
  int block;             ///< iterations between synchronisations (progress, R̂ checks)
  bool keep_partitions;  ///< the Binder summary is used
};

/// R̂ and bulk ESS of K, the log-posterior and α, as last computed.
struct Diagnostics {
  std::map<std::string, double> rhat, ess;
};

/// What the sampling loop ends with.
struct RunOutcome {
  int iterations = 0;      ///< per chain
  int burn_in = 0;
  bool converged = false;
  std::optional<int> singletons_from;  ///< singleton moves ran after this iteration
};

/// The best chain (highest mean log-posterior after burn-in) and the posterior of K kept by min_weight.
struct ChainChoice {
  int best = 0;
  std::map<int, double> k_posterior;  ///< draw counts
  double post_draws = 0.0;
};

/// What the Binder summary did (for the record).
struct BinderOutcome {
  std::size_t candidates = 0;
};

// ---- the chains ----

std::vector<ChainRun> start_chains(const FitData& data, const FitOptions& opt, const KappaPrior& kprior) {
  std::vector<ChainRun> runs;
  runs.reserve(opt.chains);
  for (int c = 0; c < opt.chains; ++c) {
    runs.push_back({Chain(data, opt, kprior, static_cast<std::uint64_t>(c)), stats::make_engine(opt.seed, static_cast<std::uint64_t>(c)), {}, {}, {}, 1, {}, 0.0});
    runs.back().sampler.initialize(runs.back().rng, opt.initial_clusters);
  }
  return runs;
}

/// Keeps every other stored partition and stores half as often: memory stays bounded and the kept
/// ones stay evenly spaced whatever the final length.
void thin_partitions(ChainRun& r) {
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

TraceRow trace_row(const Chain& s, int iteration, int chain, std::optional<double> min_weight,
                   Clock::time_point start) {
  TraceRow row;
  row.iteration = iteration;
  row.chain = chain;
  row.k = s.state().k();
  row.k_above = s.k_above(min_weight);
  row.alpha = s.state().hyper.alpha;
  row.beta = s.state().hyper.beta;
  row.log_likelihood = s.log_likelihood();
  row.log_posterior = s.log_posterior(row.log_likelihood);
  row.seconds = seconds_since(start);
  return row;
}

/// Iterations from + 1 .. to of chain c.
void run_chain(ChainRun& r, int c, int from, int to, const Plan& plan) {
  if (from == 0) r.start = Clock::now();
  for (int it = from + 1; it <= to; ++it) {
    r.sampler.iterate(r.rng);
    r.trace.push_back(trace_row(r.sampler, it, c, plan.opt.min_weight, r.start));
    if (plan.keep_partitions && it % r.thin == 0) {
      r.partitions.push_back(r.sampler.state().assign);
      r.partition_iterations.push_back(it);
      if (static_cast<int>(r.partitions.size()) >= 2 * plan.opt.max_stored_partitions) thin_partitions(r);
    }
  }
  r.seconds = seconds_since(r.start);
}

/// Runs every chain from `from` to `to` on min(threads, chains) threads, chain c on thread
/// c mod threads (the calling thread is thread 0). An exception must not escape a worker
/// (std::terminate): each is kept and the first (by thread) rethrown after the join.
void run_block(std::vector<ChainRun>& runs, int from, int to, const Plan& plan) {
  const int chains = plan.opt.chains;
  const int nthreads = std::min(plan.opt.threads, chains);
  // Threads left over by the chains go to the shards of each chain (split–merge only).
  for (auto& r : runs) r.sampler.set_threads(std::max(1, plan.opt.threads / nthreads));
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(nthreads));
  auto work = [&](int t) {
    try {
      for (int c = t; c < chains; c += nthreads) run_chain(runs[c], c, from, to, plan);
    } catch (...) {
      failed[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  for (int t = 1; t < nthreads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (const auto& e : failed) {
    if (e) std::rethrow_exception(e);
  }
}

// ---- the stopping rule ----

/// Per chain, `field` of the draws burn_in < iteration ≤ iterations.
std::vector<std::vector<double>> post_burn_in(const std::vector<ChainRun>& runs, int burn_in, int iterations,
                                              double (*field)(const TraceRow&)) {
  std::vector<std::vector<double>> out(runs.size());
  for (const auto& run : runs)
    for (const auto& r : run.trace)
      if (r.iteration > burn_in && r.iteration <= iterations) out[r.chain].push_back(field(r));
  return out;
}

/// Computes R̂ and ESS of K, the log-posterior and α over burn_in < iteration ≤ iterations into
/// `d`; returns whether every R̂ is below the target.
bool diagnose(const std::vector<ChainRun>& runs, const FitOptions& opt, int iterations, int burn_in, Diagnostics& d) {
  const auto k = post_burn_in(runs, burn_in, iterations, [](const TraceRow& r) { return static_cast<double>(r.k); });
  const auto lp = post_burn_in(runs, burn_in, iterations, [](const TraceRow& r) { return r.log_posterior; });
  const auto al = post_burn_in(runs, burn_in, iterations, [](const TraceRow& r) { return r.alpha; });
  d.rhat = {{"k", split_rhat(k)}, {"log_posterior", split_rhat(lp)}, {"alpha", split_rhat(al)}};
  d.ess = {{"k", bulk_ess(k)}, {"log_posterior", bulk_ess(lp)}, {"alpha", bulk_ess(al)}};
  bool ok = true;
  for (const auto& [name, v] : d.rhat) ok = ok && v < opt.rhat_target;
  for (const auto& [name, v] : d.ess) ok = ok && v >= opt.min_ess;
  return ok;
}

Progress progress_of(const std::vector<ChainRun>& runs, int done, int cap, const Diagnostics* diag, double seconds) {
  const auto& last = runs[0].trace.back();
  Progress p{done, cap, last.k, last.log_posterior, seconds, {}, std::numeric_limits<double>::quiet_NaN()};
  for (const auto& r : runs) p.k_per_chain.push_back(r.trace.back().k);
  if (diag) {
    p.rhat = 0.0;
    for (const auto& [name, v] : diag->rhat) p.rhat = std::max(p.rhat, v);
  }
  return p;
}

/// The first draw the rule looks at is the one after this: half of the draws, or of those after
/// the singleton moves started at iteration `from` (0: at the start or never).
int window_start(int done, int from) { return from + (done - from) / 2; }

/// Singleton moves on in every chain from iteration `done` on; the partitions stored for the
/// Binder summary are dropped (all are burn-in now) and stored at every iteration again.
void start_singletons(std::vector<ChainRun>& runs, int done, RunOutcome& out) {
  for (auto& r : runs) {
    r.sampler.set_singletons(true);
    r.partitions.clear();
    r.partition_iterations.clear();
    r.thin = 1;
  }
  out.singletons_from = done;
}

/// Runs the chains block by block until the cap or, under "auto", until the R̂ check passes (at
/// most every block, from min_iterations on, over the second half of the draws — of those after
/// the singleton moves started, when they did); then fixes the burn-in and computes the final
/// diagnostics (which decide `converged` for a fixed count). Under Singletons::kAuto the first
/// failed check at kSingletonsAfter iterations or later — if at least kSingletonsMinDraws
/// iterations remain — turns the singleton moves on in every chain: each chain is from there a
/// Markov chain with one fixed kernel that keeps the posterior, started where it was. The draws
/// before the switch are burn-in, and so is the first half of those after it (the rule's "second
/// half", counted from the switch); the stored partitions start afresh.
RunOutcome run_chains(std::vector<ChainRun>& runs, const Plan& plan, const ProgressCallback& progress,
                      Clock::time_point t0, Diagnostics& diag) {
  const FitOptions& opt = plan.opt;
  RunOutcome out;
  if (runs[0].sampler.singletons()) out.singletons_from = 0;
  const bool may_start =
      opt.singletons == Singletons::kAuto && !opt.iterations && opt.moves_or_default() != Moves::kGibbs;
  int done = 0;
  while (done < plan.cap) {
    const int to = std::min(plan.cap, done + plan.block);
    run_block(runs, done, to, plan);
    done = to;
    const int from = out.singletons_from.value_or(0);
    const int burn = window_start(done, from);
    const int floor = from > 0 ? FitOptions::kSingletonsMinDraws : 0;
    bool checked = false;
    if (!opt.iterations && done >= plan.min_iterations && done - from >= floor &&
        std::min(done / 2, done - burn) >= 4) {
      checked = true;
      out.converged = diagnose(runs, opt, done, burn, diag);
    }
    if (progress) progress(progress_of(runs, done, plan.cap, checked ? &diag : nullptr, seconds_since(t0)));
    if (out.converged) break;
    if (checked && may_start && !out.singletons_from && done >= FitOptions::kSingletonsAfter &&
        done + FitOptions::kSingletonsMinDraws <= plan.cap)
      start_singletons(runs, done, out);
  }
  out.iterations = done;
  const int from = out.singletons_from.value_or(0);
  out.burn_in = opt.burn_in ? std::min(std::max(*opt.burn_in, from), out.iterations - 1)
                            : window_start(out.iterations, from);
  if (out.iterations - out.burn_in >= 4) {
    const bool ok = diagnose(runs, opt, out.iterations, out.burn_in, diag);
    if (opt.iterations) out.converged = ok;
  }
  return out;
}

// ---- the summary ----

ChainChoice choose_chain(const std::vector<ChainRun>& runs, int burn_in) {
  ChainChoice choice;
  double best_lp = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < static_cast<int>(runs.size()); ++c) {
    double s = 0.0;
    int cnt = 0;
    for (const auto& row : runs[c].trace)
      if (row.iteration > burn_in) {
        s += row.log_posterior;
        ++cnt;
        choice.k_posterior[row.k_above] += 1.0;
        choice.post_draws += 1.0;
      }
    const double m = cnt ? s / cnt : runs[c].trace.back().log_posterior;
    if (m > best_lp) {
      best_lp = m;
      choice.best = c;
    }
  }
  return choice;
}

/// Replaces `summary` by the refitted partition of least Binder loss among the partitions stored
/// after burn-in (moved out of the runs); leaves it alone when there is none.
BinderOutcome binder_summary(std::vector<ChainRun>& runs, int burn_in, const FitData& data, const FitOptions& opt,
                             const std::string& units, Summarised& summary) {
  BinderOutcome out;
  std::vector<std::vector<std::int32_t>> parts;
  for (auto& r : runs)
    for (std::size_t i = 0; i < r.partitions.size(); ++i)
      if (r.partition_iterations[i] > burn_in) parts.push_back(std::move(r.partitions[i]));
  if (parts.empty()) return out;
  out.candidates = parts.size();
  const std::size_t index = least_binder_loss(parts, data.size());
  // Relabel the slot indices of that partition 0..K−1.
  std::map<std::int32_t, int> relabel;
  std::vector<int> labels(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    const auto [it, inserted] = relabel.try_emplace(parts[index][i], static_cast<int>(relabel.size()));
    labels[i] = it->second;
  }
  summary = refit_partition(labels, data, opt.orientation_model, opt.min_weight, units);
  return out;
}

// ---- the record ----

nlohmann::json settings_record(const FitOptions& opt) {
  return {{"mode", std::string(to_string(opt.mode))},
          {"combine", std::string(to_string(opt.combine))},
          {"orientation_model", std::string(density::to_string(opt.orientation_model))},
          {"iterations", opt.iterations ? nlohmann::json(*opt.iterations) : nlohmann::json("auto")},
          {"moves", std::string(to_string(opt.moves_or_default()))},
          {"min_iterations", opt.min_iterations_or_default()},
          {"min_ess", opt.min_ess},
          {"max_iterations", opt.max_iterations},
          {"rhat_target", opt.rhat_target},
          {"burn_in", opt.burn_in ? nlohmann::json(*opt.burn_in) : nlohmann::json("half")},
          {"chains", opt.chains},
          {"auxiliary", opt.auxiliary},
          {"singletons", std::string(to_string(opt.singletons))},
          {"broad_peels", opt.broad_peels_on()},
          {"initial_clusters", opt.initial_clusters},
          {"kappa_prior", {opt.kappa_prior_a, opt.kappa_prior_b}},
          {"mean_prior", to_string(opt.mean_prior)},
          {"min_weight", opt.min_weight ? nlohmann::json(*opt.min_weight) : nlohmann::json("auto")},
          {"summary", std::string(to_string(opt.summary))}};
}

struct RecordInputs {
  const FitData& data;
  const FitOptions& opt;
  const std::vector<ChainRun>& runs;
  const Diagnostics& diag;
  const ChainChoice& choice;
  Summary summary_kind;
  bool binder_fallback;
  BinderOutcome binder;
};

nlohmann::json make_record(const RecordInputs& in, const FitResult& result) {
  const FitOptions& opt = in.opt;
  nlohmann::json j;
  const bool sm = opt.moves_or_default() != Moves::kGibbs;
  j["method"] = sm ? "Dirichlet-process Gaussian x vMF mixture, split-merge MCMC (restricted sweeps, launch-allocated "
                     "split-merge Metropolis-Hastings moves)"
                   : "Dirichlet-process Gaussian x vMF mixture, Gibbs sampling (Neal 2000 alg. 8, ReUse aux)";
  if (sm) {
    long c[4] = {0, 0, 0, 0}, p[4] = {0, 0, 0, 0}, b[4] = {0, 0, 0, 0};
    for (const auto& r : in.runs) {
      c[0] += r.sampler.splits_proposed();
      c[1] += r.sampler.splits_accepted();
      c[2] += r.sampler.merges_proposed();
      c[3] += r.sampler.merges_accepted();
      for (int t = 0; t < 4; ++t) p[t] += r.sampler.peel_counts()[t];
      for (int t = 0; t < 4; ++t) b[t] += r.sampler.singleton_counts()[t];
    }
    j["moves"] = {{"splits_proposed", c[0]}, {"splits_accepted", c[1]}, {"merges_proposed", c[2]},
                  {"merges_accepted", c[3]}};
    if (opt.moves_or_default() == Moves::kSplitMergePeel || opt.broad_peels_on()) {
      j["moves"]["peel_splits_proposed"] = p[0];
      j["moves"]["peel_splits_accepted"] = p[1];
      j["moves"]["peel_merges_proposed"] = p[2];
      j["moves"]["peel_merges_accepted"] = p[3];
    }
    if (result.singletons_from) {
      j["moves"]["births_proposed"] = b[0];
      j["moves"]["births_accepted"] = b[1];
      j["moves"]["deaths_proposed"] = b[2];
      j["moves"]["deaths_accepted"] = b[3];
    }
  }
  j["n"] = in.data.size();
  j["settings"] = settings_record(opt);
  j["seed"] = opt.seed;
  j["iterations_per_chain"] = result.iterations;
  j["burn_in"] = result.burn_in;
  // After which iteration the chains ran singleton moves (0: from the start; absent: never).
  if (result.singletons_from) j["singletons_from"] = *result.singletons_from;
  j["wall_time_s"] = result.seconds;
  j["chain_seconds"] = nlohmann::json::array();
  for (const auto& r : in.runs) j["chain_seconds"].push_back(r.seconds);
  j["diagnostics"] = {{"rhat", in.diag.rhat}, {"ess", in.diag.ess}, {"converged", result.converged}};
  nlohmann::json kp = nlohmann::json::object();
  for (const auto& [k, cnt] : in.choice.k_posterior) kp[std::to_string(k)] = cnt / std::max(in.choice.post_draws, 1.0);
  j["posterior_k_above_min_weight"] = kp;
  j["summary"] = {{"kind", std::string(to_string(in.summary_kind))},
                  {"best_chain", in.choice.best},
                  {"components", result.summary.mixture.size()},
                  {"dropped_below_min_weight", result.summary.dropped}};
  if (in.summary_kind == Summary::kBinder) j["summary"]["binder_candidates"] = in.binder.candidates;
  if (in.binder_fallback) {
    j["summary"]["note"] = "binder requested, but n = " + std::to_string(in.data.size()) + " > " +
                           std::to_string(opt.max_binder_points) + ": final used instead";
  }
  j["data_regularisation"] = in.data.regularisation;
  return j;
}

}  // namespace

FitResult fit(const std::vector<geometry::Pose>& poses, const FitOptions& opt, const std::string& units,
              const ProgressCallback& progress) {
  opt.validate();
  const auto t0 = Clock::now();
  const FitData data = make_fit_data(poses, opt.orientation_model, opt.mean_prior);
  const KappaPrior kprior(opt.kappa_prior_a, opt.kappa_prior_b);
  // The Binder summary needs an n × n similarity matrix: past max_binder_points, use `final`.
  const bool binder_fallback = opt.summary == Summary::kBinder && static_cast<int>(data.size()) > opt.max_binder_points;
  const Summary summary_kind = binder_fallback ? Summary::kFinal : opt.summary;
  const Plan plan{opt, opt.min_iterations_or_default(), opt.iterations ? *opt.iterations : opt.max_iterations,
                  opt.iterations ? std::min(*opt.iterations, 50) : opt.check_every_or_default(),
                  summary_kind == Summary::kBinder};

  std::vector<ChainRun> runs = start_chains(data, opt, kprior);
  Diagnostics diag;
  const RunOutcome run = run_chains(runs, plan, progress, t0, diag);
  std::vector<TraceRow> all;
  for (const auto& r : runs) all.insert(all.end(), r.trace.begin(), r.trace.end());

  const ChainChoice choice = choose_chain(runs, run.burn_in);
  FitResult result{summarise_state(runs[choice.best].sampler.state(), data, opt.orientation_model, opt.min_weight, units),
                   {}, std::move(all), run.converged, run.iterations, run.burn_in, 0.0, run.singletons_from};
  BinderOutcome binder;
  if (summary_kind == Summary::kBinder) binder = binder_summary(runs, run.burn_in, data, opt, units, result.summary);
  result.seconds = seconds_since(t0);
  result.record = make_record({data, opt, runs, diag, choice, summary_kind, binder_fallback, binder}, result);
  return result;
}

}  // namespace garrt::dpmm
