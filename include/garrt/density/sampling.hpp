#pragma once
/// @file
/// Drawing many poses from a mixture, reproducibly and on several threads, and writing them.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::density {

/// Settings of sample_poses.
struct SampleOptions {
  std::size_t count = 1000;         ///< number of poses
  std::uint64_t seed = 1;           ///< one seed for every block's stream
  bool truncate = false;            ///< TruncatedSampler instead of plain sampling
  double sigma = 3.0;               ///< truncation: position region in σ
  double orientation_mass = 0.997;  ///< truncation: orientation mass kept
  int threads = 1;                  ///< worker threads; the result does not depend on it
};

/// The poses drawn and the number of proposals that produced them (= count without truncation).
struct SampleResult {
  std::vector<MixtureSample> samples;
  std::size_t proposals = 0;
};

/// Draws `count` poses. Sample i belongs to block i / 4096, and block b has its own stream
/// make_engine(seed, b), so the output is the same, bit for bit, whatever the thread count.
/// @throws InvalidArgument for threads < 1 or, with truncate, bad truncation settings (sigma,
///         orientation_mass: as TruncatedSampler; not looked at without truncate).
SampleResult sample_poses(const Mixture& mixture, const SampleOptions& opt);

/// Draws the same poses as sample_poses(), handing them to `sink` in order in chunks of at most
/// 2^18 poses, so that memory stays bounded for any count (10¹² poses stream to a file). Returns
/// the number of proposals. An exception from `sink` stops the drawing and propagates.
std::size_t sample_poses_chunked(const Mixture& mixture, const SampleOptions& opt,
                                 const std::function<void(const std::vector<MixtureSample>&)>& sink);

/// The CSV of write_samples_csv() in two parts: the header line, and rows.
void write_samples_csv_header(std::ostream& os);
void write_samples_csv_rows(std::ostream& os, const std::vector<MixtureSample>& samples);

/// Writes samples as CSV with header x,y,z,qw,qx,qy,qz,component (component = 0-based index in
/// the density's "components" array); numbers in shortest round-trip form.
void write_samples_csv(std::ostream& os, const std::vector<MixtureSample>& samples);

/// Writes samples to `path` atomically.
/// @throws IoError if the file cannot be written.
void write_samples_csv(const std::filesystem::path& path, const std::vector<MixtureSample>& samples);

}  // namespace garrt::density
