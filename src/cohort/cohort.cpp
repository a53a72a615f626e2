#include "cohort/cohort.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <utility>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/motion/kinematics.hpp"
#include "garrt/motion/segmentation.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::motion {

namespace {

constexpr std::array<const char*, 4> kTargetNames = {"NC", "FC", "FL", "FR"};
/// Affected sides of the 15 patients of the thesis's Table 13 (the first 15 are used in order,
/// then the pattern repeats).
constexpr std::array<char, 15> kAffectedSides = {'R', 'L', 'R', 'L', 'R', 'L', 'L', 'R',
                                                        'L', 'L', 'R', 'R', 'R', 'R', 'R'};

/// Minimum-jerk position profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, clamped to [0, 1].
double min_jerk(double tau) {
  if (tau <= 0.0) return 0.0;
  if (tau >= 1.0) return 1.0;
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}
/// Smooth bump 64 τ³(1 − τ)³ on [0, 1] (peak 1 at τ = 1/2), zero outside.
double bump(double tau) {
  if (tau <= 0.0 || tau >= 1.0) return 0.0;
  const double u = tau * (1.0 - tau);
  return 64.0 * u * u * u;
}

template <class URBG>
double normal(URBG& g, double mean, double sd) {
  return mean + sd * stats::standard_normal(g);
}

/// Rz(ψ)·Ry(θ)·Rx(φ) as a quaternion (degrees): sensor x along the forearm, z out of its back.
geometry::Quaternion forearm_orientation(double psi, double theta, double phi) {
  return geometry::from_rpy(phi * kRadPerDeg, theta * kRadPerDeg, psi * kRadPerDeg);
}

/// Mirror image through the sagittal plane x = 0 of a sensor frame (right arm → left arm):
/// the forearm axis and the dorsal normal are reflected, y completes a right-handed frame.
geometry::Quaternion mirror_orientation(const geometry::Quaternion& q) {
  const Eigen::Matrix3d r = geometry::to_rotation_matrix(q);
  const Eigen::Vector3d x(-r(0, 0), r(1, 0), r(2, 0));
  const Eigen::Vector3d z(-r(0, 2), r(1, 2), r(2, 2));
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  return geometry::from_rotation_matrix(m);
}

/// Small rotation with independent normal components (radians) of standard deviation sd.
template <class URBG>
geometry::Quaternion random_small_rotation(URBG& g, double sd_rad) {
  const Eigen::Vector3d v(sd_rad * stats::standard_normal(g), sd_rad * stats::standard_normal(g),
                          sd_rad * stats::standard_normal(g));
  const double a = v.norm();
  if (a == 0.0) return geometry::identity_quaternion();
  return geometry::from_axis_angle(v / a, a);
}

/// The grasp configuration of a cluster before noise, target-centred: forearm Euler angles and the
/// grasp point relative to the target; the sensor sits 14 cm behind the grasp point along the
/// forearm and 3 cm out of its back.
struct GraspConfig {
  double psi = 0.0, theta = 0.0, phi = 0.0;
  Eigen::Vector3d grasp_point = Eigen::Vector3d(0.0, 0.0, 2.0);
  bool left = false;  ///< mirror image (left arm)
};

GraspConfig cluster_config(const std::string& cluster) {
  GraspConfig c;
  if (cluster == "control_A") {
    c.psi = 105.0, c.theta = 30.0, c.phi = 75.0;
  } else if (cluster == "control_FR") {
    c.psi = 80.0, c.theta = 38.0, c.phi = 95.0;
    c.grasp_point += Eigen::Vector3d(-2.0, -1.5, 0.0);
  } else {  // patient_R / patient_L: a pronated, lower-forearm grasp, the wrist held higher
    c.psi = 125.0, c.theta = 20.0, c.phi = 10.0;
    c.grasp_point += Eigen::Vector3d(0.0, 0.0, 3.0);
    c.left = cluster == "patient_L";
  }
  return c;
}

/// Target-centred wrist pose of a configuration with angle offsets (degrees) and a grasp-point
/// offset (cm).
geometry::Pose wrist_pose(const GraspConfig& c, const Eigen::Vector3d& angle_offset,
                          const Eigen::Vector3d& point_offset) {
  constexpr double kSensorBehind = 14.0, kSensorAbove = 3.0;
  const geometry::Quaternion q =
      forearm_orientation(c.psi + angle_offset[0], c.theta + angle_offset[1], c.phi + angle_offset[2]);
  const Eigen::Matrix3d r = geometry::to_rotation_matrix(q);
  Eigen::Vector3d p = c.grasp_point + point_offset - kSensorBehind * r.col(0) + kSensorAbove * r.col(2);
  geometry::Quaternion out = q;
  if (c.left) {
    p.x() = -p.x();
    out = mirror_orientation(q);
  }
  return {p, geometry::canonical(out)};
}

/// Per-subject parameters.
struct SubjectModel {
  std::string id, group, side;
  bool patient = false;
  bool right_hand = true;
  double arm_scale = 1.0;             ///< target distances scale with the arm
  std::array<Eigen::Vector3d, 4> target_position;
  Eigen::Vector3d start_offset = Eigen::Vector3d::Zero();
  double slowness = 1.0;              ///< multiplies movement durations
  std::array<Eigen::Vector3d, 2> angle_effect;   ///< subject random effect per cluster (deg)
  std::array<Eigen::Vector3d, 2> point_effect;   ///< subject random effect per cluster (cm)
  double trunk_use = 1.0;             ///< multiplies trunk displacement
  std::vector<int> session;           ///< trial number (1-based) of each (target, repetition)
};

template <class URBG>
SubjectModel make_subject(int index, const CohortSpec& spec, URBG& g) {
  SubjectModel s;
  s.patient = index < spec.patients;
  const int number = s.patient ? index + 1 : index - spec.patients + 1;
  s.id = garrt::detail::concat(s.patient ? "P" : "C", number < 10 ? "0" : "", number);
  s.group = s.patient ? "patient" : "control";
  if (s.patient) {
    s.side = std::string(1, kAffectedSides[static_cast<std::size_t>(index) % kAffectedSides.size()]);
    s.right_hand = s.side == "R";
  }
  s.arm_scale = normal(g, 1.0, 0.05);
  const std::array<Eigen::Vector3d, 4> nominal = {Eigen::Vector3d(0, 22, 0), Eigen::Vector3d(0, 40, 0),
                                                 Eigen::Vector3d(-25, 36, 0), Eigen::Vector3d(25, 36, 0)};
  for (std::size_t t = 0; t < 4; ++t) {
    // Targets are placed relative to the subject's arm length (thesis §5.2.2), then calibrated.
    Eigen::Vector3d p = nominal[t];
    p.y() = (p.y() + 15.0) * s.arm_scale - 15.0;
    p.x() *= s.arm_scale;
    p += Eigen::Vector3d(normal(g, 0.0, 0.5), normal(g, 0.0, 0.5), 0.0);
    s.target_position[t] = p;
  }
  s.start_offset = Eigen::Vector3d(normal(g, 0.0, 1.5), normal(g, 0.0, 1.5), normal(g, 0.0, 1.5));
  s.slowness = s.patient ? stats::uniform(g, 1.4, 2.2) : normal(g, 1.0, 0.07);
  const double angle_sd = s.patient ? 6.0 : 2.0;
  const double point_sd = s.patient ? 1.5 : 0.5;
  for (std::size_t c = 0; c < 2; ++c) {
    s.angle_effect[c] = Eigen::Vector3d(normal(g, 0.0, angle_sd), normal(g, 0.0, angle_sd), normal(g, 0.0, angle_sd));
    s.point_effect[c] = Eigen::Vector3d(normal(g, 0.0, point_sd), normal(g, 0.0, point_sd), normal(g, 0.0, point_sd));
  }
  s.trunk_use = s.patient ? stats::uniform(g, 0.6, 1.5) : stats::uniform(g, 0.5, 1.5);
  // Two sets of 10 trials per target, each set in a fixed random order (thesis §5.2.3).
  const int reps = spec.session_repetitions;
  s.session.assign(static_cast<std::size_t>(4 * reps), 0);
  int number_base = 0;
  for (int set = 0; set < 2; ++set) {
    std::vector<int> slots;  // (target, repetition) codes of this set
    for (int t = 0; t < 4; ++t) {
      for (int r = set; r < reps; r += 2) slots.push_back(t * reps + r);
    }
    for (std::size_t i = slots.size(); i > 1; --i) {
      std::swap(slots[i - 1], slots[stats::uniform_index(g, i)]);
    }
    for (std::size_t i = 0; i < slots.size(); ++i) s.session[static_cast<std::size_t>(slots[i])] = number_base + static_cast<int>(i) + 1;
    number_base += static_cast<int>(slots.size());
  }
  return s;
}

/// One sub-movement of the transport: displacement, start time, duration.
struct SubMovement {
  Eigen::Vector3d displacement;
  double start = 0.0, duration = 1.0;
  double share = 1.0;  ///< planned fraction of the whole displacement
  /// Sub-movements that carry at least this share also turn the forearm; smaller ones are final
  /// translational adjustments made while the hand closes.
  static constexpr double kMajorShare = 0.15;
  bool major() const { return share >= kMajorShare; }
};

/// The noiseless motion of a trial, evaluated at any time.
struct TrialMotion {
  Eigen::Vector3d start_position;
  geometry::Quaternion start_orientation, final_orientation;
  std::vector<SubMovement> subs;
  double transport_start = 0.0, transport_end = 0.0;
  double major_end = 0.0;  ///< end of the last major sub-movement: the forearm stops turning
  Eigen::Vector3d path_bump = Eigen::Vector3d::Zero();  ///< curvature of the path
  // Hand (wrist joint) rotation, M1 relative to M2.
  geometry::Quaternion wrist_start, wrist_final;
  double hand_start = 0.0, hand_end = 0.0;
  double keep_turning_deg_s = 0.0;  ///< "no wait" defect: the hand keeps turning after closure
  // Trunk.
  Eigen::Vector3d trunk_start, trunk_displacement;
  double trunk_start_t = 0.0, trunk_duration = 1.0;
  bool right_hand = true;
  bool moves = true;

