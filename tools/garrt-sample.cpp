// garrt-sample — draw wrist poses from a grasp-affordance density (thesis §4.2).

#include <cstdint>
#include <functional>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/density/sampling.hpp"
#include "garrt/io/atomic_file.hpp"
#include "tool_common.hpp"

namespace {

struct Options {
  std::string density;
  std::size_t count = 1000;
  std::uint64_t seed = 1;
  bool truncate = false;
  double sigma = 3.0;
  double orientation_mass = 0.997;
  std::string output;
  int threads = garrt::tools::default_threads();
  bool quiet = false;
};

/// What the summary needs of a streamed draw: poses per component and proposals.
struct Tally {
  std::vector<std::size_t> counts;
  std::size_t total = 0, proposals = 0;
};

void print_summary(std::ostream& os, const Options& opt, const garrt::density::Mixture& m, const Tally& t) {
  os << "garrt-sample: " << t.total << " poses from " << m.size() << " components of " << opt.density << " (seed "
     << opt.seed << (opt.truncate ? ", truncated" : "") << ")\n";
  if (opt.truncate && t.proposals > 0) {
    os << "  truncation kept " << std::fixed << std::setprecision(2)
       << 100.0 * static_cast<double>(t.total) / static_cast<double>(t.proposals) << " % of " << t.proposals
       << " proposals\n";
  }
  os << "  component  weight  drawn   position mean (" << m.units() << ")             kappa\n";
  for (std::size_t j = 0; j < m.size(); ++j) {
    const auto& c = m.component(j);
    const auto& mu = c.position().mean();
    os << "  " << std::setw(9) << j << "  " << std::fixed << std::setprecision(3) << c.weight() << "   "
       << (t.total == 0 ? 0.0 : static_cast<double>(t.counts[j]) / static_cast<double>(t.total)) << "   ("
       << std::setprecision(2) << std::setw(8) << mu[0] << ", " << std::setw(8) << mu[1] << ", " << std::setw(8)
       << mu[2] << ")  ";
    // Fixed notation up to 1e6 (a kappa of 1e308 is 309 digits in it).
    if (c.kappa() < 1e6) {
      os << std::setprecision(1) << c.kappa() << '\n';
    } else {
      os << std::scientific << std::setprecision(3) << c.kappa() << std::fixed << '\n';
    }
  }
}

/// Draws the poses chunk by chunk into `os` (memory stays bounded for any count); `on_error` is
/// called when the stream has failed (a full disk), and must throw.
Tally draw_into(std::ostream& os, const garrt::density::Mixture& m, const garrt::density::SampleOptions& so,
                const std::function<void()>& on_error) {
  Tally t;
  t.counts.assign(m.size(), 0);
  garrt::density::write_samples_csv_header(os);
  t.proposals = garrt::density::sample_poses_chunked(m, so, [&](const std::vector<garrt::density::MixtureSample>& chunk) {
    garrt::density::write_samples_csv_rows(os, chunk);
    if (!os) on_error();
    for (const auto& s : chunk) ++t.counts[s.component];
    t.total += chunk.size();
  });
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Draw wrist poses from a grasp-affordance density (garrt-density JSON).", "garrt-sample"};
  app.add_option("density", opt.density, "density JSON file (garrt-fit output or a spec)")->required();
  app.add_option("-n,--count", opt.count, "number of poses")
      ->check(garrt::tools::range(std::size_t{0}, std::size_t{1} << 40))
      ->capture_default_str();
  app.add_option("--seed", opt.seed, "random seed; the same seed gives the same file, byte for byte")
      ->check(garrt::tools::kSeed)
      ->capture_default_str();
  auto* truncate = app.add_flag("--truncate", opt.truncate,
                                "keep only poses inside each component's 3-sigma position ellipsoid and 99.7 % "
                                "orientation cone (--sigma, --orientation-mass)");
  app.add_option("--sigma", opt.sigma, "with --truncate: position region radius in standard deviations")
      ->check(garrt::tools::kPositive)
      ->capture_default_str()
      ->needs(truncate);
  app.add_option("--orientation-mass", opt.orientation_mass, "with --truncate: orientation mass kept (below 1)")
      ->check(garrt::tools::range(1e-9, 1.0, true))
      ->capture_default_str()
      ->needs(truncate);
  app.add_option("-o,--output", opt.output, "output CSV (x,y,z,qw,qx,qy,qz,component); standard output if omitted");
  app.add_option("--threads", opt.threads, "worker threads (the output does not depend on it)")
      ->check(garrt::tools::range(1, 1024));
  app.add_flag("-q,--quiet", opt.quiet, "print nothing but errors");
  app.footer(
      "Examples:\n"
      "  garrt-sample data/synthetic/validation.json -n 500 --seed 1 -o validation.csv\n"
      "  garrt-sample density.json -n 100000 --truncate --seed 7 -o poses.csv\n"
      "Exit status: 0 success, 2 bad usage or bad input, 1 failure (e.g. the output cannot be written).");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-sample", [&] {
    garrt::tools::check_outputs(app, {{"-o", opt.output}}, {{"input density file", opt.density}});
    const auto doc = garrt::tools::read_input([&] { return garrt::density::read_density(opt.density); });
    garrt::density::SampleOptions so;
    so.count = opt.count;
    so.seed = opt.seed;
    so.truncate = opt.truncate;
    so.sigma = opt.sigma;
    so.orientation_mass = opt.orientation_mass;
    so.threads = opt.threads;
    Tally tally;
    if (opt.output.empty()) {
      tally = draw_into(std::cout, doc.mixture, so, [] { garrt::tools::stdout_write_failed(); });
      std::cout.flush();
      if (!std::cout) garrt::tools::stdout_write_failed();
    } else {
      garrt::io::AtomicFile file(opt.output);
      // On a failed write commit() reports the file and the system's reason (and throws).
      tally = draw_into(file.stream(), doc.mixture, so, [&file] { file.commit(); });
      file.commit();
    }
    if (!opt.quiet) print_summary(std::cerr, opt, doc.mixture, tally);
    return garrt::tools::kExitOk;
  });
}
