#include "garrt/density/sampling.hpp"

#include <algorithm>
#include <atomic>
#include <string>
#include <thread>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::density {

SampleResult sample_poses(const Mixture& mixture, const SampleOptions& opt) {
  check_arg(opt.threads >= 1, "garrt::density::sample_poses", "threads must be >= 1");
  constexpr std::size_t kBlock = 4096;
  SampleResult result;
  result.samples.resize(opt.count);
  const std::size_t blocks = (opt.count + kBlock - 1) / kBlock;
  std::vector<std::size_t> proposals(blocks, 0);
  const TruncatedSampler truncated(mixture, opt.sigma, opt.orientation_mass);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t b; (b = next.fetch_add(1)) < blocks;) {
      stats::Engine g = stats::make_engine(opt.seed, b);
      const std::size_t end = std::min(opt.count, (b + 1) * kBlock);
      for (std::size_t i = b * kBlock; i < end; ++i) {
        if (opt.truncate) {
          result.samples[i] = truncated.sample(g, &proposals[b]);
        } else {
          result.samples[i] = mixture.sample(g);
          ++proposals[b];
        }
      }
    }
  };
  const int nthreads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(opt.threads), std::max<std::size_t>(blocks, 1)));
  std::vector<std::thread> pool;
  for (int t = 1; t < nthreads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (std::size_t p : proposals) result.proposals += p;
  return result;
}

void write_samples_csv(std::ostream& os, const std::vector<MixtureSample>& samples) {
  os << "x,y,z,qw,qx,qy,qz,component\n";
  std::string line;
  for (const auto& s : samples) {
    line.clear();
    const auto& p = s.pose.position;
    const auto& q = s.pose.orientation;
    for (double v : {p[0], p[1], p[2], q[0], q[1], q[2], q[3]}) {
      line += io::format_double(v);
      line += ',';
    }
    line += std::to_string(s.component);
    line += '\n';
    os << line;
  }
}

void write_samples_csv(const std::filesystem::path& path, const std::vector<MixtureSample>& samples) {
  io::AtomicFile file(path);
  write_samples_csv(file.stream(), samples);
  file.commit();
}

}  // namespace garrt::density
