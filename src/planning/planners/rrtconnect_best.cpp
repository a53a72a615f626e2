// "rrtconnect-best": OMPL's RRTConnect to the single best-graded reachable grasp of the
// graspability map — the collision-free IK solutions of that grasp (both jaw orders) as goal states.

#include <algorithm>
#include <numeric>

#include "common.hpp"
#include "garrt/error.hpp"

namespace garrt::planning::planners {

namespace {

// The best grasp: the map's rows by decreasing quality (stable), the first with a collision-free
// IK solution.
class PreparedBest : public Prepared {
 public:
  explicit PreparedBest(const PrepareInputs& in) : options_(in.options), models_(&in.models) {
    const auto& map = *in.inputs.map;
    const double map_scale = in.models.map_scale;
    std::vector<std::size_t> order(map.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return map.quality[a] > map.quality[b]; });
    GoalSampler sampler(in.context, fixed_pose_source(Eigen::Isometry3d::Identity()), in.models.sampler_options);
    std::vector<robot::Joints6> configs;
    bool any_ik = false;
    for (std::size_t row : order) {
      const Eigen::Isometry3d pose = to_metres(map.poses[row], map_scale);
      bool had_ik = false;
      configs.clear();
      ++counts_.drawn;
      const std::size_t n = sampler.configurations_of(pose, configs, &had_ik);
      counts_.ik_solved += had_ik ? 1 : 0;
      any_ik = any_ik || had_ik;
      if (n > 0) {
        counts_.valid = 1;
        counts_.configurations = n;
        best_ = pose;
        const geometry::Pose cm = map.poses[row];
        json_ = {{"map_row", row},
                 {"line", map.lines.empty() ? 0 : map.lines[row]},
                 {"quality", map.quality[row]},
                 {"position", {cm.position[0], cm.position[1], cm.position[2]}},
                 {"orientation", {cm.orientation[0], cm.orientation[1], cm.orientation[2], cm.orientation[3]}},
                 {"units", "map units"},
                 {"configurations", n},
                 {"grasps_tried", counts_.drawn}};
        break;
      }
    }
    if (!any_ik) {
      throw InvalidArgument(in.scene.source.string() + ": object unreachable: no grasp of the map " +
                            in.inputs.map_source + " has an inverse-kinematics solution");
    }
    if (!best_) json_ = {{"grasps_tried", counts_.drawn}, {"reachable", 0}};
  }

  nlohmann::json goal_model() const override { return {{"best_grasp", json_}}; }
  std::unique_ptr<Instance> instance(PlanningContext& context) const override;

  ExperimentOptions options_;
  const SharedModels* models_;
  std::optional<Eigen::Isometry3d> best_;
  GoalDrawCounts counts_;
  nlohmann::json json_;
};

class BestInstance : public Instance {
 public:
  BestInstance(PlanningContext& context, const PreparedBest& p) : context_(&context), p_(&p) {
    if (p.best_) {
      GoalSampler sampler(context, fixed_pose_source(*p.best_), p.models_->sampler_options);
      sampler.configurations_of(*p.best_, configs_);
    }
  }
  PlanOutcome plan(const RunRequest& run) override {
    const double range = p_->options_.range;
    return plan_with_ompl(
        *context_, run, [range](const auto& si, std::uint64_t seed) { return make_rrtconnect(si, seed, range); },
        configs_, p_->counts_);
  }
  bool is_goal(const robot::Joints6& q) const override {
    return std::any_of(configs_.begin(), configs_.end(),
                       [&](const robot::Joints6& g) { return (g - q).cwiseAbs().maxCoeff() <= 1e-9; });
  }

 private:
  PlanningContext* context_;
  const PreparedBest* p_;
  std::vector<robot::Joints6> configs_;
};

std::unique_ptr<Instance> PreparedBest::instance(PlanningContext& context) const {
  return std::make_unique<BestInstance>(context, *this);
}

}  // namespace

Definition rrtconnect_best() {
  Definition d;
  d.info = {"rrtconnect-best", "geometric_RRTConnect-best-grasp",
            "OMPL's RRTConnect to the best-graded reachable grasp of the graspability map", false, true};
  d.prepare = [](const PrepareInputs& in) -> std::shared_ptr<const Prepared> {
    return std::make_shared<PreparedBest>(in);
  };
  return d;
}

}  // namespace garrt::planning::planners
