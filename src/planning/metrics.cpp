#include "garrt/planning/metrics.hpp"

#include "garrt/constants.hpp"

namespace garrt::planning {

PathMetrics path_metrics(const std::vector<robot::Joints6>& path_rad) {
  PathMetrics m;
  m.vertices = path_rad.size();
  if (path_rad.empty()) return m;
  double l1 = 0.0;
  for (std::size_t i = 1; i < path_rad.size(); ++i) {
    const robot::Joints6 d = (path_rad[i] - path_rad[i - 1]) * kDegPerRad;
    m.length_deg += d.norm();
    l1 += d.lpNorm<1>();
  }
  const robot::Joints6 direct = (path_rad.back() - path_rad.front()) * kDegPerRad;
  const double e = direct.norm(), cb = direct.lpNorm<1>();
  m.nd_e = e > 0.0 ? m.length_deg / e - 1.0 : 0.0;
  m.nd_cb = cb > 0.0 ? l1 / cb - 1.0 : 0.0;
  m.line_of_sight = path_rad.size() == 2;
  return m;
}

}  // namespace garrt::planning
