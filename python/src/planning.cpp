// garrt::scene, garrt::robot and garrt::planning from Python: a scene, its robot's kinematics,
// collision queries, and the planning experiment.

#include <ompl/util/Console.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>

#include "common.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/utf8.hpp"
#include "garrt/planning/experiment.hpp"
#include "garrt/planning/planning_context.hpp"
#include "garrt/robot/inverse_kinematics.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/scene/scene.hpp"

namespace garrt::python {

namespace {

/// A loaded scene with the queries' state: a collision world and a planning context (built on
/// first use; neither is thread-safe, so queries take a lock).
struct PyScene {
  std::shared_ptr<const scene::Scene> scene;
  std::string text;  ///< the scene file's text as read (a pickle carries it with scene->source)
  std::unique_ptr<scene::CollisionWorld> world;
  std::unique_ptr<planning::PlanningContext> context;
  std::unique_ptr<robot::InverseKinematics> ik;
  std::mutex mutex;

  scene::CollisionWorld& collision_world() {
    if (!world) world = std::make_unique<scene::CollisionWorld>(*scene);
    return *world;
  }
  planning::PlanningContext& planning_context() {
    if (!context) context = std::make_unique<planning::PlanningContext>(*scene);
    return *context;
  }
  robot::InverseKinematics& kinematics() {
    if (!ik) ik = std::make_unique<robot::InverseKinematics>(scene->robot);
    return *ik;
  }
};

/// The joint values of a 1-D array of dof numbers (a (1, 6) array was pybind11's TypeError).
Eigen::VectorXd joints(const PyScene& s, const Doubles& a) {
  const std::size_t dof = s.scene->robot.dof();
  if (a.ndim() != 1) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    throw InvalidArgument(detail::concat("q: expected an array of shape (", dof, ",) (joint values in radians), got shape (",
                                         shape, a.ndim() == 1 ? ",)" : ")"));
  }
  if (static_cast<std::size_t>(a.shape(0)) != dof)
    throw InvalidArgument(detail::concat("q: expected ", dof, " joint values (radians), got ", a.shape(0)));
  Eigen::VectorXd q(a.shape(0));
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    q[i] = a.at(i);
    if (!std::isfinite(q[i])) throw InvalidArgument(detail::concat("q[", i, "]: not finite: ", q[i]));
  }
  return q;
}

/// A 4 × 4 homogeneous matrix or a 7-vector x, y, z, qw, qx, qy, qz (metres) as an isometry.
Eigen::Isometry3d isometry(const Doubles& a, const char* name) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (a.ndim() == 2 && a.shape(0) == 4 && a.shape(1) == 4) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        if (!std::isfinite(a.at(r, c)))  // a NaN translation was "not a rotation matrix"
          throw InvalidArgument(detail::concat(name, ": not finite: row ", r, ", column ", c, " is ", a.at(r, c)));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) t.matrix()(r, c) = a.at(r, c);
    const Eigen::Matrix3d rot = t.linear();
    // A reflection (determinant -1) is orthogonal too, and gave "solutions" 1.2-2 m off.
    if (!t.matrix().allFinite() || (rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        !(rot.determinant() > 0.0))
      throw InvalidArgument(std::string(name) + ": the 3 x 3 block is not a rotation matrix (orthonormal, determinant +1)");
    const bool homogeneous = a.at(3, 0) == 0.0 && a.at(3, 1) == 0.0 && a.at(3, 2) == 0.0 && a.at(3, 3) == 1.0;
    if (!homogeneous) throw InvalidArgument(std::string(name) + ": the last row of a 4 x 4 pose must be [0, 0, 0, 1]");
    return t;
  }
  if (a.ndim() == 1 && a.shape(0) == 7) {
    Doubles x(std::vector<py::ssize_t>{1, 7});
    for (int c = 0; c < 7; ++c) {
      if (!std::isfinite(a.at(c)))  // poses_from_arrays named a "row 0: column x" of an (n, 7) array
        throw InvalidArgument(detail::concat(name, ": not finite: element ", c, " is ", a.at(c)));
      x.mutable_at(0, c) = a.at(c);
    }
    return poses_from_arrays(x, py::none())[0].to_isometry();
  }
  throw InvalidArgument(std::string(name) + ": expected a 4 x 4 matrix or a 7-vector x, y, z, qw, qx, qy, qz");
}

Eigen::MatrixXd rows(const std::vector<Eigen::VectorXd>& qs, Eigen::Index dof) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(qs.size()), dof);
  for (std::size_t i = 0; i < qs.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = qs[i].transpose();
  return out;
}

