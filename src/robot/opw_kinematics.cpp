// OPW analytic inverse kinematics (Brandstötter, Angerer, Hofbaur 2014) and the extraction of its
// parameters from a URDF chain.

#include "garrt/robot/opw_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"

namespace garrt::robot {

namespace {

constexpr double kLimitTolerance = 1e-12;
constexpr int kMaxAlternatives = 8;  // per joint and branch

Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

/// Rz(a)·Ry(b), written out: the arm's O_R_c (a = θ1, b = θ2 + θ3) and the wrist's first two turns.
Eigen::Matrix3d rot_zy(double a, double b) {
  const double sa = std::sin(a), ca = std::cos(a), sb = std::sin(b), cb = std::cos(b);
  Eigen::Matrix3d r;
  r << ca * cb, -sa, ca * sb, sa * cb, ca, sa * sb, -sb, 0.0, cb;
  return r;
}

/// Closest points of the lines p + s·u and q + t·v (u, v unit, not parallel).
void closest_points(const Eigen::Vector3d& p, const Eigen::Vector3d& u, const Eigen::Vector3d& q,
                    const Eigen::Vector3d& v, Eigen::Vector3d& on_first, Eigen::Vector3d& on_second) {
  const Eigen::Vector3d w = p - q;
  const double b = u.dot(v), d = u.dot(w), e = v.dot(w);
  const double den = 1.0 - b * b;
  const double s = (b * e - d) / den, t = (e - b * d) / den;
  on_first = p + s * u;
  on_second = q + t * v;
}

double line_distance(const Eigen::Vector3d& point, const Eigen::Vector3d& p, const Eigen::Vector3d& u) {
  const Eigen::Vector3d w = point - p;
  return (w - w.dot(u) * u).norm();
}

/// A point spread over [0, 1)^6 for the n-th verification configuration (Weyl sequence).
double weyl(int n, int i) {
  static constexpr double kAlpha[6] = {0.41421356237309515, 0.7320508075688772, 0.2360679774997898,
                                       0.6457513110645907, 0.3166247903554,     0.6055512754639891};
  const double x = n * kAlpha[i];
  return x - std::floor(x);
}

struct Extraction {
  std::optional<OpwParameters> parameters;
  std::string why;
};

struct JointLimits {
  Joints6 lower, upper;
  std::array<bool, 6> wraps{};
};

JointLimits joint_limits(const RobotModel& model) {
  JointLimits l;
  for (std::size_t i = 0; i < 6; ++i) {
    const Joint& j = model.active_joint(i);
    l.lower[static_cast<Eigen::Index>(i)] = j.lower;
    l.upper[static_cast<Eigen::Index>(i)] = j.upper;
    l.wraps[i] = j.type == JointType::kContinuous;
  }
  return l;
}

/// Six revolute joints and a flange link on the chain after the last; "" or why not.
std::string check_joints(const RobotModel& model, const OpwExtractionOptions& opt, int& flange) {
  if (model.dof() != 6) return "the chain has " + std::to_string(model.dof()) + " active joints, not 6";
  for (std::size_t i = 0; i < 6; ++i) {
    if (!model.active_joint(i).is_revolute()) return "joint '" + model.active_joint(i).name + "' is not revolute";
  }
  flange = opt.flange_link.empty() ? -1 : model.link_index(opt.flange_link);
  const int after6 = model.active_joint(5).child_link;
  if (flange >= 0) {
    check_arg(model.is_ancestor(after6, flange) && model.is_ancestor(flange, model.tip_link()),
              "garrt::robot::OpwKinematics::from_model", "flange link '", opt.flange_link,
              "' must lie on the chain after joint '", model.active_joint(5).name, "' and before the tip '",
              model.tip_name(), "'");
  }
  return "";
}

/// A deviation for a refusal's message, to two digits ("2.7e-08").
std::string amount(double v) {
  std::ostringstream os;
  os << std::setprecision(2) << v;
  return os.str();
}

/// "" when unit axes i and j (1-based) are perpendicular within tol, else how far they are from it.
std::string perpendicular(const std::vector<Eigen::Vector3d>& k, int i, int j, double tol) {
  const double c = std::abs(k[static_cast<std::size_t>(i - 1)].dot(k[static_cast<std::size_t>(j - 1)]));
  if (c <= tol) return "";
  return "axis " + std::to_string(i) + " is " + amount(std::asin(std::min(c, 1.0))) +
         " rad from perpendicular to axis " + std::to_string(j);
}

/// The joint axes at the zero configuration and the OPW base frame (x, y, z at origin).
struct Axes {
  bool ideal = false;  // idealised: the frame and axis 4 made exact where the model is only nearly OPW
  std::vector<Eigen::Vector3d> pt, k;  // a point on each axis and its direction
  Eigen::Vector3d origin, x, y, z, wrist;
  Eigen::Vector2d xz(const Eigen::Vector3d& v) const { return {(v - origin).dot(x), (v - origin).dot(z)}; }
};

/// The axes of an ortho-parallel arm with a spherical wrist, or why they are not; "" when they are.
/// With a.ideal, y is axis 2 made perpendicular to axis 1, so that the base frame is orthonormal.
std::string opw_axes(const RobotModel& model, double tol, Axes& a) {
  std::vector<Eigen::Isometry3d> frames;
  model.joint_frames(Eigen::VectorXd::Zero(6), frames, a.k);
  a.pt.resize(6);
  for (std::size_t i = 0; i < 6; ++i) a.pt[i] = frames[i].translation();
  const auto& k = a.k;
  // Base frame O: z along axis 1, origin the foot of the model origin on axis 1.
  a.z = k[0];
  a.origin = a.pt[0] + (-a.pt[0]).dot(a.z) * a.z;
  std::string why = perpendicular(k, 2, 1, tol);
  if (!why.empty()) return why;
  const double s23 = k[1].cross(k[2]).norm();
  if (s23 > tol) return "axes 2 and 3 are " + amount(std::asin(std::min(s23, 1.0))) + " rad from parallel";
  a.y = a.ideal ? (k[1] - k[1].dot(a.z) * a.z).normalized() : k[1];
  a.x = a.y.cross(a.z);
  // Wrist centre: intersection of axes 4, 5 and 6.
  if (k[3].cross(k[4]).norm() < 1e-6) return "axes 4 and 5 are parallel";
  Eigen::Vector3d c45, c54;
  closest_points(a.pt[3], k[3], a.pt[4], k[4], c45, c54);
  const double gap45 = (c45 - c54).norm();
  if (gap45 > tol) return "axes 4 and 5 do not intersect (no spherical wrist): they pass " + amount(gap45) + " m apart";
  a.wrist = 0.5 * (c45 + c54);
  const double miss6 = line_distance(a.wrist, a.pt[5], k[5]);
  if (miss6 > tol) return "axis 6 does not pass through the wrist centre (" + amount(miss6) + " m from it)";
  for (const auto& ij : {std::pair{4, 3}, std::pair{5, 4}, std::pair{6, 5}}) {
    why = perpendicular(k, ij.first, ij.second, tol);
    if (!why.empty()) return why;
  }
  // a1 ≥ 0 by the choice of y's sign; with a1 = 0, put the wrist centre at x ≥ 0.
  const Eigen::Vector2d j2 = a.xz(a.pt[1]);
  if (j2.x() < -tol || (std::abs(j2.x()) <= tol && a.xz(a.wrist).x() < 0.0)) {
    a.y = -a.y;
    a.x = -a.x;
  }
  return "";
}

/// The arm's lengths a1, a2, b, c1, c2, c3 and joints 1–3's offsets and 1–4's signs; sets phi, the
/// angle of axis 4 in the arm plane. "" or why not.
std::string arm_parameters(const Axes& a, double tol, OpwParameters& p, double& phi) {
  const auto& k = a.k;
  const Eigen::Vector2d j2 = a.xz(a.pt[1]);
  p.a1 = j2.x();
  p.c1 = j2.y();
  p.b = (a.wrist - a.origin).dot(a.y);
  const Eigen::Vector2d v23 = a.xz(a.pt[2]) - j2;
  p.c2 = v23.norm();
  if (p.c2 <= tol) return "axes 2 and 3 coincide (c2 = 0)";
  const double o2 = std::atan2(v23.x(), v23.y());
  const Eigen::Vector2d v3c = a.xz(a.wrist) - a.xz(a.pt[2]);
  Eigen::Vector2d u4(k[3].dot(a.x), k[3].dot(a.z));
  if (a.ideal) u4.normalize();  // axis 4 put into the arm plane
  if (u4.dot(v3c) < 0.0) u4 = -u4;
  p.c3 = u4.dot(v3c);
  phi = std::atan2(u4.x(), u4.y());
  p.a2 = v3c.dot(Eigen::Vector2d(std::cos(phi), -std::sin(phi)));
  const Eigen::Vector3d u4w = u4.x() * a.x + u4.y() * a.z;
  p.signs[0] = k[0].dot(a.z) > 0 ? 1 : -1;
  p.signs[1] = k[1].dot(a.y) > 0 ? 1 : -1;
  p.signs[2] = k[2].dot(a.y) > 0 ? 1 : -1;
  p.signs[3] = k[3].dot(u4w) > 0 ? 1 : -1;
  p.offsets[0] = 0.0;
  p.offsets[1] = o2;
  p.offsets[2] = phi - o2;
  return "";
}

/// c4, joints 4–6's offsets and signs, and the base frame; "" or why not.
std::string wrist_parameters(const RobotModel& model, int flange, const Axes& a, double phi, double tol,
                             OpwParameters& p) {
  Eigen::Matrix3d base_R_opw;
  base_R_opw.col(0) = a.x;
  base_R_opw.col(1) = a.y;
  base_R_opw.col(2) = a.z;
  const Eigen::Matrix3d opw_R_c = rot_y(phi);
  const Eigen::Vector3d v5c = opw_R_c.transpose() * (base_R_opw.transpose() * a.k[4]);
  const double o4 = std::atan2(-v5c.x(), v5c.y());
  p.offsets[3] = o4;
  p.signs[4] = 1;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  const Eigen::Vector3d flange_point =
      flange >= 0 ? model.link_pose(zero, flange).translation() : model.link_pose(zero, model.tip_link()).translation();
  Eigen::Vector3d u6 = a.k[5];
  if ((flange_point - a.wrist).dot(u6) < 0.0) u6 = -u6;
  p.c4 = (flange_point - a.wrist).dot(u6);
  const double off6 = flange >= 0 ? line_distance(flange_point, a.wrist, u6) : 0.0;
  if (off6 > tol) return "the flange link's origin is " + amount(off6) + " m from axis 6";
  const Eigen::Vector3d w = (opw_R_c * rot_z(o4)).transpose() * (base_R_opw.transpose() * u6);
  if (std::abs(w.y()) > tol) {
    return "axis 6 is " + amount(std::asin(std::min(std::abs(w.y()), 1.0))) + " rad out of the plane normal to axis 5";
  }
  p.offsets[4] = std::atan2(w.x(), w.z());
  p.signs[5] = a.k[5].dot(u6) > 0 ? 1 : -1;
  p.offsets[5] = 0.0;
  p.base_T_opw.setIdentity();
  p.base_T_opw.linear() = base_R_opw;
  p.base_T_opw.translation() = a.origin;
  return "";
}

/// OPW forward kinematics must reproduce the model at spread configurations; "" or the difference.
std::string verify(const OpwKinematics& opw, const RobotModel& model, const JointLimits& l, double tol) {
  for (int n = 0; n <= 64; ++n) {
    Joints6 q = Joints6::Zero();
    if (n > 0) {
      for (int i = 0; i < 6; ++i) {
        const double lo = std::max(l.lower[i], -kPi), hi = std::min(l.upper[i], kPi);
        q[i] = lo + (hi - lo) * weyl(n, i);
      }
    }
    const Eigen::Isometry3d a = opw.forward(q), b = model.tip_pose(q);
    const double dp = (a.translation() - b.translation()).norm();
    const double dr = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
    if (dp > 10 * tol || dr > 10 * tol) {
      std::ostringstream os;
      os << "OPW forward kinematics differs from the model by " << dp << " m, " << dr << " rad";
      return os.str();
    }
  }
  return "";
}

/// The OPW parameters of the model within `tol`; with `ideal`, those of the ideal OPW arm nearest
/// to a model that is OPW only within `tol` (its base frame and axis 4 made exact).
Extraction extract(const RobotModel& model, const OpwExtractionOptions& opt, double tol, bool ideal) {
  Extraction out;
  int flange = -1;
  Axes axes;
  axes.ideal = ideal;
  OpwParameters p;
  double phi = 0.0;
  out.why = check_joints(model, opt, flange);
  if (out.why.empty()) out.why = opw_axes(model, tol, axes);
  if (out.why.empty()) out.why = arm_parameters(axes, tol, p, phi);
  if (out.why.empty()) out.why = wrist_parameters(model, flange, axes, phi, tol, p);
  if (out.why.empty() && std::hypot(p.a2, p.c3) <= tol) out.why = "the wrist centre lies on axis 3 (k = 0)";
  if (!out.why.empty()) return out;
  const JointLimits l = joint_limits(model);
  {  // e_T_tip from the zero configuration.
    const OpwKinematics probe(p, l.lower, l.upper, l.wraps);
    const Eigen::Isometry3d base_T_e = p.base_T_opw * probe.canonical_forward(probe.to_canonical(Joints6::Zero()));
    p.e_T_tip = base_T_e.inverse() * model.tip_pose(Eigen::VectorXd::Zero(6));
  }
  out.why = verify(OpwKinematics(p, l.lower, l.upper, l.wraps), model, l, tol);
  if (out.why.empty()) out.parameters = p;
  return out;
}

}  // namespace

OpwKinematics::OpwKinematics(const OpwParameters& parameters, const Joints6& lower, const Joints6& upper,
                             const std::array<bool, 6>& wraps)
    : p_(parameters), lower_(lower), upper_(upper), wraps_(wraps) {
  const char* where = "garrt::robot::OpwKinematics";
  for (double v : {p_.a1, p_.a2, p_.b, p_.c1, p_.c2, p_.c3, p_.c4}) check_arg(std::isfinite(v), where, "non-finite parameter");
  check_arg(p_.c2 > 0.0, where, "c2 must be > 0, got ", p_.c2);
  k_ = std::hypot(p_.a2, p_.c3);
  check_arg(k_ > 0.0, where, "sqrt(a2^2 + c3^2) must be > 0");
  psi3_ = std::atan2(p_.a2, p_.c3);
  for (int i = 0; i < 6; ++i) {
    check_arg(p_.signs[static_cast<std::size_t>(i)] == 1 || p_.signs[static_cast<std::size_t>(i)] == -1, where,
              "sign of joint ", i + 1, " must be +1 or -1");
    check_arg(std::isfinite(p_.offsets[static_cast<std::size_t>(i)]), where, "offset of joint ", i + 1, " not finite");
    check_arg(std::isfinite(lower_[i]) && std::isfinite(upper_[i]) && lower_[i] <= upper_[i], where, "joint ", i + 1,
              ": need finite lower <= upper");
  }
  check_arg(p_.base_T_opw.matrix().allFinite() && p_.e_T_tip.matrix().allFinite(), where, "non-finite frame");
  opw_T_base_ = p_.base_T_opw.inverse();
  tip_T_e_ = p_.e_T_tip.inverse();
}

std::optional<OpwKinematics> OpwKinematics::from_model(const RobotModel& model, const OpwExtractionOptions& options) {
  const Extraction e = extract(model, options, options.tolerance, false);
  if (!e.parameters) return std::nullopt;
  const JointLimits l = joint_limits(model);
  return OpwKinematics(*e.parameters, l.lower, l.upper, l.wraps);
}

std::string OpwKinematics::why_not_opw(const RobotModel& model, const OpwExtractionOptions& options) {
  return extract(model, options, options.tolerance, false).why;
}

std::optional<OpwKinematics> OpwKinematics::idealised_from_model(const RobotModel& model,
                                                                 const OpwExtractionOptions& options, std::string* why) {
  check_arg(std::isfinite(options.near_tolerance) && options.near_tolerance > 0.0,
            "garrt::robot::OpwKinematics::idealised_from_model", "near_tolerance must be finite and > 0, got ",
            options.near_tolerance);
  const Extraction e = extract(model, options, options.near_tolerance, true);
  if (why != nullptr) *why = e.why;
  if (!e.parameters) return std::nullopt;
  const JointLimits l = joint_limits(model);
  return OpwKinematics(*e.parameters, l.lower, l.upper, l.wraps);
}

Joints6 OpwKinematics::to_canonical(const Joints6& q) const {
  Joints6 t;
  for (int i = 0; i < 6; ++i) t[i] = p_.signs[static_cast<std::size_t>(i)] * q[i] + p_.offsets[static_cast<std::size_t>(i)];
  return t;
}

Eigen::Isometry3d OpwKinematics::canonical_forward(const Joints6& t) const {
  const double s1 = std::sin(t[0]), c1 = std::cos(t[0]);
  const double cx1 = p_.a1 + p_.c2 * std::sin(t[1]) + k_ * std::sin(t[1] + t[2] + psi3_);
  const double cz1 = p_.c1 + p_.c2 * std::cos(t[1]) + k_ * std::cos(t[1] + t[2] + psi3_);
  const Eigen::Vector3d wrist(cx1 * c1 - p_.b * s1, cx1 * s1 + p_.b * c1, cz1);
  const Eigen::Matrix3d r = rot_z(t[0]) * rot_y(t[1] + t[2]) * rot_z(t[3]) * rot_y(t[4]) * rot_z(t[5]);
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.linear() = r;
  e.translation() = wrist + p_.c4 * r.col(2);
  return e;
}

Eigen::Isometry3d OpwKinematics::forward(const Joints6& q) const {
  return p_.base_T_opw * canonical_forward(to_canonical(q)) * p_.e_T_tip;
}

namespace {

/// One branch's joint values: every representative q_i + 2πn of each joint within its limits
/// (ascending; at most kMaxAlternatives, a window around the one nearest 0 when there are more).
struct Alternatives {
  std::array<std::array<double, kMaxAlternatives>, 6> value;  // set by alternatives(), not zeroed
  std::array<int, 6> count, nearest;  // nearest: the index of the value nearest 0

