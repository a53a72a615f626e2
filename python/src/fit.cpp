// garrt::dpmm::fit from Python: keyword options, progress callbacks, Ctrl-C.

#include <pybind11/stl.h>

#include "common.hpp"
#include "garrt/dpmm/fit.hpp"

namespace garrt::python {

namespace {

/// FitOptions from keyword options (the names of garrt-fit's options, with underscores).
dpmm::FitOptions fit_options(py::dict kwargs) {
  dpmm::FitOptions o;
  Options in(std::move(kwargs), "GraspDensity");
  std::string mode = "joint", combine = "product", summary = "binder", orientation = "antipodal-vmf", moves;
  py::object iterations = py::str("auto");
  in.get("mode", mode);
  in.get("combine", combine);
  in.get("summary", summary);
  in.get("orientation_model", orientation);
  in.get("moves", moves);
  in.get("iterations", iterations);
  in.get("max_iterations", o.max_iterations);
  in.get("min_iterations", o.min_iterations);
  in.get("check_every", o.check_every);
  in.get("rhat_target", o.rhat_target);
  in.get("min_ess", o.min_ess);
  in.get("chains", o.chains);
  in.get("threads", o.threads);
  in.get("seed", o.seed);
  in.get("auxiliary", o.auxiliary);
  std::string singletons = "auto";
  in.get("singletons", singletons);
  in.get("broad_peels", o.broad_peels);
  in.get("initial_clusters", o.initial_clusters);
  in.get("min_weight", o.min_weight);
  in.get("max_binder_points", o.max_binder_points);
  int burn_in = -1;
  in.get("burn_in", burn_in);
  std::vector<double> kappa_prior;
  in.get("kappa_prior", kappa_prior);
  in.finish();
  o.mode = dpmm::mode_from_string(mode);
  o.combine = dpmm::combine_from_string(combine);
  o.summary = dpmm::summary_from_string(summary);
  o.orientation_model = density::orientation_model_from_string(orientation);
  if (!moves.empty()) o.moves = dpmm::moves_from_string(moves);
  o.singletons = dpmm::singletons_from_string(singletons, "singletons");
  if (py::isinstance<py::str>(iterations)) {
    o.iterations = dpmm::parse_iterations(iterations.cast<std::string>(), "iterations");
  } else {
    const long long n = iterations.cast<long long>();
    if (n < 1) in.fail("iterations", "must be \"auto\" or a positive integer, got " + std::to_string(n));
    o.iterations = static_cast<int>(std::min<long long>(n, 1LL << 30));
  }
  if (burn_in >= 0) o.burn_in = burn_in;
  if (!kappa_prior.empty()) {
    if (kappa_prior.size() != 2) in.fail("kappa_prior", "must be a pair (a, b)");
    o.kappa_prior_a = kappa_prior[0];
    o.kappa_prior_b = kappa_prior[1];
  }
  return o;
}

py::dict progress_dict(const dpmm::Progress& p) {
  py::dict d;
  d["iteration"] = p.iteration;
  d["max_iteration"] = p.max_iteration;
  d["k"] = p.k;
  d["k_per_chain"] = p.k_per_chain;
  d["log_posterior"] = p.log_posterior;
  d["rhat"] = p.rhat;
  d["seconds"] = p.seconds;
  return d;
}

py::dict fit(const Doubles& positions, const py::object& quaternions, py::dict kwargs, const std::string& units,
             py::object progress) {
  const auto poses = poses_from_arrays(positions, quaternions);
  const dpmm::FitOptions o = fit_options(std::move(kwargs));
  o.validate();
  Watch watch;
  std::optional<dpmm::FitResult> result;
  run_watched(watch, [&] {
    result = dpmm::fit(poses, o, units, [&](const dpmm::Progress& p) {
      watch.check();
      if (!progress.is_none()) watch.call(progress, [&] { return py::object(progress_dict(p)); });
    });
  });
  py::array_t<std::int64_t> labels(static_cast<py::ssize_t>(result->summary.labels.size()));
  for (std::size_t i = 0; i < result->summary.labels.size(); ++i) labels.mutable_at(i) = result->summary.labels[i];
  py::dict out;
  out["mixture"] = std::move(result->summary.mixture);
  out["record"] = result->record.dump();
  out["labels"] = labels;
  out["converged"] = result->converged;
  out["iterations"] = result->iterations;
  out["burn_in"] = result->burn_in;
  out["seconds"] = result->seconds;
  return out;
}

}  // namespace

void bind_fit(py::module_& m) {
  m.def("fit", &fit, py::arg("positions"), py::arg("quaternions"), py::arg("options"), py::arg("units") = "cm",
        py::arg("progress") = py::none(),
        "Fits the DP Gaussian x vMF mixture (garrt::dpmm::fit); options are garrt-fit's, with underscores.");
}

}  // namespace garrt::python
