#include "garrt/dpmm/summary.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include "garrt/error.hpp"
#include "garrt/geometry/quaternion.hpp"

namespace garrt::dpmm {

namespace {

// c symmetrised, its eigenvalues floored at 1e-9 × its largest: the component's own scale, so that
// neither the units nor a far outlier elsewhere in the data change it. A component without a scale
// of its own (one point, identical points: a largest eigenvalue of 0 or of rounding) is floored at
// 1e-9 × the data's robust scale instead.
Eigen::Matrix3d ensure_spd(Eigen::Matrix3d c, const FitData& data) {
  c = 0.5 * (c + c.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
  const double fallback = 1e-9 * std::max(data.robust_scale, 1e-300);
  const double top = es.eigenvalues().maxCoeff();
  const double floor = top > fallback ? 1e-9 * top : fallback;
  if (es.eigenvalues().minCoeff() > floor) return c;
  const Eigen::Vector3d ev = es.eigenvalues().cwiseMax(floor);
  return es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

// ML κ of the points labelled j about m: the antipodal equation A₄(κ) = mean(t tanh(κt)), t = |mᵀq|,
// under the antipodal model (antipodal_ml_kappa), A₄⁻¹(r̄) of the resultant along m under the plain vMF.
double refit_kappa(const std::vector<int>& labels, int j, const FitData& data, density::OrientationModel model,
                   const Eigen::Vector4d& m) {
  const bool antipodal = model == density::OrientationModel::kAntipodalVmf;
  Eigen::Vector4d aligned = Eigen::Vector4d::Zero();
  std::vector<double> t;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (labels[i] != j) continue;
    aligned += (antipodal && m.dot(data.q[i]) < 0) ? Eigen::Vector4d(-data.q[i]) : data.q[i];
    t.push_back(std::fabs(m.dot(data.q[i])));
  }
  const double rbar = m.dot(aligned) / static_cast<double>(t.size());
  return antipodal ? antipodal_ml_kappa(t, rbar) : ml_kappa(rbar);
}

// --min-weight auto (kept_components), on the components in `order` (largest first): drop from the
// lightest while the dropped hold at most kAutoDropMass · n and each holds under kAutoDropRelative of
// the size-biased mean size Σ n_j² / n; then keep again, heaviest first, each dropped one that is not
// under kAutoDropGap of the lightest kept (of equal rim families none is dropped), unless it has
// fewer than kAutoDropTinyPoints (fifty-one components of 2 points: fifty are dropped).
void drop_lightest(const std::vector<int>& counts, const std::vector<std::size_t>& order, std::vector<char>& keep) {
  double n = 0.0, sum_sq = 0.0;
  for (int c : counts) {
    n += c;
    sum_sq += static_cast<double>(c) * c;
  }
  const double small = n > 0.0 ? kAutoDropRelative * sum_sq / n : 0.0;  // of the size-biased mean
  std::vector<std::size_t> light;  // the occupied components, lightest first
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    if (counts[*it] > 0) light.push_back(*it);
  double dropped = 0.0;
  std::size_t gone = 0;  // light[0 .. gone) are dropped
  while (gone + 1 < light.size() && dropped + counts[light[gone]] <= kAutoDropMass * n && counts[light[gone]] < small)
    dropped += counts[light[gone++]];
  while (gone > 0 && counts[light[gone - 1]] >= kAutoDropTinyPoints &&
         !(counts[light[gone - 1]] < kAutoDropGap * counts[light[gone]]))
    --gone;
  for (std::size_t i = 0; i < gone; ++i) keep[light[i]] = 0;
}

}  // namespace

std::vector<char> kept_components(const std::vector<int>& counts, std::optional<double> min_weight) {
  const std::size_t k = counts.size();
  std::vector<char> keep(k, 0);
  if (k == 0) return keep;
  double n = 0.0;
  for (int c : counts) n += c;
  std::vector<std::size_t> order(k);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return counts[a] > counts[b]; });
  for (std::size_t j : order) keep[j] = counts[j] > 0 && (!min_weight || counts[j] >= *min_weight * n);
  if (!min_weight) drop_lightest(counts, order, keep);
  if (counts[order.front()] > 0) keep[order.front()] = 1;
  return keep;
}

