#include "garrt/planning/gr_rrt_goals.hpp"

#include <memory>
#include <vector>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"

#include "garrt/grasp/gr_rrt_goal_model.hpp"

namespace garrt::planning {

GrRrtGoals fit_gr_rrt_goals(const io::PoseTable& map, double min_quality, double metres_per_unit, int max_components,
                            std::uint64_t seed) {
  constexpr const char* kWhere = "garrt::planning::fit_gr_rrt_goals";
  check_arg(map.has_quality(), kWhere, "the graspability map has no quality column");
  std::vector<geometry::Pose> poses;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map.quality[i] >= min_quality) poses.push_back(map.poses[i]);
  }
  check_arg(poses.size() >= 2, kWhere, "the graspability map has ", poses.size(), " rows with quality >= ",
            min_quality, "; at least 2 are needed");
  density::GmmEmOptions options;
  options.max_components = max_components;
  options.seed = seed;
  auto model = std::make_shared<const grasp::GrRrtGoalModel>(grasp::GrRrtGoalModel::fit(poses, options));
  GrRrtGoals out;
  out.fitted = poses.size();
  out.model = model->to_json();
  out.source = [model, metres_per_unit](stats::Engine& g) { return to_metres(model->sample(g), metres_per_unit); };
  out.contains = [model, metres_per_unit](const Eigen::Isometry3d& object_T_tcp) {
    const Eigen::Matrix<double, 6, 1> f = grasp::gr_rrt_features(from_metres(object_T_tcp, metres_per_unit));
    const std::size_t k = model->gmm().weights.size();
    for (const double dyaw : {0.0, kTwoPi, -kTwoPi}) {
      for (const double droll : {0.0, kTwoPi, -kTwoPi}) {
        Eigen::Matrix<double, 6, 1> x = f;
        x[3] += dyaw;
        x[5] += droll;
        for (std::size_t j = 0; j < k; ++j) {
          if (model->in_box(j, x)) return true;
        }
      }
    }
    return false;
  };
  return out;
}

}  // namespace garrt::planning
