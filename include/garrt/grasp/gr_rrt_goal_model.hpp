#pragma once
/// @file
/// The goal model of the GR-RRT baseline (Reshef, Eizicovits & Berman 2014; thesis §4.1): a 6-D
/// Gaussian mixture over the position and the Euler angles of the successful grasps, fitted by
/// EM with BIC model selection, sampled with rejection outside each component's 3-σ box.
///
/// Features of a pose: (x, y, z, yaw, pitch, roll), the position in the map's unit and intrinsic
/// Z-Y'-X'' Euler angles in radians, R = Rz(yaw)·Ry(pitch)·Rx(roll) (URDF rpy with the same
/// names; motion/euler.hpp in degrees), yaw and roll in (−π, π], pitch in [−π/2, π/2]. The angles
/// are not cyclic in the model: grasps whose yaw or roll straddle ±π fall into two components (the
/// weakness of GR-RRT's models that the thesis names; kept, since this is the baseline).
///
/// Header-only, garrt::core.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "garrt/density/gaussian_mixture_em.hpp"
#include "garrt/error.hpp"
#include "garrt/geometry/pose.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::grasp {

/// Features (x, y, z, yaw, pitch, roll) of a pose; q and −q give the same angles. At gimbal lock
/// (|pitch| = π/2) roll is set to 0 and yaw takes the whole rotation about z.
inline Eigen::Matrix<double, 6, 1> gr_rrt_features(const geometry::Pose& pose) {
  const Eigen::Matrix3d r = geometry::to_rotation_matrix(pose.orientation.normalized());
  Eigen::Matrix<double, 6, 1> f;
  f.head<3>() = pose.position;
  const double horizontal = std::hypot(r(0, 0), r(1, 0));
  f[4] = std::atan2(-r(2, 0), horizontal);
  if (horizontal > 1e-12) {
    f[3] = std::atan2(r(1, 0), r(0, 0));
    f[5] = std::atan2(r(2, 1), r(2, 2));
  } else {
    f[3] = std::atan2(-r(0, 1), r(1, 1));
    f[5] = 0.0;
  }
  return f;
}

/// The pose of features (x, y, z, yaw, pitch, roll); its quaternion is canonical (w ≥ 0).
inline geometry::Pose gr_rrt_pose(const Eigen::Ref<const Eigen::VectorXd>& f) {
  check_arg(f.size() == 6, "garrt::grasp::gr_rrt_pose", "expected 6 features, got ", f.size());
  return {f.head<3>(), geometry::canonical(geometry::from_rpy(f[5], f[4], f[3]))};
}

/// GR-RRT's goal model: a Gaussian mixture over gr_rrt_features().
class GrRrtGoalModel {
 public:
  static constexpr int kDimension = 6;

  /// Wraps a fitted 6-D mixture.
  /// @throws InvalidArgument if it has no component, is not 6-D, its weights are not positive or
  ///         a covariance is not symmetric positive definite.
  explicit GrRrtGoalModel(density::GaussianMixtureFit gmm) : gmm_(std::move(gmm)) {
    constexpr const char* kWhere = "garrt::grasp::GrRrtGoalModel";
    const std::size_t k = gmm_.weights.size();
    check_arg(k >= 1, kWhere, "the mixture has no components");
    check_arg(gmm_.means.size() == k && gmm_.covariances.size() == k, kWhere, "weights, means and covariances differ in number");
    double total = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      check_arg(gmm_.weights[j] > 0.0 && std::isfinite(gmm_.weights[j]), kWhere, "weight ", j, " is not positive");
      check_arg(gmm_.means[j].size() == kDimension && gmm_.means[j].allFinite(), kWhere, "mean ", j,
                " is not a finite 6-vector");
      check_arg(gmm_.covariances[j].rows() == kDimension && gmm_.covariances[j].cols() == kDimension, kWhere,
                "covariance ", j, " is not 6 x 6");
      const Eigen::Matrix<double, 6, 6> c = gmm_.covariances[j];
      check_arg(c.allFinite() && (c - c.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * c.cwiseAbs().maxCoeff(), kWhere,
                "covariance ", j, " is not symmetric");
      const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(c);
      check_arg(llt.info() == Eigen::Success, kWhere, "covariance ", j, " is not positive definite");
      chol_.push_back(llt.matrixL());
      sigma_.push_back(c.diagonal().cwiseSqrt());
      mean_.push_back(gmm_.means[j]);
      total += gmm_.weights[j];
      cumulative_.push_back(total);
    }
    for (double& c : cumulative_) c /= total;
  }

