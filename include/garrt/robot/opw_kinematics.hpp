#pragma once
/// @file
/// Analytic inverse kinematics of ortho-parallel 6R arms with a spherical wrist, after
/// M. Brandstötter, A. Angerer, M. Hofbaur, "An analytical solution of the inverse kinematics
/// problem of industrial serial manipulators with an ortho-parallel basis and a spherical wrist",
/// Austrian Robotics Workshop 2014 (the "OPW" parameterisation).
///
/// The canonical OPW arm, in its own base frame O and with canonical joint angles θ:
/// - axis 1 is O's z axis; axes 2 and 3 are parallel to O's y axis after the rotation θ1;
/// - at θ = 0 the arm stands upright ("candle"): axis 2 passes through (a1, ·, c1), axis 3 lies c2
///   above it, the wrist centre C is at (a1 + a2, b, c1 + c2 + c3), and the end frame e sits c4
///   further up, with the orientation of O;
/// - C = Rz(θ1)·[a1 + c2 sin θ2 + k sin(θ2 + θ3 + ψ3), b, ·] with z = c1 + c2 cos θ2 + k cos(θ2 + θ3 + ψ3),
///   k = √(a2² + c3²), ψ3 = atan2(a2, c3); O_R_e = Rz(θ1)·Ry(θ2 + θ3)·Rz(θ4)·Ry(θ5)·Rz(θ6);
///   O_p_e = C + c4·O_R_e·e_z (Brandstötter et al. 2014, eqs. 1–4).
///
/// A model's joints q map to the canonical angles by θ_i = sign_i·q_i + offset_i, and its frames by
/// two constant transforms, base_T_opw (model base → O) and e_T_tip (e → the model's tip link).
/// from_model() derives all of these from a URDF's geometry at q = 0 and then checks forward
/// kinematics against the model, so the published parameters (for the UP6: a1 0.150, a2 −0.130,
/// b 0, c1 0.450, c2 0.570, c3 0.640, c4 0.095 m) are verified rather than trusted.
///
/// Solving: the wrist centre gives up to two shoulder (θ1), two elbow (θ3) and, per arm solution,
/// two wrist (θ4, θ5, θ6) branches — at most 8 — and each joint whose limits span more than 2π
/// adds its q ± 2π alternatives. The arm part follows the paper's geometric derivation (law of
/// cosines in the arm plane); the wrist angles are the ZYZ Euler angles of (O_R_c)ᵀ·O_R_e. At a wrist
/// singularity (θ5 = 0 or π) only θ4 ± θ6 is defined: θ4 is set so that q4 = 0. θ6 is computed from
/// θ4 and θ5 (the rotation left for it), not read off independently, so the composed rotation stays
/// exact however ill-determined θ4 is near a singularity.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "garrt/robot/ik_solutions.hpp"
#include "garrt/robot/robot_model.hpp"

namespace garrt::robot {

/// OPW geometry (metres), joint offsets (radians) and signs, plus the frames that bind it to a model.
struct OpwParameters {
  double a1 = 0.0, a2 = 0.0, b = 0.0, c1 = 0.0, c2 = 0.0, c3 = 0.0, c4 = 0.0;
  std::array<double, 6> offsets{};                 ///< θ_i = sign_i·q_i + offset_i
  std::array<int, 6> signs{{1, 1, 1, 1, 1, 1}};    ///< ±1
  Eigen::Isometry3d base_T_opw = Eigen::Isometry3d::Identity();  ///< model base → OPW base O
  Eigen::Isometry3d e_T_tip = Eigen::Isometry3d::Identity();     ///< OPW end frame e → model tip
};

/// Options of OpwKinematics::from_model().
struct OpwExtractionOptions {
  /// Link whose origin defines c4 (the flange). It must follow the sixth joint on the chain; its
  /// origin must lie on axis 6. Empty: the tip link if its origin lies on axis 6, else the projection
  /// of the tip origin onto axis 6.
  std::string flange_link;
  /// Geometric tolerance (m, rad) of the structure tests and of the forward-kinematics check.
  double tolerance = 1e-9;
  /// The same tolerance for idealised_from_model(): a chain within it is *nearly* OPW. 1e-5 (m and
  /// rad) admits the rounding of angles in URDFs — π/2 written 1.5708 is 3.7e-6 rad off, and tilts
  /// what follows it by as little, which moves a 1.4 m arm's joints by under 5.2e-6 m — and refuses
  /// the offsets of genuinely non-OPW designs (0.1 mm and more). InverseKinematics refines only
  /// when it exceeds `tolerance`: 0 turns the refined path off (such arms are solved numerically).
  double near_tolerance = 1e-5;
};

/// The OPW solver bound to one model's joint limits. Copyable; solve() is const and allocation-free.
class OpwKinematics {
 public:
  /// @param parameters geometry and binding; `lower`/`upper` the joint limits of q (radians);
  ///        `wraps[i]` true for continuous joints (reported in (−π, π], never limited).
  /// @throws InvalidArgument for non-finite parameters, c2 or k = √(a2² + c3²) not > 0, signs not ±1,
  ///         or lower > upper.
  OpwKinematics(const OpwParameters& parameters, const Joints6& lower, const Joints6& upper,
                const std::array<bool, 6>& wraps = {});

