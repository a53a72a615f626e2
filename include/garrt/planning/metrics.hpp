#pragma once
/// @file
/// Path-quality measures of the thesis (§4.3.3, eqs. 26–27), in degrees.
///
/// With x_{i,j} the i-th vertex's j-th joint angle in degrees and V vertices:
/// ND_e  = Σ_{i=2..V} ‖x_i − x_{i−1}‖₂ / ‖x_1 − x_V‖₂ − 1 (eq. 26; the thesis prints the
///         denominator with x_i, a typo: it is the line of sight from the first to the last vertex);
/// ND_cb = Σ_{i=2..V} ‖x_i − x_{i−1}‖₁ / ‖x_1 − x_V‖₁ − 1 (eq. 27).
/// Both are 0 for the straight line; a path whose ends coincide has ND_e = ND_cb = 0 by convention.

#include <cstddef>
#include <vector>

#include "garrt/robot/ik_solutions.hpp"

namespace garrt::planning {

/// Quality of one joint-space path.
struct PathMetrics {
  std::size_t vertices = 0;
  double length_deg = 0.0;  ///< Σ ‖x_i − x_{i−1}‖₂, degrees
  double nd_e = 0.0;        ///< eq. 26
  double nd_cb = 0.0;       ///< eq. 27
  bool line_of_sight = false;  ///< the path is the straight line (two vertices, ND_e = 0)
};

/// The measures of a path given in radians. An empty path gives all zeros.
PathMetrics path_metrics(const std::vector<robot::Joints6>& path_rad);

}  // namespace garrt::planning
