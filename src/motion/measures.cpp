#include "garrt/motion/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "garrt/error.hpp"

namespace garrt::motion {

namespace {

void check_window(std::size_t begin, std::size_t end, std::size_t size, const char* where) {
  check_arg(begin < end && end <= size, where, "window [", begin, ", ", end, ") does not fit ", size, " samples");
}

}  // namespace

std::vector<std::size_t> find_peaks(const std::vector<double>& v, std::size_t begin, std::size_t end,
                                    double min_prominence) {
  check_window(begin, end, v.size(), "garrt::motion::find_peaks");
  check_arg(min_prominence >= 0.0, "garrt::motion::find_peaks", "min_prominence must be non-negative");
  std::vector<std::size_t> peaks;
  std::size_t i = begin + 1;
  while (i + 1 < end) {
    if (v[i] > v[i - 1]) {
      std::size_t j = i;
      while (j + 1 < end && v[j + 1] == v[i]) ++j;
      if (j + 1 < end && v[j + 1] < v[i]) {
        peaks.push_back((i + j) / 2);
        i = j + 1;
        continue;
      }
      i = j + 1;
      continue;
    }
    ++i;
  }
  if (min_prominence <= 0.0) return peaks;
  std::vector<std::size_t> kept;
  for (const std::size_t p : peaks) {
    double left_min = v[p];
    for (std::size_t k = p; k-- > begin;) {
      if (v[k] > v[p]) break;
      left_min = std::min(left_min, v[k]);
    }
    double right_min = v[p];
    for (std::size_t k = p + 1; k < end; ++k) {
      if (v[k] > v[p]) break;
      right_min = std::min(right_min, v[k]);
    }
    if (v[p] - std::max(left_min, right_min) >= min_prominence) kept.push_back(p);
  }
  return kept;
}

std::size_t count_velocity_peaks(const std::vector<double>& speed, std::size_t begin, std::size_t end,
                                 double min_prominence) {
  return find_peaks(speed, begin, end, min_prominence).size();
}

std::size_t count_movement_units(const std::vector<double>& speed, std::size_t begin, std::size_t end,
                                 double sampling_rate_hz, double min_rise, double min_separation_s) {
  constexpr const char* kWhere = "garrt::motion::count_movement_units";
  check_window(begin, end, speed.size(), kWhere);
  check_arg(min_rise > 0.0, kWhere, "min_rise must be positive");
  check_arg(sampling_rate_hz > 0.0, kWhere, "sampling rate must be positive");
  const double min_gap = min_separation_s * sampling_rate_hz;
  std::size_t units = 0;
  bool have_unit = false;
  std::size_t last_peak = 0;
  bool rising = false;
  double low = speed[begin];
  double high = 0.0;
  std::size_t high_index = begin;
  auto confirm = [&]() {
    if (!have_unit || static_cast<double>(high_index - last_peak) >= min_gap) {
      ++units;
      have_unit = true;
      last_peak = high_index;
    }
  };
  for (std::size_t i = begin; i < end; ++i) {
    const double x = speed[i];
    if (!rising) {
      low = std::min(low, x);
      if (x - low >= min_rise) {
        rising = true;
        high = x;
        high_index = i;
      }
    } else if (x > high) {
      high = x;
      high_index = i;
    } else if (high - x >= min_rise) {
      confirm();
      rising = false;
      low = x;
    }
  }
  if (rising) confirm();
  return units;
}

double path_length(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end) {
  check_window(begin, end, p.size(), "garrt::motion::path_length");
  double length = 0.0;
  for (std::size_t i = begin + 1; i < end; ++i) length += (p[i] - p[i - 1]).norm();
  return length;
}

double path_length_ratio(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end) {
  const double length = path_length(p, begin, end);
  const double straight = (p[end - 1] - p[begin]).norm();
  if (!(straight > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return length / straight;
}

double max_displacement(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end) {
  check_window(begin, end, p.size(), "garrt::motion::max_displacement");
  double d = 0.0;
  for (std::size_t i = begin; i < end; ++i) d = std::max(d, (p[i] - p[begin]).norm());
  return d;
}

}  // namespace garrt::motion
