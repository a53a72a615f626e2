// Inverse kinematics without the planner: loads a URDF with garrt::robot alone (no OMPL), puts the
// arm at a configuration, and checks that every IK solution of that tip pose reaches it.
//   garrt-consumer-ik robot.urdf

#include <garrt/robot/inverse_kinematics.hpp>

#include <algorithm>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: garrt-consumer-ik ROBOT.urdf\n";
    return 2;
  }
  try {
    const auto model = garrt::robot::RobotModel::load(argv[1]);
    const garrt::robot::InverseKinematics ik(model);
    Eigen::VectorXd q = 0.5 * (model.lower_limits() + model.upper_limits());
    q += 0.1 * (model.upper_limits() - model.lower_limits());
    const Eigen::Isometry3d pose = model.tip_pose(q);
    const auto solutions = ik.solve(pose);
    double worst = 0.0;
    for (const auto& s : solutions) worst = std::max(worst, (model.tip_pose(s).translation() - pose.translation()).norm());
    std::cout << (ik.analytic() ? "analytic" : "numerical") << " IK: " << solutions.size()
              << " solutions, largest position error " << worst << " m\n";
    return !solutions.empty() && worst < 1e-9 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "garrt-consumer-ik: " << e.what() << '\n';
    return 2;
  }
}
