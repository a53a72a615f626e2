// Graspability-map candidates (targets × Fibonacci directions × rolls × standoffs) and their grading.

#include "garrt/grasp/graspmap.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/stats/random.hpp"
#include "mesh_solid.hpp"

namespace garrt::grasp {

namespace {

constexpr double kDeg = kPi / 180.0;

struct Target {
  Eigen::Vector3d point;
  Eigen::Vector3d cone_axis;  // zero: no cone
  double cone_cos = -1.0;
  Eigen::Vector3d closing;    // roll 0 closes along this projected onto the plane ⊥ a; zero: along z × a
  bool elevation_band = true; // the elevation range applies
  int approaches = 0;         // lattice size over the cone
};

// n directions of a Fibonacci lattice over the cap {z >= cos_min} (the sphere for cos_min = -1),
// equal-area: z uniform in [cos_min, 1].
std::vector<Eigen::Vector3d> fibonacci_cap(int n, double cos_min) {
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (1.0 - cos_min) * (i + 0.5) / n;
    const double rr = std::sqrt(std::max(0.0, 1.0 - z * z));
    out.emplace_back(rr * std::cos(golden * i), rr * std::sin(golden * i), z);
  }
  return out;
}

// A rotation taking +z to `axis`.
Eigen::Matrix3d axis_frame(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d z = axis.normalized();
  const Eigen::Vector3d x = z.unitOrthogonal();
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  return m;
}

void check_options(const GraspMapOptions& o) {
  constexpr const char* where = "garrt::grasp::graspmap_candidates";
  check_arg(o.body_heights >= 0 && o.handle_points >= 0 && o.rim_points >= 0, where,
            "body_heights, handle_points, rim_points: must be >= 0");
  check_arg(o.body_heights + o.handle_points + o.rim_points > 0, where, "targets: at least one target is needed");
  check_arg(o.approaches >= 1 && o.handle_approaches >= 1 && o.rim_approaches >= 1, where,
            "approaches, handle_approaches, rim_approaches: must be >= 1");
  check_arg(o.rolls >= 1, where, "rolls: must be >= 1, got ", o.rolls);
  check_arg(!o.standoffs.empty(), where, "standoffs: at least one is needed");
  for (double s : o.standoffs) check_arg(std::isfinite(s) && std::abs(s) <= 1.0, where, "standoffs: not finite or beyond 1 m: ", s);
  check_arg(std::isfinite(o.elevation_min_deg) && std::isfinite(o.elevation_max_deg) && o.elevation_min_deg >= -90.0 &&
                o.elevation_max_deg <= 90.0 && o.elevation_min_deg <= o.elevation_max_deg,
            where, "elevation: need -90 <= min <= max <= 90, got ", o.elevation_min_deg, ", ", o.elevation_max_deg);
  check_arg(o.handle_cone_deg > 0.0 && o.handle_cone_deg <= 180.0, where, "handle_cone_deg: must be in (0, 180]");
  check_arg(o.rim_cone_deg > 0.0 && o.rim_cone_deg <= 180.0, where, "rim_cone_deg: must be in (0, 180]");
  check_arg(o.roll_span_deg > 0.0 && o.roll_span_deg <= 180.0, where, "roll_span_deg: must be in (0, 180]");
}

// A uniformly distributed rotation (normalised 4-D Gaussian quaternion).
Eigen::Matrix3d random_rotation(stats::Engine& g) {
  geometry::Quaternion q;
  for (int k = 0; k < 4; ++k) q[k] = stats::standard_normal(g);
  return geometry::to_rotation_matrix(q / q.norm());
}

}  // namespace

