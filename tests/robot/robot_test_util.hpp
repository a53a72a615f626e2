#pragma once
// Helpers shared by the robot and scene tests: bundled file paths, pose comparison, a throwaway
// directory, and URDF snippets.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "garrt/constants.hpp"
#include "garrt/robot/robot_model.hpp"

namespace garrt::test {

inline std::string up6_urdf() { return std::string(GARRT_DATA_DIR) + "/robots/up6/up6.urdf"; }
inline std::string up6_gripper() { return std::string(GARRT_DATA_DIR) + "/robots/up6/gripper.yaml"; }
inline std::string mug_yaml() { return std::string(GARRT_DATA_DIR) + "/objects/mug/mug.yaml"; }
inline std::string scene_file(int n) { return std::string(GARRT_DATA_DIR) + "/scenes/env" + std::to_string(n) + ".yaml"; }

inline double deg(double d) { return d * kPi / 180.0; }

/// Position distance (m) and rotation angle (rad) between two poses.
inline double position_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
inline double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  // Stable for tiny angles: the norm of the rotation vector of aᵀb.
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

/// A configuration drawn uniformly within the model's limits.
template <class URBG>
Eigen::VectorXd random_configuration(const robot::RobotModel& m, URBG& rng) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(m.dof()));
  for (std::size_t i = 0; i < m.dof(); ++i) {
    std::uniform_real_distribution<double> u(m.active_joint(i).lower, m.active_joint(i).upper);
    q[static_cast<Eigen::Index>(i)] = u(rng);
  }
  return q;
}

/// A directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("garrt_" + tag + "_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return (path_ / name).string();
  }

 private:
  std::filesystem::path path_;
};

/// The text of a file (a bundled URDF, to write a variant of it).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// `text` with every `from` replaced by `to` (at least one must be there).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  EXPECT_NE(text.find(from), std::string::npos) << from;
  for (std::size_t p = 0; (p = text.find(from, p)) != std::string::npos; p += to.size()) text.replace(p, from.size(), to);
  return text;
}

/// A one-link robot: a fixed base and one box link on a prismatic x joint, for collision cases.
inline std::string slider_urdf(const std::string& geometry) {
  return R"(<?xml version="1.0"?>
<robot name="slider">
  <link name="base"/>
  <link name="body"><collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry>)" +
         geometry + R"(</geometry></collision></link>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" velocity="1" effort="1"/></joint>
</robot>
)";
}

}  // namespace garrt::test
