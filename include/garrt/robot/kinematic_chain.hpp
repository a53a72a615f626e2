#pragma once
/// @file
/// The root → tip chain of a RobotModel, flattened for fast, allocation-free forward kinematics and
/// Jacobians: the fixed transforms between consecutive active joints (fixed joints folded in) and
/// each active joint's axis. Numerical inverse kinematics iterates on it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "garrt/robot/robot_model.hpp"

namespace garrt::robot {

/// A 6 × n geometric Jacobian (rows: linear velocity of the tip origin, then angular velocity; base
/// frame), stored inline for up to 8 joints.
using ChainJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 8>;

/// The active chain of a model. Copyable; every query is const and thread-safe.
class KinematicChain {
 public:
  static constexpr std::size_t kMaxJoints = 8;

  /// @throws InvalidArgument if the model has no active joint or more than kMaxJoints.
  explicit KinematicChain(const RobotModel& model);

  std::size_t dof() const { return axes_.size(); }
  /// Joint limits in configuration order (±π for continuous joints).
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// True for continuous joints (no limit).
  bool continuous(std::size_t i) const { return continuous_[i]; }

  /// Tip pose in the base frame (equals RobotModel::tip_pose()).
  Eigen::Isometry3d tip_pose(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Tip pose and the geometric Jacobian of the tip (equals RobotModel::jacobian(q, tip)) in one pass.
  void tip_pose_and_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Isometry3d& pose,
                             ChainJacobian& jacobian) const;

  /// An upper bound (m) on the distance from the first joint's axis origin to the tip origin over
  /// all configurations: the sum of the link offsets. Targets farther away are unreachable.
  double reach() const { return reach_; }
  /// Origin of the first joint's frame in the base frame (fixed).
  const Eigen::Vector3d& first_joint_origin() const { return first_origin_; }

 private:
  Eigen::Isometry3d motion(std::size_t i, double value) const;

  std::vector<Eigen::Isometry3d> before_;  // before_[i]: frame after joint i−1's motion → joint i frame
  Eigen::Isometry3d after_ = Eigen::Isometry3d::Identity();  // frame after the last motion → tip
  std::vector<Eigen::Vector3d> axes_;      // unit axis in the joint frame
  std::vector<bool> prismatic_, continuous_;
  Eigen::VectorXd lower_, upper_;
  Eigen::Vector3d first_origin_ = Eigen::Vector3d::Zero();
  double reach_ = 0.0;
};

}  // namespace garrt::robot