std::vector<Eigen::Isometry3d> graspmap_candidates(const Mug& mug, const GraspMapOptions& o) {
  check_options(o);
  const MugDimensions& d = mug.dimensions();
  std::vector<Target> targets;
  for (int k = 0; k < o.body_heights; ++k) {
    const double f = o.body_heights == 1 ? 0.5 : 0.2 + 0.6 * k / (o.body_heights - 1);
    targets.push_back({Eigen::Vector3d(0.0, 0.0, f * d.height), Eigen::Vector3d::Zero(), -1.0, Eigen::Vector3d::Zero(), true, o.approaches});
  }
  for (int k = 0; k < o.handle_points; ++k) {
    const double phi_e = mug.handle_half_angle();
    const double phi = o.handle_points == 1 ? 0.0 : -0.8 * phi_e + 1.6 * phi_e * k / (o.handle_points - 1);
    targets.push_back({mug.handle_point(phi), -Eigen::Vector3d(std::cos(phi), 0.0, std::sin(phi)),
                       std::cos(o.handle_cone_deg * kDeg), Eigen::Vector3d::UnitY(), true, o.handle_approaches});
  }
  for (int k = 0; k < o.rim_points; ++k) {
    const double theta = 2.0 * kPi * (k + 0.5) / o.rim_points;
    const double r = d.outer_radius - 0.5 * d.wall;
    targets.push_back({Eigen::Vector3d(r * std::cos(theta), r * std::sin(theta), d.height), Eigen::Vector3d(0, 0, -1),
                       std::cos(o.rim_cone_deg * kDeg), Eigen::Vector3d(std::cos(theta), std::sin(theta), 0.0), false, o.rim_approaches});
  }

  const double sin_min = std::sin(o.elevation_min_deg * kDeg), sin_max = std::sin(o.elevation_max_deg * kDeg);
  const double roll_step = o.roll_span_deg >= 180.0 ? kPi / o.rolls : (o.rolls > 1 ? o.roll_span_deg * kDeg / (o.rolls - 1) : 0.0);
  const double roll_first = o.roll_span_deg >= 180.0 ? 0.0 : -0.5 * (o.rolls - 1) * roll_step;

  std::vector<Eigen::Isometry3d> out;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const Target& target = targets[t];
    stats::Engine g = stats::make_engine(o.seed, t);
    std::vector<Eigen::Vector3d> directions;
    if (target.cone_axis.squaredNorm() == 0.0) {
      // The whole sphere, randomly rotated, then the elevation band.
      const Eigen::Matrix3d rot = random_rotation(g);
      for (const Eigen::Vector3d& l : fibonacci_cap(o.approaches, -1.0)) {
        const Eigen::Vector3d a = (rot * l).normalized();
        if (-a.z() >= sin_min - 1e-12 && -a.z() <= sin_max + 1e-12) directions.push_back(a);
      }
    } else {
      // A lattice over the cone, turned by a random angle about its axis.
      const int n = target.approaches;
      const Eigen::Matrix3d frame = axis_frame(target.cone_axis) *
                                    Eigen::AngleAxisd(2.0 * kPi * stats::uniform01(g), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (const Eigen::Vector3d& l : fibonacci_cap(n, target.cone_cos)) {
        const Eigen::Vector3d a = (frame * l).normalized();
        if (!target.elevation_band || (-a.z() >= sin_min - 1e-12 && -a.z() <= sin_max + 1e-12)) directions.push_back(a);
      }
    }
    for (const Eigen::Vector3d& a : directions) {
      Eigen::Vector3d y0 = target.closing.squaredNorm() > 0.0 ? Eigen::Vector3d(target.closing - target.closing.dot(a) * a)
                                                              : Eigen::Vector3d(Eigen::Vector3d::UnitZ().cross(a));
      if (y0.norm() < 1e-9) y0 = a.unitOrthogonal();
      y0.normalize();
      const Eigen::Vector3d y1 = a.cross(y0);
      for (int k = 0; k < o.rolls; ++k) {
        const double roll = roll_first + roll_step * k;
        const Eigen::Vector3d y = std::cos(roll) * y0 + std::sin(roll) * y1;
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear().col(0) = y.cross(a);
        pose.linear().col(1) = y;
        pose.linear().col(2) = a;
        for (double s : o.standoffs) {
          pose.translation() = target.point - s * a;
          out.push_back(pose);
        }
      }
    }
  }
  return out;
}

