// garrt::view: a density, a graspability map and poses as JSON, placed in the world.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "garrt/error.hpp"
#include "garrt/geometry/units.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/view/view_data.hpp"
#include "json_util.hpp"

namespace garrt::view {

namespace {

std::string metres_text(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v << " m";
  return os.str();
}

/// Columns √λᵢ vᵢ of a covariance (file units²) in the world frame, metres, column-major.
std::vector<double> covariance_axes(const Eigen::Matrix3d& cov, const Placement& place) {
  const Eigen::Matrix3d r = place.world_T_frame.rotation();
  const double s2 = place.metres_per_unit * place.metres_per_unit;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(r * cov * r.transpose() * s2);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  std::vector<double> out;
  for (int c = 0; c < 3; ++c) {
    const double len = std::sqrt(std::max(0.0, eig.eigenvalues()[c]));
    for (int k = 0; k < 3; ++k) out.push_back(detail::rounded(axes(k, c) * len, 1e-6));
  }
  return out;
}

nlohmann::json component_json(const density::Component& c, const Placement& place) {
  detail::PoseArrays mean;
  detail::add_placed(mean, place.world_T_frame, place.metres_per_unit, c.position().mean(), c.orientation().mean());
  return {{"weight", c.weight()}, {"kappa", c.kappa()}, {"position", mean.positions},
          {"orientation", mean.orientations}, {"axes", covariance_axes(c.position().covariance(), place)}};
}

bool parse_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}

/// The column's texts per row, or nullopt when the table lacks it.
std::optional<std::vector<std::string>> column_texts(const io::PoseTable& t, const std::string& column) {
  if (column == "quality" && t.has_quality()) {
    std::vector<std::string> out;
    for (const double q : t.quality) out.push_back(std::to_string(q));
    return out;
  }
  const auto k = t.extra_index(column);
  if (!k) return std::nullopt;
  std::vector<std::string> out;
  for (const auto& row : t.extra_values) out.push_back(row[*k]);
  return out;
}

std::string column_list(const io::PoseTable& t) {
  std::string s = t.has_quality() ? "quality" : "";
  for (const auto& n : t.extra_names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none besides x..qz" : s;
}

/// Integer columns with at most this many values (cluster, component) are categories.
constexpr std::size_t kMaxIntegerCategories = 10;

bool few_integers(const std::vector<double>& v) {
  std::set<double> seen;
  for (const double x : v) {
    if (x != std::round(x) || std::abs(x) > 1e9) return false;
    seen.insert(x);
  }
  return seen.size() <= kMaxIntegerCategories;
}

/// Categories labelled by the integers in ascending order; values index the labels.
void integer_categories(nlohmann::json& j, const std::vector<double>& numbers) {
  const std::set<double> seen(numbers.begin(), numbers.end());
  const std::vector<double> sorted(seen.begin(), seen.end());
  std::vector<std::string> labels;
  for (const double x : sorted) labels.push_back(std::to_string(static_cast<long long>(x)));
  std::vector<std::size_t> values;
  for (const double x : numbers) values.push_back(static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), x) - sorted.begin()));
  j["kind"] = "category";
  j["labels"] = labels;
  j["values"] = values;
}

void put_values(nlohmann::json& j, const std::vector<std::string>& texts) {
  std::vector<double> numbers;
  for (const auto& s : texts) {
    double v = 0;
    if (!parse_number(s, v)) break;
    numbers.push_back(v);
  }
  if (numbers.size() == texts.size() && !texts.empty()) {
    if (!few_integers(numbers)) {
      j["kind"] = "number";
      j["values"] = numbers;
      return;
    }
    integer_categories(j, numbers);
    return;
  }
  std::vector<std::string> labels;
  std::map<std::string, std::size_t> index;
  std::vector<std::size_t> values;
  for (const auto& s : texts) {
    const auto [it, fresh] = index.emplace(s, labels.size());
    if (fresh) labels.push_back(s);
    values.push_back(it->second);
  }
  j["kind"] = "category";
  j["labels"] = labels;
  j["values"] = values;
}

}  // namespace

void check_density_for_object(const density::DensityDocument& density, const scene::Scene& scene,
                              const std::string& source, double reach) {
  const auto& m = density.mixture;
  if (!scene.object) throw ParseError(scene.source.string() + ": object: the scene has no object for the density " + source);
  if (m.frame() != "object") {
    throw ParseError(source + ": frame: the density must be in the object frame (\"object\"), got \"" + m.frame() + "\"");
  }
  double scale = 0.0;
  try {
    scale = geometry::metres_per_unit(m.units());
  } catch (const InvalidArgument& e) {
    throw ParseError(source + ": units: " + e.what());
  }
  if (density.fit.is_object() && density.fit.contains("object") && density.fit["object"].is_string() &&
      density.fit["object"].get<std::string>() != scene.object->name) {
    throw ParseError(source + ": fit.object: the density is for object '" + density.fit["object"].get<std::string>() +
                     "', the scene " + scene.source.string() + " has object '" + scene.object->name + "'");
  }
  for (std::size_t j = 0; j < m.size(); ++j) {
    const double d = m.component(j).position().mean().norm() * scale;
    if (d > reach) {
      throw ParseError(source + ": components[" + std::to_string(j) + "].position.mean: " + metres_text(d) +
                       " from the origin of the object '" + scene.object->name + "' (at most " + metres_text(reach) +
                       " for a grasp of it): a density for another object?");
    }
  }
}

nlohmann::json density_json(const density::DensityDocument& density, const std::string& source,
                            const Placement& placement, std::size_t samples, std::uint64_t seed) {
  const auto& m = density.mixture;
  nlohmann::json comps = nlohmann::json::array();
  for (const auto& c : m.components()) comps.push_back(component_json(c, placement));
  auto rng = stats::make_engine(seed);
  detail::PoseArrays drawn;
  std::vector<std::size_t> component;
  for (std::size_t i = 0; i < samples; ++i) {
    const auto s = m.sample(rng);
    detail::add_placed(drawn, placement.world_T_frame, placement.metres_per_unit, s.pose.position, s.pose.orientation);
    component.push_back(s.component);
  }
  nlohmann::json sj = {{"component", component}, {"seed", seed}};
  drawn.put(sj);
  return {{"source", source}, {"units", m.units()}, {"frame", m.frame()}, {"components", comps}, {"samples", sj}};
}

nlohmann::json graspmap_json(const io::PoseTable& map, const std::string& source, const Placement& placement) {
  if (!map.has_quality()) throw ParseError(source + ": column quality: missing (a graspability map grades every grasp)");
  detail::PoseArrays poses;
  for (const auto& p : map.poses) {
    detail::add_placed(poses, placement.world_T_frame, placement.metres_per_unit, p.position, p.orientation);
  }
  std::vector<double> grade;
  for (const double q : map.quality) grade.push_back(detail::rounded(q, 1e-4));
  nlohmann::json j = {{"source", source}, {"grade", grade}};
  poses.put(j);
  return j;
}

nlohmann::json poses_json(const io::PoseTable& poses, const std::string& source, const std::string& column,
                          const Placement& placement) {
  const auto texts = column_texts(poses, column);
  if (!texts) throw ParseError(source + ": column " + column + ": not in the file (columns: " + column_list(poses) + ")");
  detail::PoseArrays arrays;
  for (const auto& p : poses.poses) {
    detail::add_placed(arrays, placement.world_T_frame, placement.metres_per_unit, p.position, p.orientation);
  }
  nlohmann::json j = {{"source", source}, {"column", column}};
  put_values(j, *texts);
  arrays.put(j);
  return j;
}

}  // namespace garrt::view