Summarised summarise_state(const ChainState& st, const FitData& data, density::OrientationModel model,
                           std::optional<double> min_weight, const std::string& units) {
  std::vector<density::Component> comps;
  std::map<std::int32_t, int> index;
  int dropped = 0;
  // Largest components first, so component 0 is the heaviest.
  std::vector<std::int32_t> order(st.active.begin(), st.active.end());
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int32_t a, std::int32_t b) { return st.cluster(a).stats.n > st.cluster(b).stats.n; });
  std::vector<int> counts;
  for (std::int32_t s : order) counts.push_back(st.cluster(s).stats.n);
  const std::vector<char> keep = kept_components(counts, min_weight);
  for (std::size_t t = 0; t < order.size(); ++t) {
    const Cluster& c = st.cluster(order[t]);
    if (!keep[t]) {
      ++dropped;
      continue;
    }
    const Eigen::Matrix3d cov = ensure_spd(c.params.precision.inverse(), data);
    Eigen::Vector4d m = c.params.m;
    if (model == density::OrientationModel::kAntipodalVmf) m = geometry::canonical(m);
    index[order[t]] = static_cast<int>(comps.size());
    comps.emplace_back(static_cast<double>(c.stats.n), c.params.mu + data.mean, cov, m, c.params.kappa);
  }
  std::vector<int> labels(data.size(), -1);
  for (std::size_t i = 0; i < data.size(); ++i) {
    const auto it = index.find(st.assign[i]);
    if (it != index.end()) labels[i] = it->second;
  }
  return {density::Mixture(std::move(comps), model, units, "object"), std::move(labels), dropped};
}

Summarised refit_partition(const std::vector<int>& labels, const FitData& data, density::OrientationModel model,
                           std::optional<double> min_weight, const std::string& units) {
  const int k = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
  std::vector<int> count(k, 0);
  for (int l : labels) ++count[l];
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return count[a] > count[b]; });
  const std::vector<char> keep = kept_components(count, min_weight);
  std::vector<density::Component> comps;
  std::vector<int> remap(k, -1);
  int dropped = 0;
  for (int j : order) {
    if (count[j] == 0) continue;
    if (!keep[static_cast<std::size_t>(j)]) {
      ++dropped;
      continue;
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix4d qq = Eigen::Matrix4d::Zero();
    Eigen::Vector4d qs = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (labels[i] != j) continue;
      mean += data.y[i];
      qq += data.q[i] * data.q[i].transpose();
      qs += data.q[i];
    }
    mean /= count[j];
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < data.size(); ++i)
      if (labels[i] == j) cov += (data.y[i] - mean) * (data.y[i] - mean).transpose();
    cov /= count[j];
    Eigen::Vector4d m;
    if (model == density::OrientationModel::kAntipodalVmf) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(qq);
      m = geometry::canonical(Eigen::Vector4d(es.eigenvectors().col(3)));
    } else {
      m = qs.norm() > 0 ? Eigen::Vector4d(qs.normalized()) : Eigen::Vector4d(1, 0, 0, 0);
    }
    const double kappa = refit_kappa(labels, j, data, model, m);
    remap[j] = static_cast<int>(comps.size());
    comps.emplace_back(static_cast<double>(count[j]), mean + data.mean, ensure_spd(cov, data), m, kappa);
  }
  std::vector<int> out(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) out[i] = remap[labels[i]];
  return {density::Mixture(std::move(comps), model, units, "object"), std::move(out), dropped};
}

std::size_t least_binder_loss(const std::vector<std::vector<std::int32_t>>& partitions, std::size_t n) {
  check_arg(!partitions.empty(), "garrt::dpmm::least_binder_loss", "no partitions");
  std::vector<float> psm(n * (n - 1) / 2 + 1, 0.0f);
  auto at = [n](std::size_t i, std::size_t j) { return i * (2 * n - i - 1) / 2 + (j - i - 1); };  // i < j
  const float w = 1.0f / static_cast<float>(partitions.size());
  for (const auto& p : partitions)
    for (std::size_t i = 0; i + 1 < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (p[i] == p[j]) psm[at(i, j)] += w;
  // loss(c) = Σ π² + Σ_{i<j, c_i = c_j} (1 − 2π_ij): only the second sum depends on c.
  std::size_t best = 0;
  double best_loss = std::numeric_limits<double>::infinity();
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t k = 0; k < partitions.size(); ++k) {
    std::map<std::int32_t, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < n; ++i) groups[partitions[k][i]].push_back(i);
    double loss = 0.0;
    for (const auto& [label, idx] : groups)
      for (std::size_t a = 0; a + 1 < idx.size(); ++a)
        for (std::size_t b = a + 1; b < idx.size(); ++b) loss += 1.0 - 2.0 * psm[at(idx[a], idx[b])];
    if (loss < best_loss) {
      best_loss = loss;
      best = k;
    }
  }
  return best;
}

}  // namespace garrt::dpmm