planning::ExperimentOptions experiment_options(py::dict kwargs) {
  planning::ExperimentOptions o;
  Options in(std::move(kwargs), "Scene.plan");
  std::string planner;
  in.get("planner", planner);
  in.get("planners", o.planners);
  if (!planner.empty()) o.planners = {planner};
  in.get("runs", o.runs);
  in.get("seed", o.seed);
  in.get("max_iterations", o.max_iterations);
  in.get("time_limit", o.time_limit_s);
  in.get("p_sample", o.p_sample);
  in.get("range", o.range);
  in.get("padding", o.padding_m);
  in.get("motion_step", o.motion_step_m);
  in.get("resolution", o.resolution_deg);
  in.get("shortcut", o.shortcut);
  in.get("try_roll_180", o.try_roll_180);
  in.get("threads", o.threads);
  in.get("success_grade", o.success_grade);
  in.get("truncation", o.truncation_sigma);
  in.get("orientation_mass", o.orientation_mass);
  in.get("goal_min_map_grade", o.goal_min_map_grade);
  in.get("goal_max_map_distance", o.goal_max_map_distance);
  in.get("goal_min_measure_grade", o.goal_min_measure_grade);
  in.get("broad_phase", o.broad_phase);
  in.finish();
  return o;
}

/// A message of run_experiment()'s option checks with Scene.plan's names: "garrt::planning::
/// run_experiment: time_limit_s must be > 0, got 0" is "Scene.plan: time_limit must be > 0, got 0".
std::string plan_names(std::string message) {
  const std::string where = "garrt::planning::run_experiment: ";
  if (message.compare(0, where.size(), where) != 0) return message;
  static const std::vector<std::pair<std::string, std::string>> kFields = {
      {"time_limit_s", "time_limit"}, {"padding_m", "padding"}, {"motion_step_m", "motion_step"},
      {"resolution_deg", "resolution"}, {"truncation_sigma", "truncation"}};
  return python_names_in("Scene.plan: " + message.substr(where.size()), kFields, '_');
}

/// Runs the experiment; returns the results JSON (text) and, per planner, the runs' paths (radians).
py::tuple plan(PyScene& s, py::object mixture, const py::object& fit, const std::string& density_source,
               const std::string& graspmap, bool grade_with_measure, py::dict kwargs, py::object progress) {
  // As garrt-plan: goals screened by the map grade when there is a map, unless the caller says.
  const bool screening_given = kwargs.contains("goal_min_map_grade") && !kwargs["goal_min_map_grade"].is_none();
  const bool distance_given = kwargs.contains("goal_max_map_distance") && !kwargs["goal_max_map_distance"].is_none();
  planning::ExperimentOptions o = experiment_options(std::move(kwargs));
  std::vector<std::string> needing_file;
  for (const auto& name : o.planners)
    if (mixture.is_none() || !planning::planner_info(name).needs_density) needing_file.push_back(name);
  planning::InputPaths paths{"", graspmap, grade_with_measure};
  // A map file that cannot be read is an OSError, as a density file is (resolve_inputs() reports it
  // as bad input, garrt-plan's exit 2).
  if (!graspmap.empty() && std::filesystem::is_directory(graspmap)) throw IoError(graspmap + ": cannot open: Is a directory");
  if (!graspmap.empty() && !std::ifstream(graspmap)) throw IoError(graspmap + ": cannot be read");
  planning::ExperimentInputs in = planning::resolve_inputs(*s.scene, paths, needing_file);
  if (!screening_given) o.goal_min_map_grade = in.map ? planning::kDefaultGoalMinMapGrade : 0.0;
  if (!distance_given) o.goal_max_map_distance = planning::kDefaultGoalMaxMapDistance;
  if (!mixture.is_none()) {
    in.density = density::DensityDocument{mixture.cast<density::Mixture>(), python_to_json(fit, "record_", 1)};
    in.density_source = density_source;
    planning::check_density_for_scene(*in.density, *s.scene, density_source);
  }
  Watch watch;
  o.cancel = &watch.cancel;  // Ctrl-C ends the run in progress, not only the batch after it
  std::optional<planning::ExperimentResult> result;
  try {
    run_watched(watch, [&] {
      result = planning::run_experiment(*s.scene, in, o, [&](std::size_t done, std::size_t total) {
        watch.check();
        if (!progress.is_none()) watch.call(progress, [&] { return py::object(py::make_tuple(done, total)); });
      });
    });
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(plan_names(e.what()));
  }
  // File names are recorded as text, as garrt-plan records them: bytes that are not UTF-8 become U+FFFD.
  for (std::string* name : {&result->scene_source, &result->density_source, &result->map_source, &result->scene_name})
    *name = io::utf8_replaced(*name);
  py::list paths_out;
  for (const auto& pr : result->planners) {
    py::list runs;
    for (const auto& r : pr.runs) {
      Eigen::MatrixXd path(static_cast<Eigen::Index>(r.path.size()), 6);
      for (std::size_t i = 0; i < r.path.size(); ++i)
        for (int c = 0; c < 6; ++c) path(static_cast<Eigen::Index>(i), c) = r.path[i][c];
      runs.append(py::cast(path));
    }
    paths_out.append(runs);
  }
  return py::make_tuple(json_to_python(planning::results_to_json(*result)), paths_out);
}