  std::size_t combinations() const {
    std::size_t n = 1;
    for (const int c : count) n *= static_cast<std::size_t>(c);
    return n;
  }
};

/// The representatives q + 2πn of a joint's angle q (in [−π, π]) within [lo, hi]: n from `first`,
/// `count` of them, the one nearest 0 at index `nearest`; false if none.
bool representatives(double q, double lo, double hi, double& first, int& count, int& nearest) {
  const double n_min = std::ceil((lo - kLimitTolerance - q) / kTwoPi);
  const double n_max = std::floor((hi + kLimitTolerance - q) / kTwoPi);
  if (n_max < n_min) return false;
  const double n_zero = std::clamp(std::round(-q / kTwoPi), n_min, n_max);
  first = std::clamp(n_zero - kMaxAlternatives / 2, n_min, std::max(n_min, n_max - kMaxAlternatives + 1));
  count = static_cast<int>(std::min(n_max - first + 1.0, static_cast<double>(kMaxAlternatives)));
  nearest = static_cast<int>(n_zero - first);
  return true;
}

/// A branch's canonical angles θ as joint values: q_i = sign_i·(θ_i − offset_i) and its
/// representatives within the limits (continuous joints: q_i alone); false if a joint has none.
bool alternatives(const OpwParameters& p, const Joints6& lower, const Joints6& upper, const std::array<bool, 6>& wraps,
                  const Joints6& theta, Alternatives& a) {
  for (std::size_t i = 0; i < 6; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const double q = std::remainder(p.signs[i] * (theta[e] - p.offsets[i]), kTwoPi);
    a.value[i][0] = q;
    a.count[i] = 1;
    a.nearest[i] = 0;
    if (wraps[i]) continue;
    double first = 0.0;
    if (!representatives(q, lower[e], upper[e], first, a.count[i], a.nearest[i])) return false;
    for (int k = 0; k < a.count[i]; ++k) {
      a.value[i][static_cast<std::size_t>(k)] = std::clamp(q + (first + k) * kTwoPi, lower[e], upper[e]);
    }
  }
  return true;
}

/// Pushes the branch's combinations (joint 6 varying fastest), skipping the all-nearest one when
/// `skip_nearest`; stops when `out` is full (marking it truncated).
void push_combinations(const Alternatives& a, bool skip_nearest, IkSolutions& out) {
  std::array<int, 6> idx{};
  for (;;) {
    if (!(skip_nearest && idx == a.nearest)) {
      Joints6 q;
      for (std::size_t i = 0; i < 6; ++i) q[static_cast<Eigen::Index>(i)] = a.value[i][static_cast<std::size_t>(idx[i])];
      const bool full = out.size() == IkSolutions::kCapacity;
      out.push_back(q);
      if (full) return;
    }
    int i = 5;
    while (i >= 0 && ++idx[static_cast<std::size_t>(i)] == a.count[static_cast<std::size_t>(i)]) idx[static_cast<std::size_t>(i--)] = 0;
    if (i < 0) return;
  }
}

/// θ6 of c_R_e = Rz(θ4)·Ry(θ5)·Rz(θ6) for given θ4 and θ5 (their cosines and sines): the angle of
/// the upper 2 × 2 block of (Rz(θ4)·Ry(θ5))ᵀ·c_R_e. Its entries are of size 1, so θ6 absorbs an
/// error of θ4 instead of adding to it: near θ5 = 0 or π, θ4 comes from entries of size sin θ5 and
/// is only known to ~1e-16 / sin θ5 rad, but the rotation it composes to is still exact (an error of
/// θ4 moves axis 6 by sin θ5 times it).
double wrist_theta6(const Eigen::Matrix3d& m, double c4, double s4, double c5, double s5) {
  const Eigen::Vector3d x(c4 * c5, s4 * c5, -s5), y(-s4, c4, 0.0);  // columns 0, 1 of Rz(θ4)·Ry(θ5)
  return std::atan2(y.dot(m.col(0)) - x.dot(m.col(1)), x.dot(m.col(0)) + y.dot(m.col(1)));
}

/// Below this sin θ5 the wrist counts as singular and θ4 is chosen (q4 = 0) rather than read off
/// entries this small; the pose is then off by at most sin θ5 ≤ 1e-12 rad.
constexpr double kSingularWrist = 1e-12;

/// The wrist branches (θ4, θ5, θ6) of c_R_e = m, completing the arm angles in `th`, written to
/// `out`: two (θ4, θ5, θ6 and θ4 + π, −θ5, θ6 + π), or one at a singular wrist. @returns how many.
int wrist_branches(const Eigen::Matrix3d& m, double q4_zero, Joints6 th, Joints6* out) {
  const double sb = std::hypot(m(0, 2), m(1, 2));
  if (sb <= kSingularWrist) {
    // Only θ4 ± θ6 is determined: θ4 such that q4 = 0, θ5 from axis 6's component in its plane.
    th[3] = q4_zero;
    const double c4 = std::cos(th[3]), s4 = std::sin(th[3]);
    const double along = m(0, 2) * c4 + m(1, 2) * s4, h = std::hypot(along, m(2, 2));
    th[4] = std::atan2(along, m(2, 2));
    th[5] = wrist_theta6(m, c4, s4, m(2, 2) / h, along / h);
    out[0] = th;
    return 1;
  }
  // The cosines and sines of θ4 and θ5 are these ratios: no trigonometry needed for θ6.
  const double h = std::hypot(sb, m(2, 2));
  th[3] = std::atan2(m(1, 2), m(0, 2));
  th[4] = std::atan2(sb, m(2, 2));
  th[5] = wrist_theta6(m, m(0, 2) / sb, m(1, 2) / sb, m(2, 2) / h, sb / h);
  out[0] = th;
  th[3] += kPi;
  th[4] = -th[4];
  th[5] += kPi;
  out[1] = th;
  return 2;
}

}  // namespace

void OpwKinematics::emit(const std::array<Joints6, kMaxBranches>& branches, int n, IkSolutions& out) const {
  std::array<Alternatives, kMaxBranches> alt;
  std::array<bool, kMaxBranches> within{};
  std::size_t total = 0;
  for (int b = 0; b < n; ++b) {
    const auto bi = static_cast<std::size_t>(b);
    within[bi] = alternatives(p_, lower_, upper_, wraps_, branches[bi], alt[bi]);
    if (within[bi]) total += alt[bi].combinations();
  }
  // All fit: branch by branch, each with its periodic copies. Too many: one solution of every
  // branch first (each joint at its value nearest 0), then the copies until the list is full.
  const bool all_fit = total <= IkSolutions::kCapacity;
  for (int b = 0; b < n && !all_fit; ++b) {
    const auto bi = static_cast<std::size_t>(b);
    if (!within[bi]) continue;
    Joints6 q;
    for (std::size_t i = 0; i < 6; ++i) q[static_cast<Eigen::Index>(i)] = alt[bi].value[i][static_cast<std::size_t>(alt[bi].nearest[i])];
    out.push_back(q);
  }
  for (int b = 0; b < n; ++b) {
    if (within[static_cast<std::size_t>(b)]) push_combinations(alt[static_cast<std::size_t>(b)], !all_fit, out);
  }
}

std::size_t OpwKinematics::solve(const Eigen::Isometry3d& base_T_tip, IkSolutions& out) const {
  out.clear();
  if (!base_T_tip.matrix().allFinite()) return 0;
  const Eigen::Isometry3d t = opw_T_base_ * base_T_tip * tip_T_e_;
  const Eigen::Matrix3d& r = t.linear();
  const Eigen::Vector3d c = t.translation() - p_.c4 * r.col(2);

  double d2 = c.x() * c.x() + c.y() * c.y() - p_.b * p_.b;
  if (d2 < 0.0) {
    if (d2 < -1e-18) return 0;
    d2 = 0.0;
  }
  const double d = std::sqrt(d2);
  const double phi0 = std::atan2(c.y(), c.x());
  const double v = c.z() - p_.c1;
  const double c2 = p_.c2, k = k_;
  std::array<Joints6, kMaxBranches> branches;
  int n = 0;
  for (int side = 0; side < 2; ++side) {
    if (side == 1 && d == 0.0 && p_.b == 0.0) break;  // wrist centre on axis 1: both sides coincide
    const double cx1 = side == 0 ? d : -d;
    const double theta1 = phi0 - std::atan2(p_.b, cx1);
    // Arm plane: from axis 2 to the wrist centre (law of cosines, Brandstötter et al. eqs. 6–9).
    const double h = cx1 - p_.a1;
    const double s2 = h * h + v * v;
    double cg = (s2 - c2 * c2 - k * k) / (2.0 * c2 * k);
    if (cg > 1.0 + 1e-12 || cg < -1.0 - 1e-12) continue;
    cg = std::clamp(cg, -1.0, 1.0);
    const double s = std::sqrt(s2);
    if (s == 0.0) continue;
    const double gamma = std::acos(cg);
    const double alpha = std::atan2(h, v);
    const double cb = std::clamp((s2 + c2 * c2 - k * k) / (2.0 * s * c2), -1.0, 1.0);
    const double beta = std::acos(cb);
    for (int elbow = 0; elbow < 2; ++elbow) {
      if (elbow == 1 && (gamma == 0.0 || gamma == kPi)) break;  // stretched or folded: one solution
      const double e = elbow == 0 ? 1.0 : -1.0;
      const double theta3 = e * gamma - psi3_;
      const double theta2 = alpha - e * beta;
      // Wrist: ZYZ angles of c_R_e = (O_R_c)ᵀ·O_R_e with O_R_c = Rz(θ1)·Ry(θ2 + θ3).
      const Eigen::Matrix3d m = rot_zy(theta1, theta2 + theta3).transpose() * r;
      Joints6 th;
      th[0] = theta1;
      th[1] = theta2;
      th[2] = theta3;
      n += wrist_branches(m, p_.offsets[3], th, &branches[static_cast<std::size_t>(n)]);
    }
  }
  emit(branches, n, out);
  return out.size();
}

}  // namespace garrt::robot