  /// Derives the parameters of a 6-revolute-joint chain from its geometry at q = 0 and verifies
  /// them: OPW forward kinematics must equal the model's tip pose to `tolerance` at q = 0 and at 64
  /// spread configurations. @returns std::nullopt when the chain is not ortho-parallel with a
  /// spherical wrist (axes not as above, wrist axes not intersecting, not 6 revolute joints).
  /// @throws InvalidArgument if options.flange_link is not a link after joint 6 on the chain.
  static std::optional<OpwKinematics> from_model(const RobotModel& model, const OpwExtractionOptions& options = {});

  /// Why from_model() returned nullopt for this model, with the size of the deviation ("axis 2 is
  /// 2.7e-08 rad from perpendicular to axis 1"), or "" if it would not.
  static std::string why_not_opw(const RobotModel& model, const OpwExtractionOptions& options = {});

  /// For a chain that is OPW only within options.near_tolerance (its URDF's angles rounded, say):
  /// the ideal OPW arm fitted to its geometry at q = 0 as from_model() does, with its base frame
  /// made orthonormal (axis 2 projected perpendicular to axis 1) and axis 4 put into the arm plane,
  /// verified by forward kinematics to 10 × near_tolerance. Its solutions are near the model's, not
  /// at them: InverseKinematics refines them on the exact chain. Also works for an exact OPW chain.
  /// @returns std::nullopt, with the reason ("axis 2 is 0.01 rad from perpendicular to axis 1") in
  ///          *why when given, when the chain is not even nearly OPW.
  /// @throws InvalidArgument if near_tolerance is not finite and > 0, or as from_model().
  static std::optional<OpwKinematics> idealised_from_model(const RobotModel& model,
                                                           const OpwExtractionOptions& options = {},
                                                           std::string* why = nullptr);

  const OpwParameters& parameters() const { return p_; }
  const Joints6& lower() const { return lower_; }
  const Joints6& upper() const { return upper_; }
  /// True for the joints reported in (−π, π] without limits (continuous joints).
  const std::array<bool, 6>& wraps() const { return wraps_; }

  /// Tip pose in the model base frame at joint values q.
  Eigen::Isometry3d forward(const Joints6& q) const;

  /// Every solution within the joint limits (± 1e-12 rad) whose tip pose is base_T_tip, appended to
  /// `out` after clearing it; ±2π alternatives of joints whose range exceeds 2π included. Up to 8
  /// branches (arm side, elbow, wrist flip), each followed by its ±2π copies; when there are more
  /// solutions than IkSolutions::kCapacity, one solution of every branch comes first (each joint at
  /// its representative nearest 0), then the copies in branch order until the list is full
  /// (truncated()). At most 8 representatives per joint and branch (around the one nearest 0).
  /// Unreachable poses (and non-finite input) give no solution. Allocation-free.
  /// @returns out.size().
  std::size_t solve(const Eigen::Isometry3d& base_T_tip, IkSolutions& out) const;

  /// Convenience overload returning the solutions.
  IkSolutions solve(const Eigen::Isometry3d& base_T_tip) const {
    IkSolutions s;
    solve(base_T_tip, s);
    return s;
  }

  /// Canonical angles θ for joint values q (θ_i = sign_i·q_i + offset_i).
  Joints6 to_canonical(const Joints6& q) const;
  /// Canonical OPW forward kinematics: pose of e in O.
  Eigen::Isometry3d canonical_forward(const Joints6& theta) const;

 private:
  static constexpr int kMaxBranches = 8;  ///< arm sides × elbows × wrist flips
  /// Appends the solutions of the n branches (canonical angles) within the limits to out.
  void emit(const std::array<Joints6, kMaxBranches>& branches, int n, IkSolutions& out) const;

  OpwParameters p_;
  Joints6 lower_, upper_;
  std::array<bool, 6> wraps_{};
  // Precomputed.
  double k_ = 0.0, psi3_ = 0.0;
  Eigen::Isometry3d opw_T_base_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tip_T_e_ = Eigen::Isometry3d::Identity();
};

}  // namespace garrt::robot
