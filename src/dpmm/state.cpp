#include "garrt/dpmm/state.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "garrt/stats/bessel.hpp"
#include "garrt/error.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::dpmm {

// A precision drawn from a nearly singular Wishart scale (a component whose points lie on a line or
// a plane, or repeat one position: see inverse_spd()) is SPD in exact arithmetic but may fail the
// Cholesky factorisation in floating point (the caller tried). Symmetrised, with the ridge of
// ridged_llt() (kept in `precision`), it is definite again; a precision that is not finite stays
// refused. Draws that factorise are untouched.
bool ClusterParams::make_definite(Eigen::LLT<Eigen::Matrix3d>& llt) {
  Eigen::Matrix3d p;
  if (!ridged_llt(0.5 * (precision + precision.transpose()), llt, &p, false)) return false;
  precision = p;
  return true;
}

bool ClusterParams::refresh_definite() {
  Eigen::LLT<Eigen::Matrix3d> llt(precision);
  if (llt.info() != Eigen::Success && !make_definite(llt)) return false;
  return refresh();
}

bool ClusterParams::refresh() {
  Eigen::LLT<Eigen::Matrix3d> llt(precision);
  if (llt.info() != Eigen::Success) return false;
  u = llt.matrixU();
  log_det_precision = 2.0 * (u.diagonal().array().log().sum());
  log_norm_pos = -1.5 * stats::kLog2Pi + 0.5 * log_det_precision;
  kappa_m = kappa * m;
  log_norm_ori = stats::log_vmf_normalizer(4, kappa);
  return std::isfinite(log_norm_pos);
}

std::int32_t ChainState::open(const ClusterParams& params) {
  std::int32_t s;
  if (!free.empty()) {
    s = free.back();
    free.pop_back();
  } else {
    s = static_cast<std::int32_t>(slots.size());
    slots.emplace_back();
  }
  slots[static_cast<std::size_t>(s)].stats = ClusterStats{};
  slots[static_cast<std::size_t>(s)].params = params;
  active.push_back(s);
  return s;
}

void ChainState::close(std::int32_t s) {
  for (std::size_t i = 0; i < active.size(); ++i) {
    if (active[i] == s) {
      active[i] = active.back();
      active.pop_back();
      break;
    }
  }
  free.push_back(s);
}

bool ridged_llt(const Eigen::Matrix3d& s, Eigen::LLT<Eigen::Matrix3d>& llt, Eigen::Matrix3d* ridged,
                bool unridged_first) {
  if (!s.allFinite()) return false;  // Eigen's LLT "factorises" NaN
  if (unridged_first) {
    llt.compute(s);
    if (ridged) *ridged = s;
    if (llt.info() == Eigen::Success) return true;
  }
  const double scale = s.diagonal().cwiseAbs().sum() / 3.0;
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  for (double ridge = 1e-12; ridge <= 1e-4; ridge *= 100.0) {
    const Eigen::Matrix3d p = s + ridge * scale * Eigen::Matrix3d::Identity();
    llt.compute(p);
    if (llt.info() == Eigen::Success) {
      if (ridged) *ridged = p;
      return true;
    }
  }
  return false;
}

Eigen::Matrix3d inverse_spd(const Eigen::Matrix3d& a) {
  Eigen::LLT<Eigen::Matrix3d> llt;
  if (!ridged_llt(0.5 * (a + a.transpose()), llt)) {
    throw NumericalError("garrt::dpmm: a scale matrix is not positive definite");
  }
  Eigen::Matrix3d inv = llt.solve(Eigen::Matrix3d::Identity());
  return 0.5 * (inv + inv.transpose());
}

double log_det_spd(const Eigen::Matrix3d& a) {
  Eigen::LLT<Eigen::Matrix3d> llt;
  if (!ridged_llt(0.5 * (a + a.transpose()), llt)) return -std::numeric_limits<double>::infinity();
  return 2.0 * Eigen::Matrix3d(llt.matrixL()).diagonal().array().log().sum();
}

}  // namespace garrt::dpmm
