#pragma once
/// @file
/// Pictures of a scene with the robot at a configuration: three orthographic views as SVG (side,
/// front, top, laid out as an engineering drawing), or the whole scene as a Wavefront OBJ mesh that
/// standard viewers (MeshLab, Blender, f3d) open.
///
/// Views (world frame, z up): *side* looks along +y (x to the right), *front* looks along −x from
/// in front of the robot (y to the right), *top* looks down −z (x to the right, y up). The side and
/// front views share their z axis, the side and top views their x axis. Triangles are drawn back to
/// front (painter's algorithm on centroid depth) with flat shading; back faces are culled.

#include <Eigen/Core>
#include <ostream>
#include <string>
#include <vector>

#include "garrt/shape/shape.hpp"

namespace garrt::scene {

struct Scene;

/// What a render item is, which sets its default colour.
enum class RenderPart { kRobot, kGripper, kObstacle, kObject };

/// A named mesh in the world frame.
struct RenderItem {
  std::string name;
  RenderPart part = RenderPart::kRobot;
  shape::TriangleMesh mesh;       ///< world frame
  std::string colour;      ///< "#rrggbb"; empty for the part's default
  bool highlight = false;  ///< drawn in red (e.g. in collision)
};

/// The scene at q as world-frame meshes: one item per link with geometry (gripper links marked
/// kGripper when the scene has a gripper), per obstacle and for the object.
/// @param highlight names of links/obstacles to mark (e.g. from CollisionWorld::contacts()).
/// @throws InvalidArgument if q does not fit the scene's robot.
/// @param segments tessellation of cylinders and spheres (the object's mesh is coarsened to match).
std::vector<RenderItem> render_items(const Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const std::vector<std::string>& highlight = {}, int segments = 24);

/// A world-frame polyline drawn over the scene in every view (e.g. the TCP's path).
struct SvgPolyline {
  std::vector<Eigen::Vector3d> points;  ///< world frame, m
  std::string colour = "#d95f02";       ///< "#rrggbb"
  std::string label;                    ///< shown in the legend when not empty
};

/// Settings of write_svg().
struct SvgOptions {
  double pixels_per_metre = 260.0;
  std::string title;     ///< first line above the views
  std::string subtitle;  ///< second line (e.g. the joint values)
  bool labels = true;    ///< names of obstacles and the object in the top view
  std::vector<SvgPolyline> polylines;  ///< drawn on top of the meshes, start marked by a dot
};

/// Largest width or height of a drawing write_svg() makes, px.
inline constexpr double kMaxSvgPixels = 50000.0;

/// Writes the three views as one SVG document. @throws InvalidArgument if `items` is empty, or if
/// the drawing would be wider or higher than kMaxSvgPixels (something far away: the message names it).
void write_svg(std::ostream& out, const std::vector<RenderItem>& items, const SvgOptions& options = {});

/// Writes the items as one OBJ file, a group ("g name") per item. Vertices in metres, world frame.
void write_obj(std::ostream& out, const std::vector<RenderItem>& items);

/// Text for SVG or HTML: &, <, > and " replaced by their entities (the pictures' labels, the
/// viewer page's title).
std::string markup_escaped(const std::string& s);

}  // namespace garrt::scene
