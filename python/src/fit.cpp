// garrt::dpmm::fit from Python: keyword options, progress callbacks, Ctrl-C.

#include <pybind11/stl.h>

#include <limits>
#include <string>

#include "common.hpp"
#include "garrt/dpmm/fit.hpp"
#include "garrt/error.hpp"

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
  std::string singletons = "auto", mean_prior = "uniform";
  in.get("mean_prior", mean_prior);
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
  o.mean_prior = dpmm::mean_prior_from_string(mean_prior, "mean_prior");
  if (py::isinstance<py::str>(iterations)) {
    o.iterations = dpmm::parse_iterations(iterations.cast<std::string>(), "iterations");
  } else {
    // garrt-fit's limits: a count from 1 to INT_MAX (2^31 was clamped to 2^30 here, 2^70 failed to cast).
    if (!Options::is_integer(iterations)) in.wrong_type("iterations", "\"auto\" or an integer", iterations);
    long long n = 0;
    bool ok = true;
    try {
      n = iterations.cast<long long>();
    } catch (const py::cast_error&) {
      ok = false;
    }
    if (!ok || n < 1 || n > std::numeric_limits<int>::max())
      in.fail("iterations", "must be \"auto\" or an integer in [1, " + std::to_string(std::numeric_limits<int>::max()) +
                                "], got " + std::string(py::repr(iterations)));
    o.iterations = static_cast<int>(n);
  }
  if (burn_in >= 0) o.burn_in = burn_in;
  if (!kappa_prior.empty()) {
    if (kappa_prior.size() != 2) in.fail("kappa_prior", "must be a pair (a, b)");
    o.kappa_prior_a = kappa_prior[0];
    o.kappa_prior_b = kappa_prior[1];
  }
  return o;
}

/// A message of FitOptions::validate() (or of the words' parsers) with GraspDensity's parameter names in place of garrt-fit's
/// options (`--max-iterations: must be >= 1` is `GraspDensity: max_iterations: must be >= 1`).
std::string python_names(std::string message) {
  const std::string ours = "GraspDensity: ";  // fit_options' own messages name the parameters already
  if (message.compare(0, ours.size(), ours) == 0) return message;
  static const std::vector<std::pair<std::string, std::string>> kFlags = {
      {"--max-iterations", "max_iterations"}, {"--min-iterations", "min_iterations"}, {"--kappa-prior", "kappa_prior"}, {"--mean-prior", "mean_prior"},
      {"--min-weight", "min_weight"}, {"--moves", "moves"}, {"--mode", "mode"}, {"--combine", "combine"},
      {"--singletons", "singletons"}, {"--summary", "summary"}, {"--iterations", "iterations"}, {"--burn-in", "burn_in"}, {"--chains", "chains"},
      {"--threads", "threads"}, {"--seed", "seed"}};
  message = python_names_in(std::move(message), kFlags, '-');
  const std::string library = "garrt::dpmm::FitOptions: ";
  if (message.compare(0, library.size(), library) == 0) message.erase(0, library.size());
  return "GraspDensity: " + message;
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
  // Checked here: it was garrt::dpmm::make_fit_data's "no poses to fit".
  if (poses.empty()) throw InvalidArgument("GraspDensity.fit: no poses to fit (an array of 0 rows)");
  dpmm::FitOptions o;
  try {
    o = fit_options(std::move(kwargs));  // the words of mode, combine, summary, moves: the library's messages too
    o.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(python_names(e.what()));
  }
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
  out["record"] = json_to_python(result->record);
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
