#pragma once
// Fixtures of the planning tests: the shipped env1 scene (optionally with extra obstacles), a
// one-component density around a handle grasp, and a small graspability map made in the test.

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "garrt/density/mixture.hpp"
#include "garrt/io/pose_csv.hpp"
#include "garrt/scene/scene.hpp"

namespace garrt::planning::testing {

/// Text of data/scenes/<name>.yaml with `extra` appended to its obstacle list.
inline std::string scene_text(const std::string& name, const std::string& extra = "") {
  std::ifstream in(std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str() + extra;
}

/// A scene from data/scenes (paths resolve against data/scenes), with extra obstacles.
inline scene::Scene load_test_scene(const std::string& name, const std::string& extra = "") {
  return scene::parse_scene(scene_text(name, extra), std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml");
}

/// A cage (solid box) over the mug of env1: every grasp puts the gripper in collision.
inline const char* kCage = "  - { name: cage, box: [0.30, 0.30, 0.30], pose: { xyz: [0.85, 0, 0.55] } }\n";

/// The handle grasp of the mug: TCP on the handle's outer side (6.9, 0, 5.0) cm, approaching the
/// body (−x) tilted 30° downwards, jaws closing along ±y. (Horizontal, the wrist would touch the
/// table in env1.)
inline Eigen::Isometry3d handle_grasp_m() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d horizontal;
  horizontal << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  t.linear() = Eigen::AngleAxisd(-30.0 * 3.14159265358979323846 / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() *
               horizontal;
  t.translation() << 0.069, 0.0, 0.050;
  return t;
}
inline geometry::Quaternion handle_quaternion() {
  return geometry::canonical(geometry::from_rotation_matrix(handle_grasp_m().linear()));
}

/// One component around the handle grasp, in cm (σ = 2 mm, κ as given).
inline density::Mixture handle_density(double kappa = 200.0, const std::string& units = "cm") {
  const double s = units == "cm" ? 1.0 : (units == "m" ? 0.01 : 10.0);
  const Eigen::Vector3d mean = Eigen::Vector3d(6.9, 0.0, 5.0) * s;
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 0.04 * s * s;
  return density::Mixture({density::Component(1.0, mean, cov, handle_quaternion(), kappa)},
                          density::OrientationModel::kAntipodalVmf, units, "object");
}

/// A map (cm) with good handle grasps (quality 0.9) on a small grid around the handle grasp, and
/// bad poses (quality 0) elsewhere: above the mug, and approaching from −x.
inline io::PoseTable test_map() {
  io::PoseTable t;
  const geometry::Quaternion q = handle_quaternion();
  for (double dx : {-0.5, 0.0, 0.5}) {
    for (double dz : {-0.5, 0.0, 0.5}) {
      t.poses.push_back({Eigen::Vector3d(6.9 + dx, 0.0, 5.0 + dz), q});
      t.quality.push_back(0.9);
    }
  }
  t.poses.push_back({Eigen::Vector3d(0.0, 0.0, 20.0), geometry::Quaternion(0.0, 1.0, 0.0, 0.0)});
  t.quality.push_back(0.0);
  t.poses.push_back({Eigen::Vector3d(-15.0, 0.0, 5.0), geometry::Quaternion(std::sqrt(0.5), 0.0, std::sqrt(0.5), 0.0)});
  t.quality.push_back(0.0);
  return t;
}

}  // namespace garrt::planning::testing
