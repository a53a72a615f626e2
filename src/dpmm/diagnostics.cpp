#include "garrt/dpmm/diagnostics.hpp"

#include <algorithm>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <utility>

#include "garrt/error.hpp"

namespace garrt::dpmm {

namespace {

using Chains = std::vector<std::vector<double>>;

/// Each chain cut into two halves (the middle draw of an odd length dropped).
Chains split_chains(const Chains& chains) {
  Chains out;
  for (const auto& c : chains) {
    const std::size_t h = c.size() / 2;
    out.emplace_back(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(h));
    out.emplace_back(c.end() - static_cast<std::ptrdiff_t>(h), c.end());
  }
  return out;
}

/// z = Φ⁻¹((r − 3/8)/(S + 1/4)) of the pooled ranks r (ties share their average rank).
Chains rank_normalise(const Chains& chains) {
  std::vector<std::pair<double, std::size_t>> all;
  for (std::size_t c = 0; c < chains.size(); ++c)
    for (std::size_t t = 0; t < chains[c].size(); ++t) all.emplace_back(chains[c][t], c * chains[0].size() + t);
  std::sort(all.begin(), all.end());
  const double s = static_cast<double>(all.size());
  std::vector<double> z(all.size());
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].first == all[i].first) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // average of ranks i+1 .. j
    const double p = (rank - 0.375) / (s + 0.25);
    const double v = -std::sqrt(2.0) * boost::math::erfc_inv(2.0 * p);
    for (std::size_t k = i; k < j; ++k) z[all[k].second] = v;
    i = j;
  }
  Chains out = chains;
  for (std::size_t c = 0; c < chains.size(); ++c)
    for (std::size_t t = 0; t < chains[c].size(); ++t) out[c][t] = z[c * chains[0].size() + t];
  return out;
}

double mean(const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0) / x.size(); }

/// The sample variance; exactly 0 for a constant chain (the mean of equal values can differ from
/// them in the last digit, and a W of 1e-33 made R̂ 7e14 instead of ∞ for chains that each stayed at
/// their own value).
double variance(const std::vector<double>& x) {
  if (std::all_of(x.begin(), x.end(), [&](double v) { return v == x[0]; })) return 0.0;
  const double m = mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return s / (x.size() - 1.0);
}

/// Classic R̂ = √(var⁺ / W) of equal-length chains.
double rhat_classic(const Chains& chains) {
  const double n = static_cast<double>(chains[0].size());
  std::vector<double> means, vars;
  for (const auto& c : chains) {
    means.push_back(mean(c));
    vars.push_back(variance(c));
  }
  const double w = mean(vars);
  const double b = n * (chains.size() > 1 ? variance(means) : 0.0);
  if (!(w > 0.0)) return b > 0.0 ? std::numeric_limits<double>::infinity() : 1.0;
  const double var_plus = (n - 1.0) / n * w + b / n;
  return std::sqrt(var_plus / w);
}

bool all_equal(const Chains& chains) {
  for (const auto& c : chains)
    for (double v : c)
      if (v != chains[0][0]) return false;
  return true;
}

}  // namespace

double split_rhat(const std::vector<std::vector<double>>& chains) {
  check_arg(!chains.empty() && chains[0].size() >= 4, "garrt::dpmm::split_rhat", "need at least 4 draws per chain");
  for (const auto& c : chains) check_arg(c.size() == chains[0].size(), "garrt::dpmm::split_rhat", "chains differ in length");
  if (all_equal(chains)) return 1.0;
  const auto split = split_chains(chains);
  const double bulk = rhat_classic(rank_normalise(split));
  std::vector<double> pooled;
  for (const auto& c : split) pooled.insert(pooled.end(), c.begin(), c.end());
  std::nth_element(pooled.begin(), pooled.begin() + static_cast<std::ptrdiff_t>(pooled.size() / 2), pooled.end());
  const double med = pooled[pooled.size() / 2];
  auto folded = split;
  for (auto& c : folded)
    for (double& v : c) v = std::fabs(v - med);
  const double tail = all_equal(folded) ? 1.0 : rhat_classic(rank_normalise(folded));
  return std::max(bulk, tail);
}

double bulk_ess(const std::vector<std::vector<double>>& chains) {
  check_arg(!chains.empty() && chains[0].size() >= 4, "garrt::dpmm::bulk_ess", "need at least 4 draws per chain");
  const double total = static_cast<double>(chains.size() * chains[0].size());
  if (all_equal(chains)) return total;
  const auto z = rank_normalise(split_chains(chains));
  const std::size_t m = z.size(), n = z[0].size();
  std::vector<double> means(m), vars(m);
  for (std::size_t c = 0; c < m; ++c) {
    means[c] = mean(z[c]);
    vars[c] = variance(z[c]);
  }
  const double w = mean(vars);
  const double b = n * (m > 1 ? variance(means) : 0.0);
  const double var_plus = (n - 1.0) / n * w + b / n;
  if (!(var_plus > 0.0)) return total;
  auto rho = [&](std::size_t lag) {
    double acov = 0.0;
    for (std::size_t c = 0; c < m; ++c) {
      double s = 0.0;
      for (std::size_t t = 0; t + lag < n; ++t) s += (z[c][t] - means[c]) * (z[c][t + lag] - means[c]);
      acov += s / n;
    }
    acov /= m;
    return 1.0 - (w * (n - 1.0) / n - acov) / var_plus;
  };
  double tau = -1.0;
  double prev_pair = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; 2 * k + 1 < n; ++k) {
    double pair = rho(2 * k) + rho(2 * k + 1);
    if (pair < 0.0) break;
    pair = std::min(pair, prev_pair);  // initial monotone sequence
    prev_pair = pair;
    tau += 2.0 * pair;
  }
  tau = std::max(tau, 1.0 / std::log10(total));
  return static_cast<double>(m * n) / tau;
}

}  // namespace garrt::dpmm