namespace {

template <class Grade>
void parallel_for(std::size_t n, int threads, Grade&& grade_one) {
  check_arg(threads >= 1, "garrt::grasp::generate_graspmap", "threads: must be >= 1, got ", threads);
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(n, 1));
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) grade_one(i);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(workers);
  for (std::size_t w = 0; w < workers; ++w) {
    pool.emplace_back([&, w] {
      try {
        for (std::size_t i = w; i < n; i += workers) grade_one(i);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace

std::vector<GraspMapEntry> generate_graspmap(const GraspQuality& quality, const GraspMapOptions& options) {
  check_arg(options.threads >= 1, "garrt::grasp::generate_graspmap", "threads: must be >= 1, got ", options.threads);
  const std::vector<Eigen::Isometry3d> poses = graspmap_candidates(quality.mug(), options);
  std::vector<GraspMapEntry> entries(poses.size());
  parallel_for(poses.size(), options.threads, [&](std::size_t i) {
    entries[i].object_T_tcp = poses[i];
    entries[i].grade = quality.grade(poses[i]);
  });
  return entries;
}

namespace {

struct SurfaceSampler {
  const shape::TriangleMesh& mesh;
  std::vector<double> cdf;  // cumulative triangle areas
  explicit SurfaceSampler(const shape::TriangleMesh& m) : mesh(m) {
    double sum = 0.0;
    for (const auto& t : m.triangles) {
      sum += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
      cdf.push_back(sum);
    }
  }
  // The point of the surface at area fraction u and barycentric draws (b1, b2); its triangle.
  std::uint32_t triangle(double u) const {
    const auto it = std::upper_bound(cdf.begin(), cdf.end(), u * cdf.back());
    return static_cast<std::uint32_t>(std::min<std::size_t>(static_cast<std::size_t>(it - cdf.begin()), cdf.size() - 1));
  }
  Eigen::Vector3d point(std::uint32_t t, double b1, double b2) const {
    const double s = std::sqrt(b1);
    const auto& f = mesh.triangles[t];
    return (1.0 - s) * mesh.vertices[f[0]] + s * (1.0 - b2) * mesh.vertices[f[1]] + s * b2 * mesh.vertices[f[2]];
  }
};

// A unit vector within `half_angle` of `axis` (uniform on the cap) from two uniforms.
Eigen::Vector3d in_cone(const Eigen::Vector3d& axis, double half_angle, double u1, double u2) {
  const double z = 1.0 - u1 * (1.0 - std::cos(half_angle));
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = 2.0 * kPi * u2;
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  return (z * axis + rho * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized();
}

void check_mesh_options(const MeshGraspMapOptions& o) {
  constexpr const char* where = "garrt::grasp::mesh_graspmap_candidates";
  check_arg(o.surface_samples >= 1, where, "surface_samples: must be >= 1");
  check_arg(o.closing_directions >= 1, where, "closing_directions: must be >= 1");
  check_arg(o.rolls >= 1, where, "rolls: must be >= 1");
  check_arg(o.cone_fraction >= 0.0 && o.cone_fraction <= 1.0, where, "cone_fraction: must be in [0, 1]");
  check_arg(!o.standoffs.empty(), where, "standoffs: must not be empty");
  for (double s : o.standoffs) check_arg(std::isfinite(s) && std::abs(s) <= 1.0, where, "standoffs: must be finite, |s| <= 1 m");
  check_arg(std::isfinite(o.width_margin) && o.width_margin >= 0.0, where, "width_margin: must be >= 0");
  check_arg(std::isfinite(o.min_width) && o.min_width >= 0.0, where, "min_width: must be >= 0");
}

}  // namespace

std::vector<Eigen::Isometry3d> mesh_graspmap_candidates(const GraspQuality& quality, const MeshGraspMapOptions& o) {
  check_mesh_options(o);
  const MeshObject& object = quality.mesh_object();
  const internal::MeshSolid solid(object.mesh, object.triangle_part);
  const SurfaceSampler sampler(object.mesh);
  const double cone = std::atan(quality.options().friction);
  const double max_width = quality.opening() - o.width_margin;
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < o.surface_samples; ++i) {
    auto g = stats::make_engine(o.seed, static_cast<std::uint64_t>(i));
    const double u = stats::uniform01(g), b1 = stats::uniform01(g), b2 = stats::uniform01(g);
    const std::uint32_t tri = sampler.triangle(u);
    const Eigen::Vector3d p = sampler.point(tri, b1, b2), n = solid.normal(tri);
    for (int k = 0; k < o.closing_directions; ++k) {
      const double c1 = stats::uniform01(g), c2 = stats::uniform01(g), roll0 = stats::uniform01(g);
      const Eigen::Vector3d d = k == 0 ? Eigen::Vector3d(-n) : in_cone(-n, o.cone_fraction * cone, c1, c2);
      if (d.dot(-n) <= 0.0) continue;
      internal::MeshSolid::Hit hit;
      const double eps = 1e-7;
      if (!solid.first_hit(p + eps * d, d, max_width, hit)) continue;
      const double width = hit.t + eps;
      if (width < o.min_width) continue;
      if (std::acos(std::clamp(solid.normal(hit.triangle).dot(d), -1.0, 1.0)) > cone) continue;
      const Eigen::Vector3d mid = p + 0.5 * width * d;
      const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
      for (int j = 0; j < o.rolls; ++j) {
        const double theta = 2.0 * kPi * (roll0 + j) / o.rolls;
        const Eigen::Vector3d a = std::cos(theta) * e1 + std::sin(theta) * e2;
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear().col(0) = d.cross(a);
        pose.linear().col(1) = d;
        pose.linear().col(2) = a;
        for (double s : o.standoffs) {
          pose.translation() = mid - s * a;
          out.push_back(pose);
        }
      }
    }
  }
  return out;
}

std::vector<GraspMapEntry> generate_mesh_graspmap(const GraspQuality& quality, const MeshGraspMapOptions& options) {
  check_arg(options.threads >= 1, "garrt::grasp::generate_mesh_graspmap", "threads: must be >= 1, got ", options.threads);
  const std::vector<Eigen::Isometry3d> poses = mesh_graspmap_candidates(quality, options);
  std::vector<GraspMapEntry> entries(poses.size());
  parallel_for(poses.size(), options.threads, [&](std::size_t i) {
    entries[i].object_T_tcp = poses[i];
    entries[i].grade = quality.grade(poses[i]);
  });
  return entries;
}

std::string type_text(const GraspGrade& grade) {
  if (grade.quality <= 0.0) return "none";
  if (!grade.region.empty()) return grade.region;
  return std::string(to_string(grade.type));
}

std::vector<geometry::Pose> jittered_poses(const std::vector<geometry::Pose>& canonical, const JitterOptions& options) {
  constexpr const char* where = "garrt::grasp::jittered_poses";
  check_arg(options.per_pose >= 1, where, "per_pose: must be >= 1");
  check_arg(std::isfinite(options.position_sigma) && options.position_sigma >= 0.0, where,
            "position_sigma: must be finite and >= 0");
  check_arg(std::isfinite(options.angle_sigma_deg) && options.angle_sigma_deg >= 0.0, where,
            "angle_sigma_deg: must be finite and >= 0");
  std::vector<geometry::Pose> out;
  out.reserve(canonical.size() * options.per_pose);
  for (std::size_t k = 0; k < canonical.size(); ++k) {
    const Eigen::Matrix3d r0 = geometry::to_rotation_matrix(canonical[k].orientation);
    auto g = stats::make_engine(options.seed, k);
    out.push_back({canonical[k].position, geometry::canonical(canonical[k].orientation)});
    for (std::size_t i = 1; i < options.per_pose; ++i) {
      Eigen::Vector3d dp, dr;
      stats::standard_normals(g, dp, 3);
      stats::standard_normals(g, dr, 3);
      dr *= options.angle_sigma_deg * kDeg;
      const double angle = dr.norm();
      const Eigen::Matrix3d turn =
          angle > 0.0 ? Eigen::AngleAxisd(angle, dr / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
      out.push_back({canonical[k].position + options.position_sigma * dp,
                     geometry::canonical(geometry::from_rotation_matrix(r0 * turn))});
    }
  }
  return out;
}

io::PoseTable jittered_table(const io::PoseTable& canonical, const JitterOptions& options) {
  io::PoseTable table;
  table.poses = jittered_poses(canonical.poses, options);
  std::vector<std::size_t> keep;
  for (std::size_t c = 0; c < canonical.extra_names.size(); ++c) {
    if (canonical.extra_names[c] != "type") {
      keep.push_back(c);
      table.extra_names.push_back(canonical.extra_names[c]);
    }
  }
  table.extra_values.reserve(table.poses.size());
  for (std::size_t k = 0; k < canonical.size(); ++k) {
    std::vector<std::string> carried;
    for (std::size_t c : keep) carried.push_back(canonical.extra_values[k][c]);
    for (std::size_t i = 0; i < options.per_pose; ++i) table.extra_values.push_back(carried);
  }
  return table;
}

void set_grades(io::PoseTable& table, const std::vector<GraspGrade>& grades) {
  check_arg(grades.size() == table.size(), "garrt::grasp::set_grades", "one grade per row is needed");
  table.quality.clear();
  table.quality_column = true;
  std::size_t type_column = table.extra_names.size();
  if (const auto i = table.extra_index("type")) {
    type_column = *i;
  } else {
    table.extra_names.push_back("type");
  }
  table.extra_values.resize(table.size());
  for (std::size_t r = 0; r < table.size(); ++r) {
    table.quality.push_back(grades[r].quality);
    auto& row = table.extra_values[r];
    row.resize(table.extra_names.size());
    row[type_column] = type_text(grades[r]);
  }
  table.lines.clear();
}

std::vector<GraspGrade> grade_poses_cm(const GraspQuality& quality, const std::vector<geometry::Pose>& poses_cm,
                                       int threads) {
  std::vector<GraspGrade> grades(poses_cm.size());
  parallel_for(poses_cm.size(), threads, [&](std::size_t i) {
    geometry::Pose p = poses_cm[i];
    p.position *= 0.01;
    grades[i] = quality.grade(p.to_isometry());
  });
  return grades;
}

io::PoseTable to_pose_table(const std::vector<GraspMapEntry>& entries) {
  io::PoseTable table;
  table.extra_names = {"type"};
  table.quality_column = true;
  table.poses.reserve(entries.size());
  table.quality.reserve(entries.size());
  table.extra_values.reserve(entries.size());
  for (const GraspMapEntry& e : entries) {
    geometry::Pose p;
    p.position = 100.0 * e.object_T_tcp.translation();
    p.orientation = geometry::canonical(geometry::from_rotation_matrix(e.object_T_tcp.linear()));
    table.poses.push_back(p);
    table.quality.push_back(e.grade.quality);
    table.extra_values.push_back({type_text(e.grade)});
  }
  return table;
}

std::vector<GraspMapTypeSummary> summarise_graspmap(const std::vector<GraspGrade>& grades, double good_threshold,
                                                    int bins) {
  check_arg(bins >= 1, "garrt::grasp::summarise_graspmap", "bins: must be >= 1, got ", bins);
  std::vector<GraspMapTypeSummary> out;
  for (GraspType t : {GraspType::kNone, GraspType::kHandle, GraspType::kBody, GraspType::kRim}) {
    GraspMapTypeSummary s;
    s.type = t;
    s.histogram.assign(static_cast<std::size_t>(bins), 0);
    out.push_back(s);
  }
  for (const GraspGrade& g : grades) {
    const GraspType t = g.quality > 0.0 ? g.type : GraspType::kNone;
    GraspMapTypeSummary& s = out[static_cast<std::size_t>(t)];
    ++s.count;
    s.good += g.quality >= good_threshold;
    s.mean_quality += g.quality;
    const int bin = std::min(bins - 1, static_cast<int>(std::floor(g.quality * bins)));
    ++s.histogram[static_cast<std::size_t>(bin)];
  }
  for (auto& s : out) {
    if (s.count > 0) s.mean_quality /= static_cast<double>(s.count);
  }
  return out;
}

}  // namespace garrt::grasp