  double progress(double t) const {  // forearm-orientation progress, 0..1, over the major sub-movements
    double total = 0.0, done = 0.0;
    for (const SubMovement& s : subs) {
      if (!s.major()) continue;
      const double w = s.displacement.norm();
      total += w;
      done += w * min_jerk((t - s.start) / s.duration);
    }
    return total > 0.0 ? done / total : 0.0;
  }
  Eigen::Vector3d wrist_position(double t) const {
    Eigen::Vector3d p = start_position;
    if (!moves) return p;
    for (const SubMovement& s : subs) p += s.displacement * min_jerk((t - s.start) / s.duration);
    p += path_bump * bump((t - transport_start) / (transport_end - transport_start));
    return p;
  }
  geometry::Quaternion wrist_orientation(double t) const {
    if (!moves) return start_orientation;
    return geometry::slerp(start_orientation, final_orientation, progress(t));
  }
  geometry::Quaternion hand_orientation(double t) const {
    geometry::Quaternion joint = moves ? geometry::slerp(wrist_start, wrist_final, min_jerk((t - hand_start) / (hand_end - hand_start)))
                                       : wrist_start;
    if (keep_turning_deg_s > 0.0) {
      // The hand never settles: from halfway through the hand's rotation on, it also turns about
      // the forearm axis (sensor x) at a rate reached smoothly within 0.2 s.
      const double t0 = 0.5 * (hand_start + hand_end);
      const double ramp = 0.2;
      const double u = t - t0;
      const double angle = u <= 0.0 ? 0.0 : u < ramp ? u * u * u / (ramp * ramp) * (1.0 - 0.5 * u / ramp) : u - 0.5 * ramp;
      joint = geometry::multiply(joint, geometry::from_axis_angle(Eigen::Vector3d::UnitX(), keep_turning_deg_s * kRadPerDeg * angle));
    }
    return geometry::multiply(wrist_orientation(t), joint);
  }
  Eigen::Vector3d hand_position(double t) const {
    const Eigen::Matrix3d r2 = geometry::to_rotation_matrix(wrist_orientation(t));
    const Eigen::Matrix3d r1 = geometry::to_rotation_matrix(hand_orientation(t));
    return wrist_position(t) + 8.0 * r2.col(0) + 6.0 * r1.col(0) + 1.5 * r1.col(2);
  }
  Eigen::Vector3d trunk_position(double t) const {
    return trunk_start + trunk_displacement * (moves ? min_jerk((t - trunk_start_t) / trunk_duration) : 0.0);
  }
  geometry::Quaternion trunk_orientation(double t) const {
    // Forward flexion about the x axis, 1 rad per 25 cm of sternum travel.
    const double angle = (trunk_position(t) - trunk_start).y() / 25.0;
    return geometry::from_axis_angle(Eigen::Vector3d::UnitX(), angle);
  }
  Eigen::Vector3d shoulder_position(double t) const {  // M4, acromion
    const Eigen::Matrix3d r5 = geometry::to_rotation_matrix(trunk_orientation(t));
    return trunk_position(t) + r5 * Eigen::Vector3d(right_hand ? 17.0 : -17.0, 0.0, 10.0);
  }
  Eigen::Vector3d upper_arm_position(double t) const {  // M3, midway shoulder → elbow
    const Eigen::Matrix3d r2 = geometry::to_rotation_matrix(wrist_orientation(t));
    const Eigen::Vector3d elbow = wrist_position(t) - 20.0 * r2.col(0);
    return 0.5 * (shoulder_position(t) + elbow);
  }
  geometry::Quaternion upper_arm_orientation(double t) const {
    const Eigen::Matrix3d r2 = geometry::to_rotation_matrix(wrist_orientation(t));
    const Eigen::Vector3d elbow = wrist_position(t) - 20.0 * r2.col(0);
    const Eigen::Vector3d x = (elbow - shoulder_position(t)).normalized();
    Eigen::Vector3d z = (right_hand ? 1.0 : -1.0) * Eigen::Vector3d::UnitX();
    z = (z - z.dot(x) * x).normalized();
    Eigen::Matrix3d m;
    m.col(0) = x;
    m.col(1) = z.cross(x);
    m.col(2) = z;
    return geometry::from_rotation_matrix(m);
  }
};

/// Orientation of a forearm hanging beside the body: x (distal) down, back of the forearm outward.
geometry::Quaternion hanging_orientation(bool right_hand) {
  Eigen::Matrix3d m;
  const double s = right_hand ? 1.0 : -1.0;
  m.col(0) = Eigen::Vector3d(0.0, 0.0, -1.0);
  m.col(2) = Eigen::Vector3d(s, 0.0, 0.0);
  m.col(1) = m.col(2).cross(m.col(0));
  return geometry::from_rotation_matrix(m);
}

std::uint64_t trial_stream(int subject, int target, int repetition) {
  return 1000000ULL + static_cast<std::uint64_t>(subject) * 10000ULL + static_cast<std::uint64_t>(target) * 1000ULL +
         static_cast<std::uint64_t>(repetition);
}

struct Slot {
  int trial_number, target, repetition;
};

/// The labels and the cluster of a trial.
TrialTruth trial_labels(const SubjectModel& subj, const std::string& target, int trial_number) {
  TrialTruth truth;
  truth.subject = subj.id;
  truth.group = subj.group;
  truth.affected_side = subj.side;
  truth.target = target;
  truth.trial = std::to_string(trial_number);
  if (subj.patient) {
    truth.cluster = subj.right_hand ? "patient_R" : "patient_L";
  } else {
    truth.cluster = target == "FR" ? "control_FR" : "control_A";
  }
  return truth;
}

/// Defects (drawn first so that the rest of the stream does not depend on the flag).
void draw_defect(const CohortSpec& spec, stats::Engine& g, TrialTruth& truth) {
  const double defect_u = stats::uniform01(g);
  if (spec.defects) {
    if (defect_u < 0.012) {
      truth.defect = "dropout";
    } else if (defect_u < 0.020) {
      truth.defect = "no_wait";
    } else if (defect_u < 0.026) {
      truth.defect = "no_movement";
    } else if (defect_u < 0.031) {
      truth.defect = "time_glitch";
    }
  }
}

/// The final pose: truth.target_T_wrist (target-centred) and, returned, in the world.
geometry::Pose draw_final_pose(const SubjectModel& subj, const geometry::Pose& world_T_target, stats::Engine& g,
                               TrialTruth& truth) {
  const std::size_t ci = truth.cluster == "control_FR" ? 1 : 0;
  const GraspConfig config = cluster_config(truth.cluster);
  const double angle_sd = subj.patient ? 9.0 : 3.0;
  const Eigen::Vector3d point_sd = subj.patient ? Eigen::Vector3d(2.5, 2.5, 2.5) : Eigen::Vector3d(0.8, 0.8, 1.2);
  const Eigen::Vector3d angle_noise =
      subj.angle_effect[ci] + Eigen::Vector3d(normal(g, 0.0, angle_sd), normal(g, 0.0, angle_sd),
                                              normal(g, 0.0, angle_sd));
  const Eigen::Vector3d point_noise =
      subj.point_effect[ci] + Eigen::Vector3d(normal(g, 0.0, point_sd.x()), normal(g, 0.0, point_sd.y()),
                                              normal(g, 0.0, point_sd.z()));
  truth.target_T_wrist = wrist_pose(config, angle_noise, point_noise);
  return world_T_target * truth.target_T_wrist;
}

/// Start pose, rest time and the transport's sub-movements and path; returns the rest time.
double plan_transport(const SubjectModel& subj, const geometry::Pose& world_T_wrist, stats::Engine& g,
                      TrialTruth& truth, TrialMotion& m) {
  m.right_hand = subj.right_hand;
  const double side = subj.right_hand ? 1.0 : -1.0;
  m.start_position = Eigen::Vector3d(side * 24.0, -14.0, -22.0) + subj.start_offset +
                     Eigen::Vector3d(normal(g, 0.0, 0.7), normal(g, 0.0, 0.7), normal(g, 0.0, 0.7));
  m.start_orientation = geometry::multiply(hanging_orientation(subj.right_hand),
                                           random_small_rotation(g, (subj.patient ? 6.0 : 3.0) * kRadPerDeg));
  m.final_orientation = world_T_wrist.orientation;
  const double rest = stats::uniform(g, 0.35, 0.6);
  const Eigen::Vector3d delta = world_T_wrist.position - m.start_position;
  const double distance = delta.norm();
  double duration = subj.slowness * (0.55 + 0.007 * distance) * (1.0 + (subj.patient ? 0.15 : 0.06) * stats::standard_normal(g));
  duration = std::max(duration, 0.5);
  m.transport_start = rest;
  if (!subj.patient) {
    m.subs.push_back({delta, rest, duration, 1.0});
    if (stats::uniform01(g) < 0.08) {  // an occasional small correction
      const Eigen::Vector3d err(normal(g, 0.0, 1.2), normal(g, 0.0, 1.2), normal(g, 0.0, 0.8));
      m.subs[0].displacement += err;
      m.subs.push_back({-err, rest + 0.8 * duration, stats::uniform(g, 0.25, 0.35), 0.0});
    }
  } else {
    const double u = stats::uniform01(g);
    const int n_sub = u < 0.10 ? 1 : u < 0.45 ? 2 : u < 0.80 ? 3 : 4;
    double remaining = 1.0;
    Eigen::Vector3d carried_error = Eigen::Vector3d::Zero();
    double start = rest;
    double last_duration = duration * stats::uniform(g, 0.7, 0.85);
    for (int k = 0; k < n_sub; ++k) {
      const bool last = k + 1 == n_sub;
      const double fraction = last ? remaining : (k == 0 ? stats::uniform(g, 0.65, 0.85) : remaining * stats::uniform(g, 0.55, 0.8));
      const Eigen::Vector3d err = last ? Eigen::Vector3d::Zero()
                                       : Eigen::Vector3d(normal(g, 0.0, 3.0), normal(g, 0.0, 3.0),
                                                         normal(g, 0.0, 2.0));
      const double d = k == 0 ? last_duration : stats::uniform(g, 0.35, 0.6) * subj.slowness / 1.5;
      if (k > 0) start += stats::uniform(g, 0.55, 0.85) * last_duration;
      m.subs.push_back({fraction * delta - carried_error + err, start, d, fraction});
      carried_error = err;
      remaining -= fraction;
      last_duration = d;
    }
  }
  truth.submovements = static_cast<int>(m.subs.size());
  m.transport_end = 0.0;
  m.major_end = 0.0;
  for (const SubMovement& s : m.subs) {
    m.transport_end = std::max(m.transport_end, s.start + s.duration);
    if (s.major()) m.major_end = std::max(m.major_end, s.start + s.duration);
  }
  // The path rises over the table edge and bows outward.
  m.path_bump = Eigen::Vector3d(side * stats::uniform(g, 1.0, 4.0), stats::uniform(g, -1.0, 2.0), stats::uniform(g, 4.0, 9.0));
  // Wrist joint: slight flexion at rest → extension with radial deviation at the grasp.
  return rest;
}

/// The hand's rotation, the trunk and the recording's length; returns the number of frames.
std::size_t plan_hand_and_trunk(const SubjectModel& subj, const std::string& target, double rest, double fs,
                                stats::Engine& g, TrialTruth& truth, TrialMotion& m) {
  const double side = subj.right_hand ? 1.0 : -1.0;
  m.wrist_start = geometry::from_rpy(0.0, 12.0 * kRadPerDeg, 0.0);
  m.wrist_final = geometry::from_rpy(normal(g, 0.0, 3.0) * kRadPerDeg, (-25.0 + normal(g, 0.0, 4.0)) * kRadPerDeg,
                                     side * (10.0 + normal(g, 0.0, 3.0)) * kRadPerDeg);
  // The hand closes shortly after the forearm stops turning.
  m.hand_start = rest + 0.1 * (m.major_end - rest);
  m.hand_end = m.major_end + (subj.patient ? stats::uniform(g, 0.10, 0.35) : stats::uniform(g, 0.05, 0.15));
  if (truth.defect == "no_wait") m.keep_turning_deg_s = stats::uniform(g, 40.0, 80.0);
  // Trunk: forward (and toward the reaching side for patients), more for far targets.
  const bool far = target != "NC";
  const double forward = subj.patient ? (far ? normal(g, 7.0, 2.5) : normal(g, 3.5, 1.5))
                                      : (far ? normal(g, 1.5, 0.6) : normal(g, 0.5, 0.3));
  const double lateral = subj.patient ? side * std::abs(normal(g, 1.5, 0.8)) : 0.0;
  m.trunk_start = Eigen::Vector3d(0.0, -22.0, 28.0) + 0.5 * subj.start_offset;
  m.trunk_displacement = subj.trunk_use * Eigen::Vector3d(lateral, std::max(forward, 0.0), -0.2 * std::max(forward, 0.0));
  m.trunk_start_t = rest + 0.05 * (m.transport_end - rest);
  m.trunk_duration = 0.9 * (m.transport_end - rest);
  truth.trunk_displacement = m.trunk_displacement.norm();
  const double hold = stats::uniform(g, 0.5, 0.8);
  double total = std::max(m.hand_end, m.transport_end) + hold;
  if (truth.defect == "no_movement") {
    m.moves = false;
    total = stats::uniform(g, 1.8, 2.5);
  }
  const auto n_frames = static_cast<std::size_t>(std::ceil(total * fs));
  return n_frames;
}

/// Truth events: the analysis's definitions on the noiseless, unfiltered profiles.
void truth_events(const TrialMotion& m, const geometry::Pose& world_T_target, double fs, std::size_t n_frames,
                  TrialTruth& truth) {
  if (m.moves) {
    std::vector<Eigen::Vector3d> p(n_frames);
    std::vector<geometry::Quaternion> qh(n_frames);
    for (std::size_t k = 0; k < n_frames; ++k) {
      p[k] = m.wrist_position(static_cast<double>(k) / fs);
      qh[k] = m.hand_orientation(static_cast<double>(k) / fs);
    }
    const std::vector<double> speed = tangential_speed(p, fs);
    const MovementSegmentation seg = detect_movement(speed, fs);
    if (seg) {
      truth.onset_s = static_cast<double>(seg.events.onset) / fs;
      truth.offset_s = static_cast<double>(seg.events.offset) / fs;
      truth.peak_speed = seg.events.peak_speed;
      const ClosureDetection c = detect_closure(angular_speed(qh, fs), seg.events, fs);
      if (c) {
        truth.closure_s = static_cast<double>(c.index) / fs;
        // What the analysis reports: the M2 pose at closure (final adjustments may follow).
        const geometry::Pose at_closure{m.wrist_position(truth.closure_s), m.wrist_orientation(truth.closure_s)};
        truth.target_T_wrist = world_T_target.inverse() * at_closure;
        truth.target_T_wrist.orientation = geometry::canonical(truth.target_T_wrist.orientation);
      }
    }
  }
}

/// Sampling with tracker error, drop-outs and defects.
TrialRecording sample_trial(const CohortSpec& spec, const SubjectModel& subj, const TrialTruth& truth,
                            const std::string& target, const TrialMotion& m, double rest, std::size_t n_frames,
                            stats::Engine& g) {
  const double fs = spec.sampling_rate_hz;
  TrialRecording trial;
  trial.subject = subj.id;
  trial.group = subj.group;
  trial.affected_side = subj.side;
  trial.trial = truth.trial;
  trial.target = target;
  std::vector<bool> dropped(n_frames, false);
  for (std::size_t k = 1; k + 1 < n_frames; ++k) {
    if (stats::uniform01(g) < spec.dropped_frame_probability) {
      // Bursts of 1–4 frames, never adjacent: gaps stay within the analysis's 0.05 s.
      const std::size_t burst = 1 + static_cast<std::size_t>(stats::uniform_index(g, 4));
      for (std::size_t j = k; j < std::min(n_frames - 1, k + burst); ++j) dropped[j] = true;
      k += burst;
    }
  }
  std::string dropout_sensor;
  std::size_t dropout_begin = 0, dropout_end = 0;
  if (truth.defect == "dropout") {
    dropout_sensor = stats::uniform01(g) < 0.5 ? "M1" : "M2";
    dropout_begin = static_cast<std::size_t>((rest + stats::uniform(g, 0.1, 0.5)) * fs);
    dropout_end = std::min(n_frames - 1, dropout_begin + static_cast<std::size_t>(stats::uniform(g, 0.2, 0.6) * fs));
  }
  const std::size_t glitch = truth.defect == "time_glitch" ? static_cast<std::size_t>(stats::uniform(g, 0.2, 0.9) * static_cast<double>(n_frames)) : 0;
  const double static_p_sd = spec.static_position_error_cm / std::sqrt(3.0);
  const double static_q_sd = spec.static_orientation_error_deg / std::sqrt(3.0) * kRadPerDeg;
  for (const std::string& name : spec.sensors) {
    SensorTrack& track = trial.sensor_or_add(name);
    const Eigen::Vector3d bias_p(normal(g, 0.0, static_p_sd), normal(g, 0.0, static_p_sd),
                                 normal(g, 0.0, static_p_sd));
    const geometry::Quaternion bias_q = random_small_rotation(g, static_q_sd);
    for (std::size_t k = 0; k < n_frames; ++k) {
      const double t = static_cast<double>(k) / fs;
      Eigen::Vector3d p;
      geometry::Quaternion q;
      if (name == "M1") {
        p = m.hand_position(t), q = m.hand_orientation(t);
      } else if (name == "M2") {
        p = m.wrist_position(t), q = m.wrist_orientation(t);
      } else if (name == "M3") {
        p = m.upper_arm_position(t), q = m.upper_arm_orientation(t);
      } else if (name == "M4") {
        p = m.shoulder_position(t), q = m.trunk_orientation(t);
      } else {
        p = m.trunk_position(t), q = m.trunk_orientation(t);
      }
      p += bias_p + Eigen::Vector3d(normal(g, 0.0, spec.jitter_position_cm), normal(g, 0.0, spec.jitter_position_cm),
                                    normal(g, 0.0, spec.jitter_position_cm));
      q = geometry::multiply(geometry::multiply(bias_q, random_small_rotation(g, spec.jitter_orientation_deg * kRadPerDeg)), q);
      if (dropped[k]) continue;
      if (name == dropout_sensor && k >= dropout_begin && k < dropout_end) continue;
      double time = t;
      if (glitch != 0 && k == glitch) time = static_cast<double>(k - 1) / fs;  // repeated time stamp
      track.push_back(static_cast<std::int64_t>(k), time, p, geometry::canonical(q));
    }
  }
  return trial;
}

/// Generates one trial of subject `si` into trials_out and truth_out.
void generate_trial(const CohortSpec& spec, int si, const SubjectModel& subj, const Slot& slot,
                    std::vector<TrialRecording>& trials_out, std::vector<TrialTruth>& truth_out) {
  const double fs = spec.sampling_rate_hz;
  stats::Engine g = stats::make_engine(spec.seed, trial_stream(si, slot.target, slot.repetition));
  const std::string target = kTargetNames[static_cast<std::size_t>(slot.target)];
  TrialTruth truth = trial_labels(subj, target, slot.trial_number);
  draw_defect(spec, g, truth);
  const geometry::Pose world_T_target{subj.target_position[static_cast<std::size_t>(slot.target)],
                                      geometry::identity_quaternion()};
  const geometry::Pose world_T_wrist = draw_final_pose(subj, world_T_target, g, truth);
  TrialMotion m;
  const double rest = plan_transport(subj, world_T_wrist, g, truth, m);
  const std::size_t n_frames = plan_hand_and_trunk(subj, target, rest, fs, g, truth, m);
  truth_events(m, world_T_target, fs, n_frames, truth);
  trials_out.push_back(sample_trial(spec, subj, truth, target, m, rest, n_frames, g));
  truth_out.push_back(std::move(truth));
}

/// Generates the trials of subject `si` (model `subj`) in session order.
void generate_subject(const CohortSpec& spec, int si, const SubjectModel& subj,
                      std::vector<TrialRecording>& trials_out, std::vector<TrialTruth>& truth_out) {
  std::vector<Slot> slots;
  for (int t = 0; t < 4; ++t) {
    for (int r = 0; r < spec.repetitions_per_target; ++r) {
      slots.push_back({subj.session[static_cast<std::size_t>(t * spec.session_repetitions + r)], t, r});
    }
  }
  std::sort(slots.begin(), slots.end(), [](const Slot& a, const Slot& b) { return a.trial_number < b.trial_number; });
  for (const Slot& slot : slots) generate_trial(spec, si, subj, slot, trials_out, truth_out);
}

void check_spec(const CohortSpec& spec) {
  constexpr const char* kWhere = "garrt::motion::generate_cohort";
  check_arg(spec.patients >= 0 && spec.controls >= 0 && spec.patients + spec.controls > 0, kWhere,
            "need at least one subject");
  check_arg(spec.repetitions_per_target >= 1 && spec.repetitions_per_target <= spec.session_repetitions, kWhere,
            "repetitions_per_target must lie in [1, session_repetitions]");
  check_arg(spec.sampling_rate_hz > 0.0, kWhere, "sampling rate must be positive");
  check_arg(spec.dropped_frame_probability >= 0.0 && spec.dropped_frame_probability < 0.5, kWhere,
            "dropped_frame_probability must lie in [0, 0.5)");
  for (const std::string& s : spec.sensors) {
    check_arg(s == "M1" || s == "M2" || s == "M3" || s == "M4" || s == "M5", kWhere, "unknown sensor '", s, "'");
  }
}

std::vector<SubjectModel> make_subjects(const CohortSpec& spec) {
  std::vector<SubjectModel> subjects;
  for (int i = 0; i < spec.patients + spec.controls; ++i) {
    stats::Engine g = stats::make_engine(spec.seed, static_cast<std::uint64_t>(i));
    subjects.push_back(make_subject(i, spec, g));
  }
  return subjects;
}

/// One subject's generated trials, or what generating them threw.
struct SubjectOutput {
  std::vector<TrialRecording> trials;
  std::vector<TrialTruth> truth;
  std::exception_ptr error;
};

void generate_into(const CohortSpec& spec, const std::vector<SubjectModel>& subjects, int si, SubjectOutput& out) {
  try {
    generate_subject(spec, si, subjects[static_cast<std::size_t>(si)], out.trials, out.truth);
  } catch (...) {
    out.error = std::current_exception();
  }
}

/// Subjects [first, first + batch.size()) generated by one thread each (the calling thread when
/// there is one); every thread is joined before the first error in subject order is rethrown.
void generate_batch(const CohortSpec& spec, const std::vector<SubjectModel>& subjects, int first,
                    std::vector<SubjectOutput>& batch) {
  if (batch.size() == 1) {
    generate_into(spec, subjects, first, batch[0]);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(batch.size());
    std::size_t k = 0;
    try {  // a thread that cannot be started (the process's limit): its subjects on this thread
      for (; k < batch.size(); ++k)
        pool.emplace_back([&, k] { generate_into(spec, subjects, first + static_cast<int>(k), batch[k]); });
    } catch (const std::system_error&) {
      for (; k < batch.size(); ++k) generate_into(spec, subjects, first + static_cast<int>(k), batch[k]);
    }
    for (std::thread& t : pool) t.join();
  }
  for (const SubjectOutput& o : batch)
    if (o.error) std::rethrow_exception(o.error);
}

}  // namespace

