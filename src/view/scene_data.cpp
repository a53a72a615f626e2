// garrt::view: the scene's bodies as JSON meshes, robot links in their own frames.

#include <algorithm>
#include <string>

#include "garrt/error.hpp"
#include "garrt/scene/render.hpp"
#include "garrt/view/view_data.hpp"
#include "json_util.hpp"

namespace garrt::view {

namespace {

// The SVG pictures' colours (src/scene/render.cpp), so that both pictures agree.
std::string colour_of(const scene::RenderItem& it) {
  if (!it.colour.empty()) return it.colour;
  switch (it.part) {
    case scene::RenderPart::kRobot: return "#2f6db5";
    case scene::RenderPart::kGripper: return "#4a4d52";
    case scene::RenderPart::kObstacle: return "#c8a165";
    case scene::RenderPart::kObject: return "#4fa89f";
  }
  return "#808080";
}

std::string part_name(scene::RenderPart p, bool root) {
  switch (p) {
    case scene::RenderPart::kRobot: return root ? "robot base" : "robot";
    case scene::RenderPart::kGripper: return "gripper";
    case scene::RenderPart::kObstacle: return "obstacle";
    case scene::RenderPart::kObject: return "object";
  }
  return "other";
}

/// The mesh with its vertices mapped by `frame_T_world`.
nlohmann::json mesh_json(const shape::TriangleMesh& mesh, const Eigen::Isometry3d& frame_T_world) {
  std::vector<double> positions;
  positions.reserve(3 * mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d p = frame_T_world * v;
    for (int i = 0; i < 3; ++i) positions.push_back(detail::rounded(p[i], detail::kLengthStep));
  }
  std::vector<std::uint32_t> indices;
  indices.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  return {{"positions", positions}, {"indices", indices}};
}

/// World poses of every robot link at q.
std::vector<Eigen::Isometry3d> world_link_poses(const scene::Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q) {
  std::vector<Eigen::Isometry3d> poses;
  scene.robot.forward_kinematics(q, poses);
  for (auto& p : poses) p = scene.world_T_base * p;
  return poses;
}

/// Indices of the links that have geometry, in RobotModel::links() order.
std::vector<int> drawn_links(const scene::Scene& scene) {
  std::vector<int> out;
  for (std::size_t l = 0; l < scene.robot.links().size(); ++l) {
    if (!scene.robot.links()[l].collision.empty()) out.push_back(static_cast<int>(l));
  }
  return out;
}

}  // namespace

std::vector<double> link_poses(const scene::Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const auto poses = world_link_poses(scene, q);
  std::vector<double> out;
  for (const int l : drawn_links(scene)) detail::append_pose7(out, poses[static_cast<std::size_t>(l)]);
  return out;
}

nlohmann::json scene_json(const scene::Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const std::vector<std::string>& highlight, int segments) {
  const auto items = scene::render_items(scene, q, highlight, segments);
  const auto poses = world_link_poses(scene, q);
  const auto links = drawn_links(scene);
  nlohmann::json bodies = nlohmann::json::array();
  for (const auto& it : items) {
    const int l = scene.robot.find_link(it.name);
    const auto k = std::find(links.begin(), links.end(), l);
    const bool is_link = it.part == scene::RenderPart::kRobot || it.part == scene::RenderPart::kGripper;
    nlohmann::json b = {{"name", it.name}, {"part", part_name(it.part, l == scene.robot.root_link())},
                        {"colour", colour_of(it)}, {"highlight", it.highlight}};
    if (is_link && k != links.end()) {
      b.update(mesh_json(it.mesh, poses[static_cast<std::size_t>(l)].inverse()));
      b["link"] = k - links.begin();
    } else {
      b.update(mesh_json(it.mesh, Eigen::Isometry3d::Identity()));
    }
    bodies.push_back(std::move(b));
  }
  return {{"name", scene.name}, {"source", scene.source.string()}, {"bodies", bodies},
          {"robot_pose", link_poses(scene, q)}};
}

nlohmann::json object_json(const grasp::ObjectModel& object, const std::string& source, int segments) {
  shape::TriangleMesh mesh;
  if (object.is_mug()) {
    grasp::MugDimensions d = object.mug().dimensions();
    d.body_segments = std::min(d.body_segments, std::max(segments, 8));
    d.handle_segments = std::min(d.handle_segments, std::max(segments / 2, 6));
    d.tube_segments = std::min(d.tube_segments, std::max(segments / 3, 6));
    for (const auto& s : grasp::Mug(d, object.name()).collision_shapes()) mesh.append(shape::tessellate(s.geometry, segments), s.pose);
  } else {
    mesh = object.mesh_object().mesh;
  }
  nlohmann::json body = {{"name", object.name()}, {"part", "object"}, {"colour", "#4fa89f"}, {"highlight", false}};
  body.update(mesh_json(mesh, Eigen::Isometry3d::Identity()));
  return {{"name", object.name()}, {"source", source}, {"bodies", nlohmann::json::array({body})},
          {"robot_pose", nlohmann::json::array()}};
}

Placement object_placement(const scene::Scene* scene, double metres_per_unit) {
  Placement p;
  p.metres_per_unit = metres_per_unit;
  if (scene && scene->object) p.world_T_frame = scene->object->world_T_object;
  return p;
}

}  // namespace garrt::view
