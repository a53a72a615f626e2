// garrt::view data export: the scene's link meshes and poses, the density, map and poses, runs.

#include <gtest/gtest.h>

#include <string>

#include "garrt/error.hpp"
#include "garrt/scene/render.hpp"
#include "garrt/view/view_data.hpp"

namespace {

namespace gv = garrt::view;

const std::string kData = GARRT_DATA_DIR;

garrt::scene::Scene env(const std::string& name) { return garrt::scene::load_scene(kData + "/scenes/" + name + ".yaml"); }

Eigen::Isometry3d pose7(const nlohmann::json& a, std::size_t i) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << a[7 * i].get<double>(), a[7 * i + 1].get<double>(), a[7 * i + 2].get<double>();
  t.linear() = Eigen::Quaterniond(a[7 * i + 3].get<double>(), a[7 * i + 4].get<double>(), a[7 * i + 5].get<double>(),
                                  a[7 * i + 6].get<double>()).normalized().toRotationMatrix();
  return t;
}

TEST(SceneJson, LinkMeshesPosedAtQMatchTheWorldMeshes) {
  const auto scene = env("env1");
  Eigen::VectorXd q(6);
  q << 0.3, 0.2, -0.1, 0.4, -1.0, 0.5;
  const auto j = gv::scene_json(scene, q);
  const auto items = garrt::scene::render_items(scene, q, {}, 20);
  ASSERT_EQ(j["bodies"].size(), items.size());
  std::size_t links = 0;
  for (std::size_t b = 0; b < items.size(); ++b) {
    const auto& body = j["bodies"][b];
    EXPECT_EQ(body["name"], items[b].name);
    const Eigen::Isometry3d t = body.contains("link") ? pose7(j["robot_pose"], body["link"].get<std::size_t>())
                                                      : Eigen::Isometry3d::Identity();
    links += body.contains("link");
    ASSERT_EQ(body["positions"].size(), 3 * items[b].mesh.vertices.size());
    for (std::size_t v = 0; v < items[b].mesh.vertices.size(); v += 7) {
      const Eigen::Vector3d p(body["positions"][3 * v].get<double>(), body["positions"][3 * v + 1].get<double>(),
                              body["positions"][3 * v + 2].get<double>());
      EXPECT_LT((t * p - items[b].mesh.vertices[v]).norm(), 5e-4) << items[b].name << " vertex " << v;
    }
  }
  EXPECT_EQ(j["robot_pose"].size(), 7 * links);
  EXPECT_GE(links, 6u);
  EXPECT_EQ(j["bodies"].back()["part"], "object");
}

TEST(SceneJson, HighlightedBodiesAreMarked) {
  const auto scene = env("env4");
  const auto j = gv::scene_json(scene, scene.start, {"plank"});
  int marked = 0;
  for (const auto& b : j["bodies"]) marked += b["highlight"].get<bool>() ? (b["name"] == "plank" ? 1 : 100) : 0;
  EXPECT_EQ(marked, 1);
}

TEST(CheckDensity, TheMugsDensityFitsTheMugScene) {
  const auto doc = garrt::density::read_density(kData + "/objects/mug/density.json");
  EXPECT_NO_THROW(gv::check_density_for_object(doc, env("env1"), "density.json"));
}