SyntheticCohort cohort_frame(const CohortSpec& spec) {
  check_spec(spec);
  SyntheticCohort cohort;
  Recording& rec = cohort.recording;
  rec.source = "synthetic cohort";
  rec.header.sampling_rate_hz = spec.sampling_rate_hz;
  rec.header.units = LengthUnit::cm;
  rec.header.comments = {
      {"", "SYNTHETIC reach-to-grasp cohort generated by garrt::motion::generate_cohort (not real data)"},
      {"seed", std::to_string(spec.seed)},
      {"frame", "world: x right, y forward, z up, origin at the front edge of the table top"},
      {"sensors", "M1 index MCP, M2 distal forearm, M3 upper arm, M4 acromion, M5 sternum"}};
  cohort.targets.source = "synthetic targets";
  cohort.targets.units = LengthUnit::cm;
  // Shared rows (nominal positions) and the per-subject calibrations.
  const std::array<Eigen::Vector3d, 4> nominal = {Eigen::Vector3d(0, 22, 0), Eigen::Vector3d(0, 40, 0),
                                                 Eigen::Vector3d(-25, 36, 0), Eigen::Vector3d(25, 36, 0)};
  for (std::size_t t = 0; t < 4; ++t) {
    cohort.targets.entries.push_back({"", kTargetNames[t], {nominal[t], geometry::identity_quaternion()}, 0});
  }
  for (const SubjectModel& s : make_subjects(spec)) {
    for (std::size_t t = 0; t < 4; ++t) {
      cohort.targets.entries.push_back({s.id, kTargetNames[t], {s.target_position[t], geometry::identity_quaternion()}, 0});
    }
  }
  return cohort;
}

