#include "garrt/density/density_json.hpp"

#include <algorithm>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <utility>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/json.hpp"

namespace garrt::density {

namespace {

class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ParseError(source_ + ": " + path + ": " + what);
  }

  const nlohmann::json& member(const nlohmann::json& obj, const std::string& path, const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(path, std::string("missing field '") + key + "'");
    return *it;
  }

  double number(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, "expected a number, got " + std::string(v.type_name()));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(path, "not finite");
    return x;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != N) fail(path, "expected an array of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = number(v[i], path + "[" + std::to_string(i) + "]");
    return out;
  }

  Eigen::Matrix3d matrix3(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3) fail(path, "expected a 3x3 array of arrays");
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) m.row(i) = vector<3>(v[i], path + "[" + std::to_string(i) + "]").transpose();
    return m;
  }

  std::string string(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, "expected a string, got " + std::string(v.type_name()));
    return v.get<std::string>();
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

std::string detail_number(double x) { return garrt::detail::concat(x); }

Component read_component(const JsonReader& r, const nlohmann::json& c, const std::string& path) {
  if (!c.is_object()) r.fail(path, "expected an object");
  const double weight = r.number(r.member(c, path, "weight"), path + ".weight");
  if (!(weight > 0.0)) r.fail(path + ".weight", "must be > 0, got " + detail_number(weight));
  const std::string pp = path + ".position";
  const auto& pos = r.member(c, path, "position");
  if (!pos.is_object()) r.fail(pp, "expected an object");
  const Eigen::Vector3d mean = r.vector<3>(r.member(pos, pp, "mean"), pp + ".mean");
  const Eigen::Matrix3d cov = r.matrix3(r.member(pos, pp, "covariance"), pp + ".covariance");
  const double scale = cov.cwiseAbs().maxCoeff();
  if ((cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) r.fail(pp + ".covariance", "not symmetric");
  Eigen::LLT<Eigen::Matrix3d> llt(cov);
  if (llt.info() != Eigen::Success || !(Eigen::Matrix3d(llt.matrixL()).diagonal().array() > 0.0).all()) {
    r.fail(pp + ".covariance", "not positive definite");
  }
  try {  // the Gaussian's own test, on the symmetrised matrix (a diagonal of 5e-324 halves to 0 there)
    (void)Component::Gaussian(mean, cov);
  } catch (const InvalidArgument&) {
    r.fail(pp + ".covariance", "not positive definite");
  }
  const std::string op = path + ".orientation";
  const auto& ori = r.member(c, path, "orientation");
  if (!ori.is_object()) r.fail(op, "expected an object");
  const Eigen::Vector4d q = r.vector<4>(r.member(ori, op, "mean"), op + ".mean");
  // Only all zeros is refused: the vMF normalises by the largest entry first where the norm
  // would underflow or overflow ([1e-200, 1e-200, 1e-200, 1e-200] is [0.5, 0.5, 0.5, 0.5]).
  if (!(q.cwiseAbs().maxCoeff() > 0.0)) r.fail(op + ".mean", "zero-length quaternion");
  const double kappa = r.number(r.member(ori, op, "kappa"), op + ".kappa");
  if (!(kappa >= 0.0)) r.fail(op + ".kappa", "must be >= 0, got " + detail_number(kappa));
  try {
    return Component(weight, mean, cov, q, kappa);
  } catch (const InvalidArgument& e) {
    r.fail(path, e.what());
  }
}

}  // namespace

DensityDocument parse_density(const std::string& text, const std::string& source) {
  const nlohmann::json j = io::parse_json(source, "invalid JSON", text);
  const JsonReader r(source);
  if (!j.is_object()) r.fail("(root)", "expected a JSON object");
  if (r.string(r.member(j, "(root)", "format"), "format") != "garrt-density") {
    r.fail("format", "expected \"garrt-density\"");
  }
  const auto& version = r.member(j, "(root)", "version");
  if (!version.is_number_integer() || version.get<int>() != 1) r.fail("version", "unsupported version (expected 1)");
  OrientationModel model = OrientationModel::kAntipodalVmf;
  if (j.contains("orientation_model")) {
    try {
      model = orientation_model_from_string(r.string(j["orientation_model"], "orientation_model"));
    } catch (const InvalidArgument& e) {
      r.fail("orientation_model", e.what());
    }
  }
  const std::string units = j.contains("units") ? r.string(j["units"], "units") : "cm";
  const std::string frame = j.contains("frame") ? r.string(j["frame"], "frame") : "object";
  const auto& comps = r.member(j, "(root)", "components");
  if (!comps.is_array() || comps.empty()) r.fail("components", "expected a non-empty array");
  std::vector<Component> components;
  components.reserve(comps.size());
  for (std::size_t i = 0; i < comps.size(); ++i) {
    components.push_back(read_component(r, comps[i], "components[" + std::to_string(i) + "]"));
  }
  DensityDocument doc{Mixture(std::move(components), model, units, frame)};
  if (j.contains("fit")) doc.fit = j["fit"];
  // A fit.object that is not a name was ignored by garrt-plan and garrt-view.
  if (const std::string problem = fit_object_problem(doc.fit); !problem.empty()) r.fail("fit.object", problem);
  return doc;
}

DensityDocument read_density(const std::filesystem::path& path) {
  return parse_density(io::read_text_file(path), path.string());
}

std::string fit_object_problem(const nlohmann::json& fit) {
  if (!fit.is_object() || !fit.contains("object")) return {};
  const auto& o = fit["object"];
  if (!o.is_string()) return "expected the object's name (a string), got " + o.dump();
  const std::string name = o.get<std::string>();
  const bool control = std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
  if (name.empty() || control) return "a name must be one line without control characters, not empty";
  return {};
}

nlohmann::json to_json(const Mixture& m, const nlohmann::json& fit) {
  if (const std::string problem = fit_object_problem(fit); !problem.empty()) throw InvalidArgument("fit.object: " + problem);
  nlohmann::json j;
  j["format"] = "garrt-density";
  j["version"] = 1;
  j["units"] = m.units();
  j["frame"] = m.frame();
  j["orientation_model"] = std::string(to_string(m.orientation_model()));
  nlohmann::json comps = nlohmann::json::array();
  for (const auto& c : m.components()) {
    const Eigen::Vector3d& mu = c.position().mean();
    const Eigen::Matrix3d& s = c.position().covariance();
    const Eigen::Vector4d& q = c.orientation().mean();
    nlohmann::json cov = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) cov.push_back({s(i, 0), s(i, 1), s(i, 2)});
    comps.push_back({{"weight", c.weight()},
                     {"position", {{"mean", {mu[0], mu[1], mu[2]}}, {"covariance", cov}}},
                     {"orientation", {{"mean", {q[0], q[1], q[2], q[3]}}, {"kappa", c.kappa()}}}});
  }
  j["components"] = comps;
  if (!fit.empty()) j["fit"] = fit;
  return j;
}

void write_density(const std::filesystem::path& path, const Mixture& m, const nlohmann::json& fit) {
  io::write_file_atomically(path, to_json(m, fit).dump(2) + "\n");
}

}  // namespace garrt::density
