// garrt-sample — draw wrist poses from a grasp-affordance density (thesis §4.2).

#include <cstdint>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/density/sampling.hpp"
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

void print_summary(std::ostream& os, const Options& opt, const garrt::density::Mixture& m,
                   const garrt::density::SampleResult& r) {
  std::vector<std::size_t> counts(m.size(), 0);
  for (const auto& s : r.samples) ++counts[s.component];
  os << "garrt-sample: " << r.samples.size() << " poses from " << m.size() << " components of " << opt.density
     << " (seed " << opt.seed << (opt.truncate ? ", truncated" : "") << ")\n";
  if (opt.truncate && r.proposals > 0) {
    os << "  truncation kept " << std::fixed << std::setprecision(2)
       << 100.0 * static_cast<double>(r.samples.size()) / static_cast<double>(r.proposals) << " % of "
       << r.proposals << " proposals\n";
  }
  os << "  component  weight  drawn   position mean (" << m.units() << ")             kappa\n";
  for (std::size_t j = 0; j < m.size(); ++j) {
    const auto& c = m.component(j);
    const auto& mu = c.position().mean();
    os << "  " << std::setw(9) << j << "  " << std::fixed << std::setprecision(3) << c.weight() << "   "
       << (r.samples.empty() ? 0.0 : static_cast<double>(counts[j]) / static_cast<double>(r.samples.size())) << "   ("
       << std::setprecision(2) << std::setw(8) << mu[0] << ", " << std::setw(8) << mu[1] << ", " << std::setw(8)
       << mu[2] << ")  " << std::setprecision(1) << c.kappa() << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Draw wrist poses from a grasp-affordance density (garrt-density JSON).", "garrt-sample"};
  app.add_option("density", opt.density, "density JSON file (garrt-fit output or a spec)")->required();
  app.add_option("-n,--count", opt.count, "number of poses")->check(CLI::Range(std::size_t{0}, std::size_t{1} << 40));
  app.add_option("--seed", opt.seed, "random seed; the same seed gives the same file, byte for byte");
  app.add_flag("--truncate", opt.truncate,
               "keep only poses inside each component's 3-sigma position ellipsoid and 99.7 % orientation cone");
  app.add_option("--sigma", opt.sigma, "truncation: position region radius in standard deviations")
      ->check(CLI::PositiveNumber);
  app.add_option("--orientation-mass", opt.orientation_mass, "truncation: orientation mass kept")
      ->check(CLI::Range(1e-9, 1.0 - 1e-9));
  app.add_option("-o,--output", opt.output, "output CSV (x,y,z,qw,qx,qy,qz,component); standard output if omitted");
  app.add_option("--threads", opt.threads, "worker threads (the output does not depend on it)")
      ->check(CLI::Range(1, 1024));
  app.add_flag("-q,--quiet", opt.quiet, "print nothing but errors");
  app.footer(
      "Examples:\n"
      "  garrt-sample data/synthetic/validation.json -n 500 --seed 1 -o validation.csv\n"
      "  garrt-sample density.json -n 100000 --truncate --seed 7 -o poses.csv\n"
      "Exit status: 0 success, 2 bad usage or bad input, 1 failure (e.g. the output cannot be written).");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-sample", [&] {
    const auto doc = garrt::tools::read_input([&] { return garrt::density::read_density(opt.density); });
    garrt::density::SampleOptions so;
    so.count = opt.count;
    so.seed = opt.seed;
    so.truncate = opt.truncate;
    so.sigma = opt.sigma;
    so.orientation_mass = opt.orientation_mass;
    so.threads = opt.threads;
    const auto result = garrt::density::sample_poses(doc.mixture, so);
    if (opt.output.empty()) {
      garrt::density::write_samples_csv(std::cout, result.samples);
      std::cout.flush();
      if (!std::cout) throw garrt::IoError("standard output: write failed");
    } else {
      garrt::density::write_samples_csv(opt.output, result.samples);
    }
    if (!opt.quiet) print_summary(std::cerr, opt, doc.mixture, result);
    return garrt::tools::kExitOk;
  });
}
