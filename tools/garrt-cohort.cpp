// garrt-cohort — generate the SYNTHETIC reach-to-grasp cohort (recordings, targets, truth).

#include <cstdint>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cohort/cohort.hpp"
#include "garrt/io/atomic_file.hpp"
#include "tool_common.hpp"

namespace {

struct Options {
  std::string output = "recordings.csv";
  std::string targets = "targets.csv";
  std::string truth;
  std::uint64_t seed = 1;
  int patients = 15;
  int controls = 13;
  int repetitions = 20;
  std::vector<std::string> sensors = {"M1", "M2", "M5"};
  bool no_defects = false;
  bool exact = false;
  int threads = garrt::tools::default_threads();
  bool quiet = false;
};

/// What write_cohort() wrote.
struct Written {
  std::size_t trials = 0;
  std::map<std::string, int> defects;
};

/// Generates the cohort and writes it subject by subject: memory holds the subjects being generated
/// (one per thread, about 10 MB each at 20 repetitions), not the cohort (the help's 2000 subjects
/// would need 20 GB). Every output is created before the work, so one that cannot be fails at once.
Written write_cohort(const garrt::motion::CohortSpec& spec, const Options& opt) {
  const garrt::motion::SyntheticCohort frame = garrt::motion::cohort_frame(spec);
  const garrt::motion::RecordingWriteOptions format =
      opt.exact ? garrt::motion::RecordingWriteOptions{} : garrt::motion::cohort_write_options();
  garrt::io::AtomicFile recordings(opt.output);
  garrt::motion::write_targets(opt.targets, frame.targets);
  std::optional<garrt::io::AtomicFile> truth;
  if (!opt.truth.empty()) truth.emplace(opt.truth);
  garrt::motion::write_recording_header(recordings.stream(), frame.recording, format);
  if (truth) garrt::motion::write_truth_header(truth->stream());
  Written w;
  garrt::motion::generate_cohort_subjects(spec, [&](auto& trials, auto& truths) {
    garrt::motion::write_recording_trials(recordings.stream(), trials, format);
    if (truth) garrt::motion::write_truth_rows(truth->stream(), truths);
    if (!recordings.stream()) recordings.commit();  // a write failed (disk full): stop, naming the reason
    if (truth && !truth->stream()) truth->commit();
    w.trials += trials.size();
    for (const auto& t : truths)
      if (!t.defect.empty()) ++w.defects[t.defect];
  });
  recordings.commit();
  if (truth) truth->commit();
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Generate a SYNTHETIC reach-to-grasp cohort: patients after stroke and healthy controls reaching to "
               "four targets (NC, FC, FL, FR), five-sensor tracker recordings at 120 Hz (garrt long CSV format).",
               "garrt-cohort"};
  app.add_option("-o,--output", opt.output, "recordings CSV to write (written also when not given)")->capture_default_str();
  app.add_option("--targets", opt.targets, "targets CSV to write (shared and per-subject target poses; written also when "
                                           "not given)")
      ->capture_default_str();
  app.add_option("--truth", opt.truth, "truth CSV to write (cluster, defect, events, generated final pose per trial)");
  app.add_option("--seed", opt.seed, "random seed; the same seed gives the same files, byte for byte")
      ->check(garrt::tools::kSeed)
      ->capture_default_str();
  app.add_option("--patients", opt.patients, "number of patients")->check(garrt::tools::range(0, 1000))->capture_default_str();
  app.add_option("--controls", opt.controls, "number of controls")->check(garrt::tools::range(0, 1000))->capture_default_str();
  app.add_option("--repetitions", opt.repetitions,
                 "repetitions per target and subject (1..20); fewer give an exact subset of the full cohort")
      ->check(garrt::tools::range(1, 20))
      ->capture_default_str();
  app.add_option("--sensors", opt.sensors, "sensors to write, from M1..M5 (the analysis needs M1, M2, M5)")
      ->delimiter(',')
      ->default_str("M1,M2,M5");
  app.add_flag("--no-defects", opt.no_defects, "no defective trials (drop-outs, no wait, no movement, time glitch)");
  app.add_flag("--exact", opt.exact, "shortest exact numbers instead of 0.01 cm / 1e-4 / 0.1 ms (files twice as large)");
  app.add_option("--threads", opt.threads, "worker threads (the output does not depend on it)")
      ->check(garrt::tools::range(1, 1024));
  app.add_flag("-q,--quiet", opt.quiet, "print nothing but errors");
  app.footer(
      "Examples:\n"
      "  garrt-cohort --repetitions 2 -o data/recordings/recordings.csv --targets data/recordings/targets.csv \\\n"
      "               --truth data/recordings/truth.csv          # the bundled cohort (seed 1)\n"
      "  garrt-cohort -o cohort-full.csv --targets targets.csv --truth truth-full.csv   # 28 x 4 x 20 trials\n"
      "Exit status: 0 success, 2 bad usage, 1 failure (e.g. an output cannot be written).");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-cohort", [&] {
    garrt::tools::check_outputs(app, {{"-o", opt.output}, {"--targets", opt.targets}, {"--truth", opt.truth}});
    // Checked here, naming the options (the generator's "garrt::motion::generate_cohort: unknown
    // sensor ''" named neither).
    if (opt.patients + opt.controls == 0) throw garrt::InvalidArgument("--patients, --controls: at least one subject is needed");
    for (const std::string& s : opt.sensors) {
      if (s.empty()) throw garrt::InvalidArgument("--sensors: an empty sensor name (give names from M1..M5, e.g. M1,M2,M5)");
      if (s.size() != 2 || s[0] != 'M' || s[1] < '1' || s[1] > '5')
        throw garrt::InvalidArgument("--sensors: unknown sensor '" + s + "' (the sensors are M1..M5)");
    }
    for (std::size_t i = 0; i < opt.sensors.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (opt.sensors[i] == opt.sensors[j])
          throw garrt::InvalidArgument("--sensors: " + opt.sensors[i] + " is given twice (each sensor once)");
    garrt::motion::CohortSpec spec;
    spec.seed = opt.seed;
    spec.patients = opt.patients;
    spec.controls = opt.controls;
    spec.repetitions_per_target = opt.repetitions;
    spec.sensors = opt.sensors;
    spec.defects = !opt.no_defects;
    spec.threads = opt.threads;
    const Written written = write_cohort(spec, opt);
    if (!opt.quiet) {
      std::cerr << "garrt-cohort: " << written.trials << " trials (" << opt.patients << " patients, "
                << opt.controls << " controls, 4 targets x " << opt.repetitions << ", seed " << opt.seed << ") -> "
                << opt.output << ", " << opt.targets << (opt.truth.empty() ? "" : ", " + opt.truth) << '\n';
      std::cerr << "  defective trials:";
      if (written.defects.empty()) std::cerr << " none";
      for (const auto& [name, n] : written.defects) std::cerr << ' ' << name << ' ' << n;
      std::cerr << '\n';
    }
    return garrt::tools::kExitOk;
  });
}