void expect_parse_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no ParseError, expected one naming " << needle;
  } catch (const garrt::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(CheckDensity, ADensityOfAnotherObjectNamesTheField) {
  const auto scene = env("env1");
  const auto far = garrt::density::read_density(kData + "/synthetic/validation.json");
  expect_parse_error([&] { gv::check_density_for_object(far, scene, "validation.json"); },
                     "validation.json: components[0].position.mean:");
  auto other = garrt::density::read_density(kData + "/objects/mug/density.json");
  other.fit["object"] = "bowl";
  expect_parse_error([&] { gv::check_density_for_object(other, scene, "d.json"); }, "d.json: fit.object:");
  const garrt::density::Mixture& m = other.mixture;
  garrt::density::DensityDocument framed{garrt::density::Mixture(m.components(), m.orientation_model(), "cm", "target"), {}};
  expect_parse_error([&] { gv::check_density_for_object(framed, scene, "t.json"); }, "t.json: frame:");
}

TEST(DensityJson, SamplesAreReproducibleAndPlacedAtTheObject) {
  const auto scene = env("env4");
  const auto doc = garrt::density::read_density(kData + "/objects/mug/density.json");
  const auto place = gv::object_placement(&scene, 0.01);
  const auto a = gv::density_json(doc, "d", place, 200, 7);
  const auto b = gv::density_json(doc, "d", place, 200, 7);
  const auto c = gv::density_json(doc, "d", place, 200, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a["samples"]["positions"], c["samples"]["positions"]);
  ASSERT_EQ(a["samples"]["positions"].size(), 600u);
  ASSERT_EQ(a["samples"]["orientations"].size(), 800u);
  const Eigen::Vector3d mug = scene.object->world_T_object.translation();
  for (std::size_t i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(a["samples"]["positions"][3 * i].get<double>(), a["samples"]["positions"][3 * i + 1].get<double>(),
                            a["samples"]["positions"][3 * i + 2].get<double>());
    EXPECT_LT((p - mug).norm(), 0.4);
    EXPECT_LT(a["samples"]["component"][i].get<std::size_t>(), doc.mixture.size());
  }
}

TEST(DensityJson, AxesReproduceTheWorldCovariance) {
  const auto scene = env("env4");
  const auto doc = garrt::density::read_density(kData + "/objects/mug/density.json");
  const auto j = gv::density_json(doc, "d", gv::object_placement(&scene, 0.01), 0, 1);
  const Eigen::Matrix3d r = scene.object->world_T_object.rotation();
  for (std::size_t k = 0; k < doc.mixture.size(); ++k) {
    Eigen::Matrix3d a;
    for (int c = 0; c < 3; ++c)
      for (int row = 0; row < 3; ++row) a(row, c) = j["components"][k]["axes"][static_cast<std::size_t>(3 * c + row)].get<double>();
    const Eigen::Matrix3d want = r * doc.mixture.component(k).position().covariance() * r.transpose() * 1e-4;
    EXPECT_LT((a * a.transpose() - want).norm(), 1e-6 + 1e-3 * want.norm()) << "component " << k;
    EXPECT_GT(a.determinant(), 0.0);
  }
}

garrt::io::PoseTable table(const std::string& text) { return garrt::io::parse_pose_csv(text, "t.csv"); }

TEST(PosesJson, CategoriesNumbersAndMissingColumns) {
  const auto t = table("x,y,z,qw,qx,qy,qz,group,score\n0,0,0,1,0,0,0,b,1.5\n1,0,0,1,0,0,0,a,2\n2,0,0,1,0,0,0,b,3\n");
  const gv::Placement place;
  const auto g = gv::poses_json(t, "t.csv", "group", place);
  EXPECT_EQ(g["kind"], "category");
  EXPECT_EQ(g["labels"], nlohmann::json({"b", "a"}));
  EXPECT_EQ(g["values"], nlohmann::json({0, 1, 0}));
  const auto s = gv::poses_json(t, "t.csv", "score", place);
  EXPECT_EQ(s["kind"], "number");
  EXPECT_EQ(s["values"], nlohmann::json({1.5, 2.0, 3.0}));
  expect_parse_error([&] { gv::poses_json(t, "t.csv", "cluster", place); }, "t.csv: column cluster: not in the file");
  const auto k = gv::poses_json(table("x,y,z,qw,qx,qy,qz,cluster\n0,0,0,1,0,0,0,3\n1,0,0,1,0,0,0,1\n2,0,0,1,0,0,0,3\n"),
                                "k.csv", "cluster", place);
  EXPECT_EQ(k["kind"], "category");
  EXPECT_EQ(k["labels"], nlohmann::json({"1", "3"}));
  EXPECT_EQ(k["values"], nlohmann::json({1, 0, 1}));
}

TEST(GraspmapJson, GradesPerGraspAndAMapWithoutGrades) {
  const auto t = table("x,y,z,qw,qx,qy,qz,quality\n0,0,0,1,0,0,0,0.25\n1,0,0,1,0,0,0,1\n");
  gv::Placement place;
  place.metres_per_unit = 0.01;
  const auto j = gv::graspmap_json(t, "m.csv", place);
  EXPECT_EQ(j["grade"], nlohmann::json({0.25, 1.0}));
  EXPECT_DOUBLE_EQ(j["positions"][3].get<double>(), 0.01);
  expect_parse_error([&] { gv::graspmap_json(table("x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n"), "m.csv", place); },
                     "m.csv: column quality:");
}

nlohmann::json results(const std::string& scene, const nlohmann::json& path) {
  return {{"format", "garrt-plan-results"}, {"version", 1}, {"scene", scene}, {"planner", "ga-rrt"},
          {"runs", {{{"run", 0}, {"status", "exact_solution"}, {"success", true}, {"time_s", 0.01}, {"path", path}},
                    {{"run", 1}, {"status", "timeout"}, {"success", false}, {"path", nlohmann::json::array()}}}}};
}

TEST(RunsJson, FramesRunFromStartToGoal) {
  const auto scene = env("env1");
  const nlohmann::json path = {{0, 0, 0, 0, -90, 0}, {20, 10, -5, 0, -60, 30}};
  const auto j = gv::runs_json(results(kData + "/scenes/env1.yaml", path), "r.json", scene, 2.0);
  ASSERT_EQ(j["items"].size(), 2u);
  const auto& run = j["items"][0];
  const std::size_t n = run["t"].size();
  ASSERT_EQ(n, 16u);  // 30 degrees in steps of at most 2, both ends
  for (std::size_t i = 1; i < n; ++i) EXPECT_GT(run["t"][i].get<double>(), run["t"][i - 1].get<double>());
  EXPECT_EQ(run["t"][n - 1].get<double>(), 1.0);
  Eigen::VectorXd end(6);
  end << 20, 10, -5, 0, -60, 30;
  end = garrt::robot::from_file_units(scene.robot, end);
  EXPECT_EQ(run["poses"][0], nlohmann::json(gv::link_poses(scene, scene.start)));
  EXPECT_EQ(run["poses"][n - 1], nlohmann::json(gv::link_poses(scene, end)));
  const Eigen::Vector3d tip = scene.world_T_base * scene.robot.tip_pose(end).translation();
  EXPECT_NEAR(run["goal"][0].get<double>(), tip.x(), 1e-4);
  EXPECT_NEAR(run["tcp"][3 * n - 1].get<double>(), tip.z(), 1e-4);
  EXPECT_TRUE(j["items"][1]["goal"].is_null());
  EXPECT_EQ(j["items"][1]["status"], "timeout");
}

// 20,000 waypoints swinging joint 1 between -170 and 170 deg made a 2.6 GB page at the default
// step; here 600 swings of 340 frames each at 1 deg, over the cap of 200,000 frames (refused before
// any frame is made); 10 swings make a page.
TEST(RunsJson, TooManyFramesAreRefusedNamingTheRunAndTheStep) {
  const auto scene = env("env1");
  nlohmann::json path = nlohmann::json::array();
  for (int i = 0; i < 600; ++i) path.push_back({i % 2 ? 170 : -170, 0, 0, 0, -90, 0});
  try {
    gv::runs_json(results(kData + "/scenes/env1.yaml", path), "r.json", scene, 1.0);
    FAIL() << "no exception";
  } catch (const garrt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("r.json: runs[0]: the runs up to this one need 203661 frames at a step of 1 deg"),
              std::string::npos) << e.what();
  }
  path.erase(path.begin() + 10, path.end());
  EXPECT_EQ(gv::runs_json(results(kData + "/scenes/env1.yaml", path), "r.json", scene, 1.0)["items"][0]["t"].size(),
            340u * 9u + 1u);
}

TEST(RunsJson, AFileOfAnotherSceneOrRobotNamesTheField) {
  const auto scene = env("env1");
  const nlohmann::json path = {{0, 0, 0, 0, -90, 0}, {20, 10, -5, 0, -60, 30}};
  expect_parse_error([&] { gv::runs_json(results(kData + "/scenes/env4.yaml", path), "r.json", scene); },
                     "r.json: scene: the runs were planned in");
  expect_parse_error([&] { gv::runs_json(results("elsewhere/env4.yaml", path), "r.json", scene); }, "r.json: scene:");
  const nlohmann::json short_path = {{0, 0, 0, 0, -90, 0}, {20, 10, -5}};
  expect_parse_error([&] { gv::runs_json(results(kData + "/scenes/env1.yaml", short_path), "r.json", scene); },
                     "r.json: runs[0].path[1]: expected 6 joint values");
  expect_parse_error([&] { gv::runs_json(nlohmann::json{{"format", "x"}}, "r.json", scene); }, "r.json: format:");
}

}  // namespace
