// garrt::density from Python: the mixture's parameters as arrays, its log-density, membership
// probabilities, sampling, and the density JSON.

#include <pybind11/stl.h>

#include <sstream>

#include "common.hpp"
#include "garrt/density/density_json.hpp"
#include "garrt/density/sampling.hpp"
#include "garrt/dpmm/fit_io.hpp"
#include "garrt/io/atomic_file.hpp"

namespace garrt::python {

namespace {

using density::Mixture;

/// (K, ...) arrays of one per-component quantity.
py::array_t<double> weights(const Mixture& m) {
  py::array_t<double> out(static_cast<py::ssize_t>(m.size()));
  for (std::size_t j = 0; j < m.size(); ++j) out.mutable_at(j) = m.component(j).weight();
  return out;
}

py::array_t<double> means(const Mixture& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.size()), py::ssize_t{3}});
  for (std::size_t j = 0; j < m.size(); ++j)
    for (int c = 0; c < 3; ++c) out.mutable_at(j, c) = m.component(j).position().mean()[c];
  return out;
}

py::array_t<double> covariances(const Mixture& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.size()), py::ssize_t{3}, py::ssize_t{3}});
  for (std::size_t j = 0; j < m.size(); ++j)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out.mutable_at(j, r, c) = m.component(j).position().covariance()(r, c);
  return out;
}

py::array_t<double> orientation_means(const Mixture& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.size()), py::ssize_t{4}});
  for (std::size_t j = 0; j < m.size(); ++j)
    for (int c = 0; c < 4; ++c) out.mutable_at(j, c) = m.component(j).orientation().mean()[c];
  return out;
}

py::array_t<double> kappas(const Mixture& m) {
  py::array_t<double> out(static_cast<py::ssize_t>(m.size()));
  for (std::size_t j = 0; j < m.size(); ++j) out.mutable_at(j) = m.component(j).kappa();
  return out;
}

/// A mixture from parameter arrays (the inverse of the accessors above).
Mixture make_mixture(const Doubles& w, const Doubles& mu, const Doubles& cov, const Doubles& qm, const Doubles& kappa,
                     const std::string& model, const std::string& units, const std::string& frame) {
  const py::ssize_t k = w.ndim() == 1 ? w.shape(0) : -1;
  const bool ok = k > 0 && mu.ndim() == 2 && mu.shape(0) == k && mu.shape(1) == 3 && cov.ndim() == 3 &&
                  cov.shape(0) == k && cov.shape(1) == 3 && cov.shape(2) == 3 && qm.ndim() == 2 &&
                  qm.shape(0) == k && qm.shape(1) == 4 && kappa.ndim() == 1 && kappa.shape(0) == k;
  if (!ok)
    throw InvalidArgument(
        "Mixture: expected weights (K,), means (K, 3), covariances (K, 3, 3), orientation_means (K, 4) and "
        "kappas (K,) with the same K >= 1");
  std::vector<density::Component> comps;
  for (py::ssize_t j = 0; j < k; ++j) {
    // The library's checks name its classes (garrt::stats::MultivariateNormal: covariance ...): each
    // part is made alone so that its message names the argument and the component.
    auto named = [j](const char* argument, auto&& make) {
      try {
        return make();
      } catch (const InvalidArgument& e) {
        std::string what = e.what();
        if (what.compare(0, 7, "garrt::") == 0 && what.find(": ") != std::string::npos) what.erase(0, what.find(": ") + 2);
        throw InvalidArgument(detail::concat("Mixture: ", argument, "[", j, "]: ", what));
      }
    };
    const Eigen::Vector3d mean(mu.at(j, 0), mu.at(j, 1), mu.at(j, 2));
    if (!mean.allFinite()) throw InvalidArgument(detail::concat("Mixture: means[", j, "]: not finite"));
    const geometry::Quaternion q(qm.at(j, 0), qm.at(j, 1), qm.at(j, 2), qm.at(j, 3));
    if (!q.allFinite() || q.isZero(0.0))
      throw InvalidArgument(detail::concat("Mixture: orientation_means[", j, "]: must be a finite non-zero quaternion"));
    Eigen::Matrix3d s;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s(r, c) = cov.at(j, r, c);
    auto position = named("covariances", [&] { return density::Component::Gaussian(mean, s); });
    auto orientation = named("kappas", [&] { return density::Component::Vmf(q, kappa.at(j)); });
    comps.push_back(named("weights", [&] { return density::Component(w.at(j), std::move(position), std::move(orientation)); }));
  }
  return Mixture(std::move(comps), density::orientation_model_from_string(model), units, frame);
}

py::array_t<double> log_pdf(const Mixture& m, const Doubles& p, const py::object& q) {
  const auto poses = poses_from_arrays(p, q);
  py::array_t<double> out(static_cast<py::ssize_t>(poses.size()));
  auto o = out.mutable_unchecked<1>();
  {
    GilReleased release;
    for (std::size_t i = 0; i < poses.size(); ++i)
      o(static_cast<py::ssize_t>(i)) = m.log_pdf(poses[i].position, poses[i].orientation);
  }
  return out;
}

