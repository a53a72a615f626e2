// Reads a density, draws five truncated poses and prints each with its log density.
//   garrt-consumer density.json

#include <garrt/density.hpp>
#include <garrt/stats/random.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: garrt-consumer DENSITY.json\n";
    return 2;
  }
  try {
    const auto doc = garrt::density::read_density(argv[1]);
    const garrt::density::TruncatedSampler sampler(doc.mixture);
    garrt::stats::Engine rng = garrt::stats::make_engine(2024);
    for (int i = 0; i < 5; ++i) {
      const auto s = sampler.sample(rng);
      std::cout << "component " << s.component << "  position " << s.pose.position.transpose() << "  log f "
                << doc.mixture.log_pdf(s.pose.position, s.pose.orientation) << '\n';
    }
  } catch (const std::exception& e) {
    std::cerr << "garrt-consumer: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
