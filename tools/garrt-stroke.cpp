// garrt-stroke — analyse reach-to-grasp recordings and fit one grasp density per group (thesis ch. 5).

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <iostream>
#include <string>
#include <vector>

#include "garrt/dpmm/fit_io.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/motion/analysis.hpp"
#include "garrt/motion/group_analysis.hpp"
#include "garrt/motion/trials_csv.hpp"
#include "fit_options.hpp"
#include "tool_common.hpp"

namespace {

/// The files of a report directory (garrt::motion::write_group_report), trials.csv first.
constexpr const char* kReportFiles[] = {"trials.csv",   "clusters.csv", "composition.csv", "subjects.csv",
                                        "distances.csv", "profiles.csv", "summary.md"};

/// Refuses a report directory holding one of the inputs under a report file's name (the report
/// would replace it): check_not_inputs, for each file of the report.
void check_report_not_inputs(const std::string& output, const std::string& recordings, const std::string& targets) {
  garrt::tools::NamedFiles files;
  for (const char* name : kReportFiles) files.emplace_back("-o", (std::filesystem::path(output) / name).string());
  garrt::tools::check_not_inputs(files, {{"input recordings file", recordings}, {"--targets file", targets}});
}

/// Every trial rejected: nothing to fit, but trials.csv (one row per trial, with its reason) is
/// written so that the user sees why; the reasons are counted on stderr. Exit 1. The other files of
/// a previous report in the directory are removed with the same commit (the directory is then this
/// run's: a summary.md of an earlier run would contradict its trials.csv).
int report_all_rejected(const garrt::motion::TrialAnalysis& trials, const std::string& output) {
  std::error_code ec;
  std::filesystem::create_directories(output, ec);
  if (ec) throw garrt::IoError(output + ": cannot create directory: " + ec.message());
  garrt::motion::write_trials_csv(std::filesystem::path(output) / "trials.csv", trials);
  // The other files of a report (garrt::motion::write_group_report), removed by the run's commit.
  for (const char* name : kReportFiles)
    if (name != kReportFiles[0]) garrt::io::remove_on_commit(std::filesystem::path(output) / name);
  std::map<std::string, std::size_t> reasons;
  for (const auto& t : trials.trials) ++reasons[garrt::motion::status_code(t.status)];
  std::cerr << "garrt-stroke: error: all " << trials.trials.size() << " trials were rejected, nothing to fit (";
  const char* sep = "";
  for (const auto& [reason, n] : reasons) {
    std::cerr << sep << reason << ' ' << n;
    sep = ", ";
  }
  std::cerr << "); the reason of each is in " << (std::filesystem::path(output) / "trials.csv").string() << '\n';
  return garrt::tools::kExitFailure;
}

/// The sensor options: named, and one sensor for each role (the library refuses the same with
/// AnalysisOptions' field names; here the options are named, before any file is read).
void check_sensors(const garrt::motion::AnalysisOptions& ao) {
  if (ao.wrist_sensor.empty() || ao.hand_sensor.empty()) throw garrt::InvalidArgument("--wrist-sensor and --hand-sensor must not be empty");
  const std::pair<const char*, const std::string*> roles[] = {
      {"--wrist-sensor", &ao.wrist_sensor}, {"--hand-sensor", &ao.hand_sensor}, {"--trunk-sensor", &ao.trunk_sensor}};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (*roles[i].second == *roles[j].second)
        throw garrt::InvalidArgument(std::string(roles[j].first) + " and " + roles[i].first + " both name sensor '" +
                                     *roles[i].second + "' (each role needs its own sensor)");
}

/// Warns of the targets file's per-subject rows that no trial used (TrialAnalysis::unused_target_rows):
/// a subject spelt otherwise in the recordings silently had the shared row. The first 10 are listed.
void warn_unused_targets(const garrt::motion::TrialAnalysis& a) {
  const auto& rows = a.unused_target_rows;
  if (rows.empty()) return;
  std::cerr << "garrt-stroke: warning: " << rows.size() << (rows.size() == 1 ? " row" : " rows") << " of " << a.targets_source
            << " used by no trial (subject, target, line):";
  for (std::size_t i = 0; i < rows.size() && i < 10; ++i)
    std::cerr << (i > 0 ? ";" : "") << ' ' << garrt::io::quote_for_message(rows[i].subject) << ", "
              << garrt::io::quote_for_message(rows[i].target) << ", line " << rows[i].line;
  if (rows.size() > 10) std::cerr << "; and " << rows.size() - 10 << " more";
  std::cerr << " (its subject or target is not in the recordings; a subject spelt otherwise there had the shared row)\n";
}

}  // namespace

