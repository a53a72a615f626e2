// garrt-fit — fit a Dirichlet-process Gaussian × vMF mixture to wrist poses (thesis ch. 3).

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "garrt/density/density_json.hpp"
#include "garrt/dpmm/fit.hpp"
#include "garrt/dpmm/fit_io.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/io/pose_csv.hpp"
#include "garrt/io/sha256.hpp"
#include "fit_options.hpp"
#include "tool_common.hpp"

namespace {

/// An R̂ as the messages print it: three decimals, "inf" where the chains disagree outright (the
/// JSON writes that as null).
std::string rhat_text(const nlohmann::json& r) {
  if (r.is_null()) return "inf";  // the record holds an infinite R̂ as null
  if (!r.is_number()) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << r.get<double>();
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  garrt::dpmm::FitOptions o;
  std::string input, output, assignments, trace, mode = "joint", combine = "product", summary = "binder";
  std::string orientation = "antipodal-vmf", mean_prior = "uniform", iterations = "auto", units = "cm", moves, min_weight = "auto", object;
  std::optional<double> min_quality;
  std::vector<double> kappa_prior;
  int burn_in = -1;
  bool quiet = false;
  o.threads = garrt::tools::default_threads();
  CLI::App app{"Fit a Dirichlet-process mixture of 3-D Gaussians x von Mises-Fisher distributions on unit\n"
               "quaternions to wrist poses, by MCMC (split-merge moves; --moves gibbs: single-site Gibbs); the number of\n"
               "components is inferred.",
               "garrt-fit"};
  app.add_option("poses", input, "pose CSV: x,y,z,qw,qx,qy,qz[,quality][,...]")->required();
  app.add_option("-o,--output", output, "density JSON to write")->required();
  app.add_option("--min-quality", min_quality, "fit only rows with quality >= Q (needs a quality column)")
      ->check(garrt::tools::kFinite);
  app.add_option("--mode", mode, "what decides assignments: joint, position or orientation")
      ->check(CLI::IsMember({"joint", "position", "orientation"}))
      ->capture_default_str();
  app.add_option("--combine", combine, "product (joint likelihood) or thesis (normalised, mixed 0.5/0.5)")
      ->check(CLI::IsMember({"product", "thesis"}))
      ->capture_default_str();
  app.add_option("--orientation-model", orientation, "antipodal-vmf (q = -q) or vmf (the thesis's)")
      ->check(CLI::IsMember({"antipodal-vmf", "vmf"}))
      ->capture_default_str();
  app.add_option("--moves", moves,
                 "split-merge (default for --mode joint --combine product), split-merge-peel (a peel move after "
                 "each split-merge move: for maps of continuous grasp families, docs/fitting.md) or gibbs "
                 "(single-site, the thesis's variants' default)");
  bool singletons_on = false, singletons_off = false;
  auto* on = app.add_flag("--singletons", singletons_on,
                          "split-merge moves: n singleton births and deaths per iteration (a point to a component of "
                          "its own and back; docs/fitting.md) from the start. Default (under --iterations auto): from "
                          "the first failed check of the stopping rule at 1000 iterations or later");
  app.add_flag("--no-singletons", singletons_off, "never singleton moves")->excludes(on);
  bool no_broad_peels = false;
  app.add_flag("--no-broad-peels", no_broad_peels,
               "split-merge: no peel moves on broad components (kappa < 3; the defaults before 2026-12-24, "
               "docs/fitting.md)");
  app.add_option("--iterations", iterations, "iterations per chain, or auto (stop at split-Rhat < 1.01)")
      ->capture_default_str();
  app.add_option("--max-iterations", o.max_iterations, "auto: cap per chain")
      ->check(garrt::tools::kPositive)
      ->capture_default_str();
  app.add_option("--min-iterations", o.min_iterations, "auto: floor per chain (default 100 under split-merge, 400 under gibbs, at most --max-iterations)")->check(garrt::tools::kPositive);
  app.add_option("--burn-in", burn_in, "iterations discarded per chain (default: half)")->check(garrt::tools::kNonNegative);
  app.add_option("--chains", o.chains, "independent chains")->check(garrt::tools::range(1, 64))->capture_default_str();
  app.add_option("--threads", o.threads, "threads (the result does not depend on it)")->check(garrt::tools::range(1, 1024));
  app.add_option("--seed", o.seed, "seed of every random stream")->check(garrt::tools::kSeed)->capture_default_str();
  app.add_option("--kappa-prior", kappa_prior, "a,b of the kappa prior C4(k)^a e^(bk), a > b > 0 (thesis: 5,4.7)")
      ->delimiter(',')
      ->expected(2)
      ->default_str(garrt::tools::pair_text(o.kappa_prior_a, o.kappa_prior_b));
  app.add_option("--mean-prior", mean_prior,
                 "prior of each component's mean orientation: uniform, or data (the thesis's: vMF at the ML "
                 "direction and concentration of all quaternions; shatters small single-family data sets, docs/fitting.md)")
      ->check(CLI::IsMember({"uniform", "data"}))
      ->capture_default_str();
  app.add_option("--auxiliary", o.auxiliary, "auxiliary components m (Neal's algorithm 8)")
      ->check(garrt::tools::range(1, 50))
      ->capture_default_str();
  app.add_option("--initial-clusters", o.initial_clusters,
                 "components each chain starts from (k-means++ seeds); 1 = all points in one (default)")
      ->check(garrt::tools::range(1, 100000));
  app.add_option("--min-weight", min_weight,
                 "drop components lighter than this, or auto (default): drop the lightest as long as together "
                 "they hold at most 5% of the poses, each under half the size-biased mean size and, unless of fewer than 13 points, under half the lightest kept");
  app.add_option("--summary", summary, "binder (least Binder loss partition, refitted; up to 4000 poses, final above, with a warning when asked for) or final (best chain's last state)")
      ->check(CLI::IsMember({"final", "binder"}))
      ->capture_default_str();
  app.add_option("--units", units, "length unit recorded in the density")->check(garrt::tools::kUtf8)->capture_default_str();
  app.add_option("--object", object,
                 "the object the poses grasp, recorded as fit.object: garrt-plan and garrt-view refuse the density "
                 "in a scene whose object has another name")
      ->check([](const std::string& v) {
        // the rule the density file's reader applies to fit.object (one line, no control characters)
        return v.empty() ? std::string("an empty object name") : garrt::density::fit_object_problem({{"object", v}});
      })
      ->check(garrt::tools::kUtf8);
  app.add_option("--assignments", assignments, "CSV: input columns + cluster + membership probabilities");
  app.add_option("--trace", trace, "CSV: iteration, chain, K, K above the min weight, alpha, beta, log-likelihood, log-posterior, seconds");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.footer("Examples:\n"
             "  garrt-fit grasps.csv -o density.json --min-quality 0.7\n"
             "  garrt-fit poses.csv -o d.json --iterations 15000 --kappa-prior 5,4.7 --mean-prior data --combine thesis --trace t.csv\n"
             "Exit status: 0 success, 2 bad usage or bad input, 1 no convergence under --iterations auto\n"
             "(the density is still written, with fit.diagnostics.converged = false) or another failure.");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-fit", [&] {
    garrt::tools::check_outputs(app, {{"-o", output}, {"--assignments", assignments}, {"--trace", trace}},
                                {{"input poses file", input}});
    o.mode = garrt::dpmm::mode_from_string(mode);
    o.combine = garrt::dpmm::combine_from_string(combine);
    o.summary = garrt::dpmm::summary_from_string(summary);
    o.orientation_model = garrt::density::orientation_model_from_string(orientation);
    o.mean_prior = garrt::dpmm::mean_prior_from_string(mean_prior, "--mean-prior");
    o.iterations = garrt::dpmm::parse_iterations(iterations);
    o.min_weight = garrt::dpmm::parse_min_weight(min_weight);
    if (!moves.empty()) o.moves = garrt::dpmm::moves_from_string(moves);
    if (singletons_on) o.singletons = garrt::dpmm::Singletons::kOn;
    if (singletons_off) o.singletons = garrt::dpmm::Singletons::kOff;
    if (no_broad_peels) o.broad_peels = false;
    if (burn_in >= 0) o.burn_in = burn_in;
    if (!kappa_prior.empty()) {
      o.kappa_prior_a = kappa_prior[0];
      o.kappa_prior_b = kappa_prior[1];
    }
    garrt::tools::validate_fit_options(o);
    const std::string text = garrt::tools::read_input([&] { return garrt::io::read_text_file(input); });
    const auto table = garrt::io::parse_pose_csv(text, input);
    const auto rows = garrt::dpmm::select_rows(table, min_quality, input);
    if (!assignments.empty()) garrt::dpmm::check_assignment_columns(table, input, "--assignments", false);
    std::vector<garrt::geometry::Pose> poses;
    for (std::size_t r : rows) poses.push_back(table.poses[r]);
    if (!quiet && app.count("--summary") > 0 && o.summary == garrt::dpmm::Summary::kBinder &&
        static_cast<int>(rows.size()) > o.max_binder_points) {
      // The default summary falls back quietly (the record says so); an explicit request is told.
      std::cerr << "garrt-fit: warning: --summary binder needs an n x n similarity matrix and is used up to "
                << o.max_binder_points << " poses; " << rows.size()
                << " are fitted, so the summary is 'final' (fit.summary.note says so)\n";
    }
    const bool tty = !quiet && ::isatty(STDERR_FILENO);
    const auto result = garrt::dpmm::fit(poses, o, units, [&](const garrt::dpmm::Progress& p) {
      if (!tty) return;
      const double eta = p.seconds / p.iteration * (p.max_iteration - p.iteration);
      std::string ks;
      for (int k : p.k_per_chain) ks += (ks.empty() ? "" : ",") + std::to_string(k);
      char rhat[32] = "-";
      if (p.rhat == p.rhat) std::snprintf(rhat, sizeof rhat, "%.3f", p.rhat);
      std::fprintf(stderr, "\rgarrt-fit: iteration %d/%d  K=%s  R-hat %s  %.0fs, at most %.0fs to go ", p.iteration,
                   p.max_iteration, ks.c_str(), rhat, p.seconds, eta);
    });
    if (tty) std::fprintf(stderr, "\n");
    nlohmann::json record = result.record;
    record["data"] = {{"file", garrt::tools::recorded_name(input)}, {"sha256", garrt::io::sha256_hex(text)}, {"rows", table.size()},
                      {"fitted", rows.size()}};
    if (min_quality) record["data"]["min_quality"] = *min_quality;
    if (!object.empty()) record["object"] = object;
    garrt::density::write_density(output, result.summary.mixture, record);
    if (!trace.empty()) garrt::dpmm::write_trace_csv(trace, result.trace);
    if (!assignments.empty()) garrt::dpmm::write_assignments_csv(assignments, table, rows, result.summary.mixture);
    if (!quiet) {
      std::cerr << "garrt-fit: " << rows.size() << " poses, " << o.chains << " chains x " << result.iterations
                << " iterations in " << result.seconds << " s; K = " << result.summary.mixture.size()
                << " (R-hat K " << rhat_text(record["diagnostics"]["rhat"]["k"]) << ", log-posterior "
                << rhat_text(record["diagnostics"]["rhat"]["log_posterior"]) << ")"
                << (result.singletons_from && *result.singletons_from > 0
                        ? "; singleton moves from iteration " + std::to_string(*result.singletons_from) + " on"
                        : "")
                << " -> " << output << '\n';
      if (result.summary.dropped > 0) {  // else only fit.summary.dropped_below_min_weight said so
        const auto poses = std::count(result.summary.labels.begin(), result.summary.labels.end(), -1);
        std::cerr << "garrt-fit: " << result.summary.dropped << (result.summary.dropped == 1 ? " component" : " components")
                  << " of " << poses << (poses == 1 ? " pose" : " poses") << " dropped under --min-weight "
                  << (o.min_weight ? garrt::io::format_double(*o.min_weight) : std::string("auto"))
                  << " (--assignments gives their poses the most probable component kept; --min-weight 0 keeps every "
                     "component)\n";
      }
      for (std::size_t j = 0; j < result.summary.mixture.size(); ++j) {
        const auto& c = result.summary.mixture.component(j);
        std::fprintf(stderr, "  %zu  weight %.3f  mean (%.3f, %.3f, %.3f)  kappa %.1f\n", j, c.weight(),
                     c.position().mean()[0], c.position().mean()[1], c.position().mean()[2], c.kappa());
      }
    }
    // Not converged under a fixed --iterations is a warning (quiet under -q); under auto a failure.
    if (!result.converged && !(quiet && o.iterations)) {
      std::cerr << "garrt-fit: " << (o.iterations ? "warning: not converged" : "did not converge") << " after "
                << result.iterations << " iterations per chain: "
                << garrt::dpmm::unmet_checks(record["diagnostics"], o.rhat_target, o.min_ess)
                << (o.iterations ? " (fit.diagnostics.converged = false)\n" : "; raise --max-iterations")
                << (o.iterations || result.singletons_from || o.moves_or_default() == garrt::dpmm::Moves::kGibbs
                        ? ""
                        : " or try --singletons (docs/fitting.md)")
                << (o.iterations ? "" : "\n");
    }
    // A fixed --iterations is the user's choice: report, do not fail. Under auto it is a failure.
    return result.converged || o.iterations ? garrt::tools::kExitOk : garrt::tools::kExitFailure;
  });
}
