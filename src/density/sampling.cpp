#include "garrt/density/sampling.hpp"

#include <algorithm>
#include <atomic>
#include <optional>
#include <string>
#include <thread>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::density {

namespace {

constexpr std::size_t kBlock = 4096;      // poses per random stream
constexpr std::size_t kChunkBlocks = 64;  // blocks drawn together before they are handed on

/// Blocks [b0, b1) of the draw into `out` (resized to their poses), on opt.threads threads;
/// `truncated` is used (and set) when opt.truncate.
std::size_t draw_blocks(const Mixture& mixture, const TruncatedSampler* truncated, const SampleOptions& opt,
                        std::size_t b0, std::size_t b1, std::vector<MixtureSample>& out) {
  const std::size_t first = b0 * kBlock;
  out.resize(std::min(opt.count, b1 * kBlock) - first);
  std::vector<std::size_t> proposals(b1 - b0, 0);
  std::atomic<std::size_t> next{b0};
  auto work = [&] {
    for (std::size_t b; (b = next.fetch_add(1)) < b1;) {
      stats::Engine g = stats::make_engine(opt.seed, b);
      const std::size_t end = std::min(opt.count, (b + 1) * kBlock);
      std::size_t& n = proposals[b - b0];
      for (std::size_t i = b * kBlock; i < end; ++i) {
        if (opt.truncate) {
          out[i - first] = truncated->sample(g, &n);
        } else {
          out[i - first] = mixture.sample(g);
          ++n;
        }
      }
    }
  };
  const int nthreads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(opt.threads), b1 - b0));
  std::vector<std::thread> pool;
  for (int t = 1; t < nthreads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  std::size_t total = 0;
  for (std::size_t p : proposals) total += p;
  return total;
}

}  // namespace

std::size_t sample_poses_chunked(const Mixture& mixture, const SampleOptions& opt,
                                 const std::function<void(const std::vector<MixtureSample>&)>& sink) {
  check_arg(opt.threads >= 1, "garrt::density::sample_poses", "threads must be >= 1");
  // The truncation settings are checked only when they are used.
  std::optional<TruncatedSampler> truncated;
  if (opt.truncate) truncated.emplace(mixture, opt.sigma, opt.orientation_mass);
  const std::size_t blocks = opt.count / kBlock + (opt.count % kBlock != 0);
  std::vector<MixtureSample> chunk;
  std::size_t proposals = 0;
  for (std::size_t b0 = 0; b0 < blocks; b0 += kChunkBlocks) {
    proposals += draw_blocks(mixture, truncated ? &*truncated : nullptr, opt, b0, std::min(blocks, b0 + kChunkBlocks), chunk);
    sink(chunk);
  }
  return proposals;
}

SampleResult sample_poses(const Mixture& mixture, const SampleOptions& opt) {
  SampleResult result;
  result.samples.reserve(opt.count);
  result.proposals = sample_poses_chunked(mixture, opt, [&](const std::vector<MixtureSample>& chunk) {
    result.samples.insert(result.samples.end(), chunk.begin(), chunk.end());
  });
  return result;
}

void write_samples_csv_header(std::ostream& os) { os << "x,y,z,qw,qx,qy,qz,component\n"; }

void write_samples_csv_rows(std::ostream& os, const std::vector<MixtureSample>& samples) {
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

void write_samples_csv(std::ostream& os, const std::vector<MixtureSample>& samples) {
  write_samples_csv_header(os);
  write_samples_csv_rows(os, samples);
}

void write_samples_csv(const std::filesystem::path& path, const std::vector<MixtureSample>& samples) {
  io::AtomicFile file(path);
  write_samples_csv(file.stream(), samples);
  file.commit();
}

}  // namespace garrt::density