void generate_cohort_subjects(const CohortSpec& spec, const SubjectSink& sink) {
  check_spec(spec);
  // Subjects are independent (each trial has its own random stream): generate them in parallel,
  // a batch of one per thread at a time, and hand them over in subject order.
  const std::vector<SubjectModel> subjects = make_subjects(spec);
  const int n_subjects = static_cast<int>(subjects.size());
  const int workers = std::max(1, std::min(spec.threads, n_subjects));
  for (int first = 0; first < n_subjects; first += workers) {
    std::vector<SubjectOutput> batch(static_cast<std::size_t>(std::min(workers, n_subjects - first)));
    generate_batch(spec, subjects, first, batch);
    for (SubjectOutput& o : batch) sink(o.trials, o.truth);
  }
}

SyntheticCohort generate_cohort(const CohortSpec& spec) {
  SyntheticCohort cohort = cohort_frame(spec);
  generate_cohort_subjects(spec, [&](std::vector<TrialRecording>& trials, std::vector<TrialTruth>& truth) {
    for (TrialRecording& t : trials) cohort.recording.trials.push_back(std::move(t));
    for (TrialTruth& t : truth) cohort.truth.push_back(std::move(t));
  });
  return cohort;
}

RecordingWriteOptions cohort_write_options() {
  RecordingWriteOptions o;
  o.position_decimals = 2;
  o.orientation_decimals = 4;
  o.time_decimals = 4;
  return o;
}

