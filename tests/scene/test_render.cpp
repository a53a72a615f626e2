// Scene pictures: render items, SVG structure, OBJ export.

#include "garrt/scene/render.hpp"

#include "garrt/scene.hpp"  // the umbrella header compiles on its own

#include <gtest/gtest.h>

#include <sstream>

#include "garrt/error.hpp"
#include "garrt/scene/scene.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::scene {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Render, MarkupEscapedReplacesTheFourSpecialCharacters) {
  EXPECT_EQ(markup_escaped("a<b> & \"c\" 'd'"), "a&lt;b&gt; &amp; &quot;c&quot; 'd'");
  EXPECT_EQ(markup_escaped(""), "");
}

TEST(Render, ItemsCoverLinksObstaclesAndObject) {
  const Scene s = load_scene(test::scene_file(3));
  const auto items = render_items(s, s.start, {"block1"});
  // 10 links with geometry, 6 obstacles, the mug.
  ASSERT_EQ(items.size(), 10u + 6u + 1u);
  std::size_t gripper = 0, highlighted = 0;
  for (const auto& it : items) {
    gripper += it.part == RenderPart::kGripper;
    highlighted += it.highlight;
    EXPECT_FALSE(it.mesh.triangles.empty()) << it.name;
  }
  EXPECT_EQ(gripper, 3u);  // palm and two fingers
  EXPECT_EQ(highlighted, 1u);
  EXPECT_EQ(items.back().part, RenderPart::kObject);
  // The mug sits where the scene puts it.
  EXPECT_NEAR(items.back().mesh.bounds().min().z(), 0.40, 1e-12);
  EXPECT_THROW(render_items(s, Eigen::VectorXd::Zero(3)), InvalidArgument);
}

TEST(Render, SvgHasFourViewsAndATitle) {
  const Scene s = load_scene(test::scene_file(1));
  std::ostringstream os;
  SvgOptions o;
  o.title = "env1 <test>";
  write_svg(os, render_items(s, s.start), o);
  const std::string svg = os.str();
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_NE(svg.find("env1 &lt;test&gt;"), std::string::npos);
  for (const char* view : {"side (x-z)", "front (y-z)", "top (x-y)", "oblique"}) EXPECT_NE(svg.find(view), std::string::npos) << view;
  EXPECT_GT(count(svg, "<polygon"), 200u);
  EXPECT_EQ(count(svg, "<svg"), 1u);
  EXPECT_NE(svg.find(">mug<"), std::string::npos);  // labelled in the top view
  EXPECT_THROW(write_svg(os, {}), InvalidArgument);
}

// An obstacle 1 km away (a pose in mm read as m) made a drawing 434,147 px wide, and one at 1e6 m a
// file of 775 MB; one at 1e300 wrote until the disk was full. Refused, naming the far item; the
// scene drawn at the largest --scale (5000 px/m) is still within the bound.
TEST(Render, ADrawingOfMillionsOfPixelsIsRefusedNamingTheFarItem) {
  const Scene s = load_scene(test::scene_file(1));
  auto items = render_items(s, s.start);
  std::ostringstream ok;
  SvgOptions big;
  big.pixels_per_metre = 5000.0;
  EXPECT_NO_THROW(write_svg(ok, items, big));
  for (double x : {1e3, 1e6, 1e300}) {
    auto far = items;
    RenderItem post;
    post.name = "far post";
    post.mesh.append(shape::tessellate(shape::Box{Eigen::Vector3d(0.05, 0.05, 0.3)}, 8),
                     Eigen::Isometry3d(Eigen::Translation3d(x, 0.0, 0.15)));
    far.push_back(post);
    std::ostringstream os;
    try {
      write_svg(os, far);
      FAIL() << "no exception at x = " << x;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("'far post'"), std::string::npos) << e.what();
    }
    EXPECT_LT(os.str().size(), 1000u) << x;
  }
}

TEST(Render, ObjHasAGroupPerItemAndValidIndices) {
  const Scene s = load_scene(test::scene_file(2));
  const auto items = render_items(s, s.start);
  std::ostringstream os;
  write_obj(os, items);
  std::istringstream in(os.str());
  std::string line;
  std::size_t groups = 0, vertices = 0, faces = 0, expected_vertices = 0;
  bool indices_ok = true;
  for (const auto& it : items) expected_vertices += it.mesh.vertices.size();
  while (std::getline(in, line)) {
    if (line.rfind("g ", 0) == 0) ++groups;
    if (line.rfind("v ", 0) == 0) ++vertices;
    if (line.rfind("f ", 0) == 0) {
      ++faces;
      std::istringstream f(line.substr(2));
      std::size_t a = 0, b = 0, c = 0;
      f >> a >> b >> c;
      indices_ok = indices_ok && a >= 1 && b >= 1 && c >= 1 && a <= vertices && b <= vertices && c <= vertices;
    }
  }
  EXPECT_EQ(groups, items.size());
  EXPECT_EQ(vertices, expected_vertices);
  EXPECT_GT(faces, 500u);
  EXPECT_TRUE(indices_ok);
}

}  // namespace
}  // namespace garrt::scene