void bind_robot(py::class_<PyScene>& c) {
  c.def_property_readonly("dof", [](const PyScene& s) { return s.scene->robot.dof(); })
      .def_property_readonly("joint_names", [](const PyScene& s) { return s.scene->robot.active_joint_names(); })
      .def_property_readonly("lower_limits", [](const PyScene& s) { return s.scene->robot.lower_limits(); })
      .def_property_readonly("upper_limits", [](const PyScene& s) { return s.scene->robot.upper_limits(); })
      .def_property_readonly("tip_link", [](const PyScene& s) { return s.scene->robot.tip_name(); })
      .def("fk", [](PyScene& s, const Doubles& q) -> Eigen::Matrix4d {
        return s.scene->robot.tip_pose(joints(s, q)).matrix();
      }, py::arg("q"))
      .def("ik", [](PyScene& s, const Doubles& pose) {
        const Eigen::Isometry3d t = isometry(pose, "pose");
        std::lock_guard<std::mutex> lock(s.mutex);
        return rows(s.kinematics().solve(t), static_cast<Eigen::Index>(s.scene->robot.dof()));
      }, py::arg("pose"))
      .def("ik_analytic", [](PyScene& s) {
        std::lock_guard<std::mutex> lock(s.mutex);
        return s.kinematics().analytic();
      })
      .def("ik_method", [](PyScene& s) {
        std::lock_guard<std::mutex> lock(s.mutex);
        return s.kinematics().method();
      });
}

}  // namespace

void bind_planning(py::module_& m) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  py::class_<PyScene> c(m, "Scene", "A scene (garrt::scene::Scene) with its robot, collision world and planner.");
  c.def_static("load", [](const std::string& path) {
     auto s = std::make_unique<PyScene>();
     s->text = io::read_text_file(path);  // load_scene() is this and parse_scene()
     s->scene = std::make_shared<const scene::Scene>(scene::parse_scene(s->text, path));
     return s;
   }, py::arg("path"))
      .def_static("parse", [](const py::bytes& text, const std::string& source) {
     auto s = std::make_unique<PyScene>();
     s->text = std::string(text);
     s->scene = std::make_shared<const scene::Scene>(scene::parse_scene(s->text, source));
     return s;
   }, py::arg("text"), py::arg("source"), "A scene from its YAML text; relative paths resolve against source's folder.")
      .def_property_readonly("text", [](const PyScene& s) { return py::bytes(s.text); })
      .def_property_readonly("source_bytes", [](const PyScene& s) { return py::bytes(s.scene->source.string()); })
      .def_property_readonly("name", [](const PyScene& s) { return decoded(s.scene->name); })
      .def_property_readonly("source", [](const PyScene& s) { return decoded(s.scene->source.string()); })
      .def_property_readonly("start", [](const PyScene& s) { return s.scene->start; })
      .def_property_readonly("has_object", [](const PyScene& s) { return s.scene->object.has_value(); })
      .def_property_readonly("object_name", [](const PyScene& s) { return decoded(s.scene->object ? s.scene->object->name : ""); })
      .def_property_readonly("density_path", [](const PyScene& s) {
        return decoded(s.scene->object ? s.scene->object->density_path.string() : std::string());
      })
      .def_property_readonly("world_T_base", [](const PyScene& s) -> Eigen::Matrix4d { return s.scene->world_T_base.matrix(); })
      .def("in_collision", [](PyScene& s, const Doubles& q) {
        const Eigen::VectorXd v = joints(s, q);
        std::lock_guard<std::mutex> lock(s.mutex);
        return s.collision_world().in_collision(v);
      }, py::arg("q"))
      .def("contacts", [](PyScene& s, const Doubles& q) {
        const Eigen::VectorXd v = joints(s, q);
        std::lock_guard<std::mutex> lock(s.mutex);
        std::vector<std::pair<std::string, std::string>> out;
        for (const auto& ct : s.collision_world().contacts(v)) out.emplace_back(ct.first, ct.second);
        return out;
      }, py::arg("q"))
      .def("grasp_ik", [](PyScene& s, const Doubles& pose) {
        const Eigen::Isometry3d t = isometry(pose, "pose");
        std::lock_guard<std::mutex> lock(s.mutex);
        robot::IkSolutions sol;
        s.planning_context().solve_ik(t, sol);
        std::vector<Eigen::VectorXd> qs;
        for (const auto& q : sol) qs.emplace_back(q);
        return rows(qs, 6);
      }, py::arg("pose"))
      .def("grasp_fk", [](PyScene& s, const Doubles& q) -> Eigen::Matrix4d {
        const Eigen::VectorXd v = joints(s, q);
        std::lock_guard<std::mutex> lock(s.mutex);
        const robot::Joints6 j = v.head<6>();
        return s.planning_context().object_T_tcp(j).matrix();
      }, py::arg("q"))
      .def("_plan", &plan, py::arg("mixture"), py::arg("fit"), py::arg("density_source"), py::arg("graspmap"),
           py::arg("grade_with_measure"), py::arg("options"), py::arg("progress"));
  bind_robot(c);
}

}  // namespace garrt::python