  /// Fits a 6-D GMM over (x, y, z [map units], yaw, pitch, roll [rad], intrinsic Z-Y'-X'') of the
  /// poses by EM with BIC (density::fit_gmm_bic()).
  /// @throws InvalidArgument if poses is empty, as fit_gmm_bic(), or if a pose is not finite.
  static GrRrtGoalModel fit(const std::vector<geometry::Pose>& poses, const density::GmmEmOptions& options) {
    check_arg(!poses.empty(), "garrt::grasp::GrRrtGoalModel::fit", "no poses");
    Eigen::MatrixXd data(static_cast<Eigen::Index>(poses.size()), kDimension);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      check_arg(poses[i].position.allFinite() && poses[i].orientation.allFinite() && poses[i].orientation.norm() > 0.0,
                "garrt::grasp::GrRrtGoalModel::fit", "pose ", i, " is not finite or has a zero quaternion");
      data.row(static_cast<Eigen::Index>(i)) = gr_rrt_features(poses[i]).transpose();
    }
    return GrRrtGoalModel(density::fit_gmm_bic(data, options));
  }

  /// A pose (map units, object frame): pick a component by weight, draw, redraw while any
  /// coordinate is more than 3σ (σ² the covariance diagonal) from the component mean (thesis
  /// §4.2, GR-RRT's sampler), then back to a quaternion with w ≥ 0. Every draw is accepted with
  /// probability ≥ 1 − 6·0.0027, so the loop ends quickly.
  /// @param draws if not null, receives the number of Gaussian draws made (≥ 1).
  /// @param component if not null, receives the component index.
  template <class URBG>
  geometry::Pose sample(URBG& g, std::size_t* draws = nullptr, std::size_t* component = nullptr) const {
    const double u = stats::uniform01(g);
    std::size_t j = 0;
    while (j + 1 < cumulative_.size() && u >= cumulative_[j]) ++j;
    Eigen::Matrix<double, 6, 1> z, x;
    std::size_t n = 0;
    do {
      stats::standard_normals(g, z, kDimension);
      x = mean_[j] + chol_[j].template triangularView<Eigen::Lower>() * z;
      ++n;
    } while (!in_box(j, x));
    if (draws != nullptr) *draws = n;
    if (component != nullptr) *component = j;
    return gr_rrt_pose(x);
  }

  /// True when every coordinate of x is within 3σ of component j's mean (the acceptance test of
  /// sample()).
  bool in_box(std::size_t j, const Eigen::Matrix<double, 6, 1>& x) const {
    return ((x - mean_.at(j)).cwiseAbs().array() <= 3.0 * sigma_[j].array()).all();
  }

  /// The fitted mixture (over the features, in map units and radians).
  const density::GaussianMixtureFit& gmm() const { return gmm_; }

  /// K, weights, means, covariances, BIC by K, and the feature names and units.
  nlohmann::json to_json() const {
    nlohmann::json j;
    j["model"] = "gr-rrt-goal-gmm";
    j["features"] = {"x", "y", "z", "yaw", "pitch", "roll"};
    j["euler"] = "intrinsic Z-Y'-X'' (R = Rz(yaw) Ry(pitch) Rx(roll))";
    j["units"] = {{"position", "map units"}, {"angles", "rad"}};
    j["K"] = gmm_.components();
    j["weights"] = gmm_.weights;
    nlohmann::json means = nlohmann::json::array(), covariances = nlohmann::json::array();
    for (std::size_t k = 0; k < gmm_.weights.size(); ++k) {
      means.push_back(std::vector<double>(gmm_.means[k].data(), gmm_.means[k].data() + kDimension));
      nlohmann::json rows = nlohmann::json::array();
      for (int r = 0; r < kDimension; ++r) {
        std::vector<double> row(kDimension);
        for (int c = 0; c < kDimension; ++c) row[c] = gmm_.covariances[k](r, c);
        rows.push_back(row);
      }
      covariances.push_back(rows);
    }
    j["means"] = means;
    j["covariances"] = covariances;
    nlohmann::json bic = nlohmann::json::array();
    for (std::size_t k = 0; k < gmm_.bic_by_k.size(); ++k) bic.push_back({{"K", k + 1}, {"bic", gmm_.bic_by_k[k]}});
    j["bic_by_k"] = bic;
    j["bic"] = gmm_.bic;
    j["log_likelihood"] = gmm_.log_likelihood;
    j["iterations"] = gmm_.iterations;
    j["converged"] = gmm_.converged;
    return j;
  }

 private:
  density::GaussianMixtureFit gmm_;
  std::vector<Eigen::Matrix<double, 6, 6>> chol_;
  std::vector<Eigen::Matrix<double, 6, 1>> sigma_, mean_;
  std::vector<double> cumulative_;
};

}  // namespace garrt::grasp