void write_truth_header(std::ostream& os) {
  os << "# SYNTHETIC cohort truth (garrt::motion::generate_cohort): what the generator put in each trial.\n"
        "# onset_s, offset_s, closure_s: the analysis's definitions applied to the noiseless, unfiltered signals.\n"
        "# units: cm, s, cm/s; pose: noiseless M2 at closure (the generated grasp when closure_s is empty),\n"
        "# target-centred, quaternion [w, x, y, z]\n";
  io::write_csv_row(os, {"subject", "group", "affected_side", "target", "trial", "cluster", "defect", "submovements",
                         "onset_s", "offset_s", "closure_s", "peak_speed", "trunk_displacement", "x", "y", "z", "qw",
                         "qx", "qy", "qz"});
}

void write_truth_rows(std::ostream& os, const std::vector<TrialTruth>& truth) {
  auto num = [](double v, int decimals) {
    if (!std::isfinite(v)) return std::string();
    std::string s;
    append_number(s, v, decimals);
    return s;
  };
  for (const TrialTruth& t : truth) {
    std::vector<std::string> f = {t.subject, t.group, t.affected_side, t.target, t.trial, t.cluster, t.defect,
                                  std::to_string(t.submovements), num(t.onset_s, 5), num(t.offset_s, 5),
                                  num(t.closure_s, 5), num(t.peak_speed, 3), num(t.trunk_displacement, 3)};
    for (int k = 0; k < 3; ++k) f.push_back(num(t.target_T_wrist.position[k], 4));
    for (int k = 0; k < 4; ++k) f.push_back(num(t.target_T_wrist.orientation[k], 6));
    io::write_csv_row(os, f);
  }
}

void write_truth_csv(std::ostream& os, const std::vector<TrialTruth>& truth) {
  write_truth_header(os);
  write_truth_rows(os, truth);
}

void write_truth_csv(const std::filesystem::path& path, const std::vector<TrialTruth>& truth) {
  io::AtomicFile file(path);
  write_truth_csv(file.stream(), truth);
  file.commit();
}

}  // namespace garrt::motion
