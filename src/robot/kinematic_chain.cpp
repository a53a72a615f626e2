// KinematicChain: a model's active chain with the fixed joints folded into constant transforms.

#include "garrt/robot/kinematic_chain.hpp"

#include <algorithm>
#include <cmath>

#include "garrt/error.hpp"

namespace garrt::robot {

KinematicChain::KinematicChain(const RobotModel& model) {
  const std::size_t n = model.dof();
  check_arg(n >= 1 && n <= kMaxJoints, "garrt::robot::KinematicChain", "the chain has ", n,
            " active joints; 1 to ", kMaxJoints, " are supported");
  std::vector<const Joint*> path;  // root → tip
  for (int l = model.tip_link(); model.links()[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const Joint& j = model.joints()[static_cast<std::size_t>(model.links()[static_cast<std::size_t>(l)].parent_joint)];
    path.push_back(&j);
    l = j.parent_link;
  }
  std::reverse(path.begin(), path.end());
  Eigen::Isometry3d acc = Eigen::Isometry3d::Identity();
  for (const Joint* j : path) {
    if (j->active_index < 0) {
      acc = acc * j->origin;  // fixed (a passive joint is never on the path)
      continue;
    }
    before_.push_back(acc * j->origin);
    axes_.push_back(j->axis);
    prismatic_.push_back(j->type == JointType::kPrismatic);
    continuous_.push_back(j->type == JointType::kContinuous);
    acc = Eigen::Isometry3d::Identity();
  }
  after_ = acc;
  lower_ = model.lower_limits();
  upper_ = model.upper_limits();
  first_origin_ = before_.front().translation();
  reach_ = after_.translation().norm();
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) reach_ += before_[i].translation().norm();
    if (prismatic_[i]) reach_ += std::max(std::abs(lower_[static_cast<Eigen::Index>(i)]), std::abs(upper_[static_cast<Eigen::Index>(i)]));
  }
}

Eigen::Isometry3d KinematicChain::motion(std::size_t i, double value) const {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (prismatic_[i]) {
    m.translation() = value * axes_[i];
  } else {
    m.linear() = Eigen::AngleAxisd(value, axes_[i]).toRotationMatrix();
  }
  return m;
}

Eigen::Isometry3d KinematicChain::tip_pose(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  GARRT_ASSERT(static_cast<std::size_t>(q.size()) == dof());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < dof(); ++i) t = t * before_[i] * motion(i, q[static_cast<Eigen::Index>(i)]);
  return t * after_;
}

void KinematicChain::tip_pose_and_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Isometry3d& pose,
                                           ChainJacobian& jacobian) const {
  GARRT_ASSERT(static_cast<std::size_t>(q.size()) == dof());
  const auto n = static_cast<Eigen::Index>(dof());
  jacobian.resize(6, n);
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 8> origin(3, n), axis(3, n);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < dof(); ++i) {
    t = t * before_[i];
    const auto c = static_cast<Eigen::Index>(i);
    origin.col(c) = t.translation();
    axis.col(c) = t.linear() * axes_[i];
    t = t * motion(i, q[c]);
  }
  pose = t * after_;
  const Eigen::Vector3d p = pose.translation();
  for (Eigen::Index c = 0; c < n; ++c) {
    if (prismatic_[static_cast<std::size_t>(c)]) {
      jacobian.col(c) << axis.col(c), Eigen::Vector3d::Zero();
    } else {
      jacobian.col(c) << axis.col(c).cross(p - origin.col(c)), axis.col(c);
    }
  }
}

}  // namespace garrt::robot