int main(int argc, char** argv) {
  garrt::motion::GroupAnalysisOptions o;
  std::string recordings, targets, output, iterations = "auto", moves;
  std::vector<double> kappa_prior;
  bool quiet = false;
  o.fit.threads = garrt::tools::default_threads();
  CLI::App app{"Analyse reach-to-grasp recordings (filtering, segmentation, measures, final wrist pose in the\n"
               "target-centred frame) and fit one Dirichlet-process Gaussian x vMF density per group; writes\n"
               "trials.csv, clusters.csv, composition.csv, subjects.csv, distances.csv, profiles.csv, summary.md.",
               "garrt-stroke"};
  app.add_option("recordings", recordings, "recordings CSV (long format, docs/motion.md)")->required();
  app.add_option("--targets", targets, "targets CSV: subject,target,x,y,z,qw,qx,qy,qz")->required();
  app.add_option("-o,--output", output, "report directory (created if missing)")->required();
  app.add_option("--group-by", o.group_by, "trial label forming the groups")
      ->check(CLI::IsMember({"group", "affected_side", "target", "subject"}))
      ->capture_default_str();
  app.add_option("--seed", o.fit.seed, "seed of every random stream")->check(garrt::tools::kSeed)->capture_default_str();
  app.add_option("--iterations", iterations, "iterations per chain, or auto (stop at split-Rhat < 1.01)")
      ->capture_default_str();
  app.add_option("--max-iterations", o.fit.max_iterations, "auto: cap per chain (default 20000)")->check(garrt::tools::kPositive);
  app.add_option("--min-iterations", o.fit.min_iterations, "auto: floor per chain (default 100 under split-merge, 400 under gibbs)")
      ->check(garrt::tools::kPositive);
  app.add_option("--moves", moves, "sampler: split-merge (default), split-merge-peel, or gibbs (single-site, as before 2026-12-17)");
  bool singletons_on = false, singletons_off = false;
  auto* on = app.add_flag("--singletons", singletons_on,
                          "singleton births and deaths in the split-merge sampler from the start (garrt-fit --singletons)");
  app.add_flag("--no-singletons", singletons_off, "never singleton moves (garrt-fit --no-singletons)")->excludes(on);
  app.add_option("--chains", o.fit.chains, "independent chains")->check(garrt::tools::range(1, 64))->capture_default_str();
  app.add_option("--threads", o.fit.threads, "threads (the result does not depend on it)")->check(garrt::tools::range(1, 1024));
  app.add_option("--kappa-prior", kappa_prior, "a,b of the kappa prior C4(k)^a e^(bk), a > b > 0 (thesis: 5,4.7)")
      ->delimiter(',')
      ->expected(2)
      ->default_str(garrt::tools::pair_text(o.fit.kappa_prior_a, o.fit.kappa_prior_b));
  std::string mean_prior = "uniform";
  app.add_option("--mean-prior", mean_prior, "prior of each component's mean orientation: uniform or data (garrt-fit --mean-prior)")
      ->check(CLI::IsMember({"uniform", "data"}))
      ->capture_default_str();
  garrt::motion::AnalysisOptions ao;
  app.add_option("--wrist-sensor", ao.wrist_sensor, "sensor on the distal forearm (speed, onset/offset, final pose)")
      ->capture_default_str();
  app.add_option("--hand-sensor", ao.hand_sensor, "sensor on the index MCP (hand angular speed, closure)")->capture_default_str();
  app.add_option("--trunk-sensor", ao.trunk_sensor, "sensor on the sternum (trunk displacement); \"\" = none")
      ->capture_default_str();
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.footer("Examples:\n"
             "  garrt-stroke data/recordings/recordings.csv --targets data/recordings/targets.csv -o report\n"
             "  garrt-stroke rec.csv --targets t.csv -o report --kappa-prior 5,4.7 --iterations 2000 --seed 3\n"
             "Exit status: 0 success, 2 bad usage or bad input (file, line and column named), 1 a fit did not\n"
             "converge under --iterations auto (the report is still written), every trial rejected (only\n"
             "trials.csv is written; the previous report's other files are removed) or another failure.");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-stroke", [&] {
    garrt::tools::check_output_directory(app, "-o", output);
    check_report_not_inputs(output, recordings, targets);
    check_sensors(ao);
    o.fit.iterations = garrt::dpmm::parse_iterations(iterations);
    if (!moves.empty()) o.fit.moves = garrt::dpmm::moves_from_string(moves);
    if (singletons_on) o.fit.singletons = garrt::dpmm::Singletons::kOn;
    if (singletons_off) o.fit.singletons = garrt::dpmm::Singletons::kOff;
    o.fit.mean_prior = garrt::dpmm::mean_prior_from_string(mean_prior, "--mean-prior");
    if (!kappa_prior.empty()) {
      o.fit.kappa_prior_a = kappa_prior[0];
      o.fit.kappa_prior_b = kappa_prior[1];
    }
    garrt::tools::validate_fit_options(o.fit);  // with this tool's option names
    const auto table = garrt::tools::read_input([&] { return garrt::motion::read_targets(targets); });
    const auto rec = garrt::tools::read_input([&] { return garrt::motion::read_recording(recordings); });
    if (rec.trials.empty()) throw garrt::ParseError(recordings + ": no trials (a header and no data rows)");
    const garrt::motion::TrialAnalysis trials = garrt::motion::analyse_recording(rec, table, ao);
    if (!quiet) warn_unused_targets(trials);
    if (trials.accepted_count() == 0) return report_all_rejected(trials, output);
    const bool tty = !quiet && ::isatty(STDERR_FILENO);
    const auto groups = garrt::motion::analyse_groups(trials, o, [&](const garrt::dpmm::Progress& p) {
      if (tty) std::fprintf(stderr, "\rgarrt-stroke: iteration %d/%d  K=%d  %.0fs ", p.iteration, p.max_iteration, p.k, p.seconds);
    });
    if (tty) std::fprintf(stderr, "\n");
    garrt::motion::write_group_report(output, trials, groups, &rec, &table);
    bool converged = true;
    for (const auto& g : groups.groups) converged = converged && g.fit.converged;
    if (!quiet) {
      std::cerr << "garrt-stroke: " << trials.trials.size() << " trials, " << trials.accepted_count() << " accepted -> "
                << output << '\n';
      for (const auto& g : groups.groups) {
        std::cerr << "  " << g.group << ": " << g.trials.size() << " poses, K = " << g.fit.summary.mixture.size() << ", "
                  << g.fit.iterations << " iterations" << (g.fit.converged ? "" : " (not converged)") << '\n';
      }
    }
    if (!converged && !o.fit.iterations) {
      for (const auto& g : groups.groups) {
        if (g.fit.converged) continue;
        std::cerr << "garrt-stroke: group " << garrt::io::quote_for_message(g.group) << " did not converge after " << g.fit.iterations
                  << " iterations per chain: "
                  << garrt::dpmm::unmet_checks(g.fit.record["diagnostics"], o.fit.rhat_target, o.fit.min_ess)
                  << "; raise --max-iterations (the report is written)\n";
      }
      return garrt::tools::kExitFailure;
    }
    return garrt::tools::kExitOk;
  });
}
