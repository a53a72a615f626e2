#include "garrt/planning/goal_sampler.hpp"

#include <utility>

#include "garrt/error.hpp"

namespace garrt::planning {

Eigen::Isometry3d to_metres(const geometry::Pose& pose, double scale) {
  Eigen::Isometry3d t = pose.to_isometry();
  t.translation() *= scale;
  return t;
}

geometry::Pose from_metres(const Eigen::Isometry3d& pose, double scale) {
  geometry::Pose p = geometry::Pose::from_isometry(pose);
  p.position /= scale;
  return p;
}

Eigen::Isometry3d rolled_180(const Eigen::Isometry3d& object_T_tcp) {
  Eigen::Isometry3d roll = Eigen::Isometry3d::Identity();
  roll.linear() = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  return object_T_tcp * roll;
}

PoseSource density_pose_source(const density::Mixture& mixture, double sigma, double orientation_mass) {
  check_arg(mixture.frame() == "object", "garrt::planning::density_pose_source",
            "the density's frame must be \"object\" (TCP poses in the object frame), got \"", mixture.frame(), "\"");
  const double scale = geometry::metres_per_unit(mixture.units());
  auto model = std::make_shared<const TruncatedDensity>(mixture, sigma, orientation_mass);
  return [model, scale](stats::Engine& g) { return to_metres(model->sampler.sample(g).pose, scale); };
}

PoseSource fixed_pose_source(const Eigen::Isometry3d& object_T_tcp) {
  return [object_T_tcp](stats::Engine&) { return object_T_tcp; };
}

GoalSampler::GoalSampler(PlanningContext& context, PoseSource source, const GoalSamplerOptions& options)
    : context_(&context), source_(std::move(source)), options_(options) {
  check_arg(static_cast<bool>(source_), "garrt::planning::GoalSampler", "the pose source is empty");
}

std::size_t GoalSampler::configurations_of(const Eigen::Isometry3d& object_T_tcp, std::vector<robot::Joints6>& out,
                                           bool* had_ik) {
  // Every IK solution of the pose (and of the pose rolled 180°), then their validity in one call,
  // so that the broad phase checks them in batches. The tool (every shape rigid with the tip) sits
  // at the same place in all solutions of a pose: checked once, on the first, and when it touches
  // the environment none of them is kept.
  candidates_.clear();
  bool any_ik = false;
  const int variants = options_.try_roll_180 ? 2 : 1;
  for (int v = 0; v < variants; ++v) {
    const Eigen::Isometry3d pose = v == 0 ? object_T_tcp : rolled_180(object_T_tcp);
    context_->solve_ik(pose, ik_);
    if (ik_.empty()) continue;
    any_ik = true;
    if (ik_.size() > 1 && context_->tool_in_collision(ik_[0])) continue;
    candidates_.insert(candidates_.end(), ik_.begin(), ik_.end());
  }
  if (had_ik) *had_ik = any_ik;
  context_->valid_states(candidates_.data(), candidates_.size(), valid_.data());
  std::size_t added = 0;
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    if (!valid_[i]) continue;
    out.push_back(candidates_[i]);
    ++added;
  }
  return added;
}

std::size_t GoalSampler::draw(stats::Engine& g, std::vector<robot::Joints6>& out, Eigen::Isometry3d* object_T_tcp) {
  const Eigen::Isometry3d pose = source_(g);
  if (object_T_tcp) *object_T_tcp = pose;
  ++counts_.drawn;
  bool had_ik = false;
  const std::size_t added = configurations_of(pose, out, &had_ik);
  counts_.ik_solved += had_ik ? 1 : 0;
  counts_.valid += added > 0 ? 1 : 0;
  counts_.configurations += added;
  return added;
}

}  // namespace garrt::planning
