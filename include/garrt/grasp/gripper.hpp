#pragma once
/// @file
/// The two-jaw parallel gripper (FESTO HGPL-25-60-A with the lab's fingers, thesis §4.3.1 and
/// Figure 4.3) as boxes: a palm and two fingers whose inner faces are `opening` apart.
///
/// Mount frame M: the robot flange, z out of the flange, the jaws closing along y. The palm fills
/// z ∈ [0, palm.z] (centred in x and y); each finger is a box of `finger` size from z = palm.z to
/// palm.z + finger.z, the left finger at y ∈ [opening/2, opening/2 + finger.y], the right one
/// mirrored. TCP frame T: M translated by `tcp` along z (same axes), so in T the approach direction
/// is +z, the closing direction ±y, and the finger pads are the planes y = ±opening/2.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "garrt/shape/shape.hpp"

namespace garrt::robot {
class RobotModel;
}

namespace garrt::grasp {

/// Which finger: left at +y, right at −y (in the mount and TCP frames).
enum class FingerSide { kLeft, kRight };

/// A finger's inner face in the TCP frame: the rectangle centre, its outward normal (pointing at
/// the other finger) and its extent along x (width) and z (length).
struct FingerPad {
  Eigen::Vector3d centre;
  Eigen::Vector3d normal;
  double width = 0.0;
  double length = 0.0;
};

/// Names of the gripper's parts in a URDF (see data/robots/up6/gripper.yaml).
struct GripperUrdfBinding {
  std::string mount_link = "flange";
  std::string palm_link = "gripper_palm";  ///< link carrying the palm box; fingers: the finger joints' children
  std::string tcp_link = "tcp";
  /// Prismatic finger joints; each moves opening/2. Joints that mimic another are driven by it.
  std::vector<std::string> finger_joints;
};

/// A parallel-jaw gripper as three boxes. A small value type.
class Gripper {
 public:
  /// @throws InvalidArgument when a size is not finite and > 0, or tcp is not finite.
  Gripper(std::string name, const Eigen::Vector3d& palm, const Eigen::Vector3d& finger, double stroke, double tcp,
          GripperUrdfBinding urdf = {});

  const std::string& name() const { return name_; }
  const Eigen::Vector3d& palm_size() const { return palm_; }
  const Eigen::Vector3d& finger_size() const { return finger_; }
  /// Largest opening between the finger pads (m); openings are in [0, stroke()].
  double stroke() const { return stroke_; }
  /// Distance of the TCP from the mount face along z (m).
  double tcp_offset() const { return tcp_; }
  const GripperUrdfBinding& urdf() const { return urdf_; }

  /// mount_T_tcp: the TCP frame in the mount frame.
  Eigen::Isometry3d mount_T_tcp() const;
  /// Palm, left and right finger boxes at `opening`, in the TCP frame (or the mount frame).
  /// @throws InvalidArgument if opening is outside [0, stroke()].
  std::vector<shape::Shape> shapes(double opening, bool in_mount_frame = false) const;
  /// A finger's inner face at `opening` (TCP frame). @throws InvalidArgument as shapes().
  FingerPad pad(FingerSide side, double opening) const;
  /// Fingertip distance from the TCP along +z (palm.z + finger.z − tcp).
  double fingertip_offset() const { return palm_.z() + finger_.z() - tcp_; }

  /// Sets the model's finger joints for `opening` (each non-mimic finger joint to opening/2).
  /// @throws InvalidArgument for an opening outside [0, stroke()] or joints the model lacks.
  void apply_opening(robot::RobotModel& model, double opening) const;

 private:
  void check_opening(double opening, const char* where) const;

  std::string name_;
  Eigen::Vector3d palm_, finger_;
  double stroke_ = 0.0, tcp_ = 0.0;
  GripperUrdfBinding urdf_;
};

/// Reads a gripper file ("format: garrt-gripper", version 1; data/robots/up6/gripper.yaml).
/// @throws ParseError "<file>:<line>: <field>: <what>"; IoError if it cannot be read.
Gripper read_gripper(const std::filesystem::path& path);

/// Checks that a model carries this gripper: the binding's links and joints exist, the tcp link is
/// mount_T_tcp from the mount link, and the palm and finger collision boxes have the gripper's sizes
/// (to 1e-9 m). @returns "" when they agree, else the first difference.
std::string compare_with_model(const Gripper& gripper, const robot::RobotModel& model);

}  // namespace garrt::grasp