py::array_t<double> membership(const Mixture& m, const Doubles& p, const py::object& q) {
  const auto poses = poses_from_arrays(p, q);
  py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), static_cast<py::ssize_t>(m.size())});
  auto o = out.mutable_unchecked<2>();
  {
    GilReleased release;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      std::vector<double> pm;
      try {
        pm = dpmm::membership(m, poses[i]);
      } catch (const InvalidArgument& e) {
        throw InvalidArgument("row " + std::to_string(i) + ": " + e.what());
      }
      for (std::size_t j = 0; j < pm.size(); ++j) o(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = pm[j];
    }
  }
  return out;
}

py::tuple sample(const Mixture& m, std::size_t n, std::uint64_t seed, bool truncate, double sigma, double mass,
                 int threads) {
  density::SampleOptions o;
  o.count = n;
  o.seed = seed;
  o.truncate = truncate;
  o.sigma = sigma;
  o.orientation_mass = mass;
  o.threads = threads;
  // The arrays are made with the GIL (numpy's MemoryError when too large) and filled without it,
  // chunk by chunk as sample_poses_chunked() hands the poses on (the same poses as sample_poses()):
  // Ctrl-C stops the drawing between chunks, and other Python threads run during the copy.
  py::array_t<double> poses({static_cast<py::ssize_t>(n), py::ssize_t{7}});
  py::array_t<std::int64_t> comp(static_cast<py::ssize_t>(n));
  double* x = poses.mutable_data();
  std::int64_t* c = comp.mutable_data();
  std::size_t proposals = 0, done = 0;
  Watch watch;
  run_watched(watch, [&] {
    proposals = density::sample_poses_chunked(m, o, [&](const std::vector<density::MixtureSample>& chunk) {
      watch.check();
      for (const density::MixtureSample& s : chunk) {
        double* row = x + 7 * done;
        for (int k = 0; k < 3; ++k) row[k] = s.pose.position[k];
        for (int k = 0; k < 4; ++k) row[3 + k] = s.pose.orientation[k];
        c[done++] = static_cast<std::int64_t>(s.component);
      }
    });
  });
  return py::make_tuple(std::move(poses), std::move(comp), proposals);
}

py::tuple parse(const std::string& text, const std::string& source) {
  auto doc = density::parse_density(text, source);
  return py::make_tuple(std::move(doc.mixture), json_to_python(doc.fit));
}

py::tuple read(const std::string& path) {
  auto doc = density::read_density(path);
  return py::make_tuple(std::move(doc.mixture), json_to_python(doc.fit));
}

}  // namespace

void bind_density(py::module_& m) {
  // garrt.Mixture (python/garrt/_density.py) holds one and checks the arguments before they get here.
  py::class_<Mixture>(m, "Mixture", "A fitted Gaussian x vMF mixture over wrist poses (garrt::density::Mixture).")
      .def(py::init(&make_mixture), py::arg("weights"), py::arg("means"), py::arg("covariances"),
           py::arg("orientation_means"), py::arg("kappas"), py::arg("orientation_model") = "antipodal-vmf",
           py::arg("units") = "cm", py::arg("frame") = "object")
      .def_property_readonly("size", &Mixture::size)
      .def_property_readonly("weights", &weights)
      .def_property_readonly("means", &means)
      .def_property_readonly("covariances", &covariances)
      .def_property_readonly("orientation_means", &orientation_means)
      .def_property_readonly("kappas", &kappas)
      .def_property_readonly("orientation_model",
                             [](const Mixture& x) { return std::string(density::to_string(x.orientation_model())); })
      .def_property_readonly("units", &Mixture::units)
      .def_property_readonly("frame", &Mixture::frame)
      .def("log_pdf", &log_pdf, py::arg("positions"), py::arg("quaternions") = py::none())
      .def("membership", &membership, py::arg("positions"), py::arg("quaternions") = py::none())
      .def("sample", &sample, py::arg("n"), py::arg("seed"), py::arg("truncate"), py::arg("sigma"),
           py::arg("orientation_mass"), py::arg("threads"))
      .def(
          "to_json",
          [](const Mixture& x, const py::object& fit, const std::string& what) {
            return density::to_json(x, python_to_json(fit, what, 1)).dump(2);
          },
          py::arg("fit"), py::arg("what"))
      .def(
          "write",
          [](const Mixture& x, const std::string& path, const py::object& fit, const std::string& what) {
            density::write_density(path, x, python_to_json(fit, what, 1));
          },
          py::arg("path"), py::arg("fit"), py::arg("what"));
  m.def("parse_density", &parse, py::arg("text"), py::arg("source"));
  m.def("read_density", &read, py::arg("path"));
  m.def(
      "write_file", [](const std::string& path, const std::string& contents) { io::write_file_atomically(path, contents); },
      py::arg("path"), py::arg("contents"),
      "Writes a file through io::AtomicFile, as the tools do: a symbolic link is followed and stays a link, a "
      "device or FIFO is written straight through, a name of an open descriptor (/dev/stdout) to that descriptor, "
      "a regular file is replaced only when complete.");
  m.def(
      "write_json",
      [](const std::string& path, const py::object& value) {
        io::write_file_atomically(path, python_to_json(value, "results", 0).dump(2) + "\n");
      },
      py::arg("path"), py::arg("value"), "write_file of a value as JSON text, as garrt-plan writes its results.");
}

}  // namespace garrt::python
