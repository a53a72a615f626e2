"""GraspDensity: the Dirichlet-process Gaussian x vMF fit in scikit-learn's vocabulary."""

import inspect
import json
import os
import warnings

import numpy as np

from . import _garrt
from ._progress import end_line, fit_progress


def _singletons_name(value):
    """garrt-fit's singleton-move setting from GraspDensity(singletons=...): True is --singletons, False
    --no-singletons, "auto" (or None) the default; "on" and "off" are accepted as they are."""
    if value is None:
        return "auto"
    if isinstance(value, (bool, np.bool_)):
        return "on" if value else "off"
    if isinstance(value, str) and value in ("auto", "on", "off"):
        return value
    raise ValueError("GraspDensity: singletons must be \"auto\", True (or \"on\") or False (or \"off\"), got %r"
                     % (value,))


def _integer(v):
    """An int or numpy integer, not a bool (True is an int to Python, and would count as 1)."""
    return isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_))


def _real(v):
    """A real number, not a bool."""
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def _split(X, positions, quaternions, what):
    """(n, 3) positions and (n, 4) quaternions from X (n, 7) or the two arrays given separately."""
    if X is not None:
        if positions is not None or quaternions is not None:
            raise ValueError(f"{what}: give X or positions and quaternions, not both")
        X = np.asarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != 7:
            raise ValueError(f"{what}: X: expected an array of shape (n, 7) = x, y, z, qw, qx, qy, qz, "
                             f"got shape {X.shape}")
        return X, None  # read in place when C-contiguous
    if positions is None or quaternions is None:
        raise ValueError(f"{what}: give X (n, 7) or both positions (n, 3) and quaternions (n, 4)")
    return np.asarray(positions, dtype=float), np.asarray(quaternions, dtype=float)


_INT_MAX = 2**31 - 1  # garrt-fit reads the iteration counts as int
_SEED_MAX = 2**64 - 1
_MAX_SAMPLES = 2**40  # garrt-sample -n

# The integer parameters and garrt-fit's limits for them (tools/garrt-fit.cpp), and whether None is allowed.
_INTEGER_LIMITS = {"iterations": (1, _INT_MAX, False), "max_iterations": (1, _INT_MAX, False),
                   "min_iterations": (1, _INT_MAX, True), "chains": (1, 64, False), "seed": (0, _SEED_MAX, False),
                   "initial_clusters": (1, 100000, False), "threads": (1, 1024, True)}
_STRING_PARAMETERS = ("mode", "combine", "orientation_model", "summary", "units")
_PARAMETER_NAMES = ("iterations", "max_iterations", "min_iterations", "chains", "seed", "initial_clusters",
                    "threads", "mode", "combine", "orientation_model", "summary", "units", "moves", "kappa_prior",
                    "min_weight", "singletons", "broad_peels", "progress")


# The values the library takes for the string parameters a density file's settings can give.
_CHOICES = {"mode": ("joint", "position", "orientation"), "combine": ("product", "thesis"),
            "summary": ("binder", "final"), "orientation_model": ("antipodal-vmf", "vmf"),
            "moves": ("split-merge", "split-merge-peel", "gibbs")}


def _parameter_error(name, value):
    """Why ``value`` is not a valid GraspDensity parameter ``name`` (its type, or an integer beyond
    garrt-fit's limits), or None. The values of the strings and numbers are checked by the library."""
    if name in _INTEGER_LIMITS:
        lo, hi, none_ok = _INTEGER_LIMITS[name]
        if value is None and none_ok:
            return None
        if name == "iterations" and isinstance(value, str):
            return None if value == "auto" else f'expected "auto" or an integer, got {value!r}'
        if not _integer(value):
            what = '"auto" or an integer' if name == "iterations" else "an integer or None" if none_ok else "an integer"
            return f"expected {what}, got {value!r}"
        if not lo <= value <= hi:
            alternative = '"auto" or ' if name == "iterations" else "None or " if none_ok else ""
            return f"must be {alternative}an integer in [{lo}, {hi}], got {value!r}"
        return None
    if name in _STRING_PARAMETERS:
        return None if isinstance(value, str) else f"expected a string, got {value!r}"
    if name == "moves":
        return None if value is None or isinstance(value, str) else f"expected a string or None, got {value!r}"
    if name == "kappa_prior":
        if value is None or (not isinstance(value, (str, bytes)) and hasattr(value, "__len__") and len(value) == 2
                             and all(_real(v) for v in value)):
            return None
        return f"expected None or two numbers (a, b), got {value!r}"
    if name == "min_weight":
        if value is None or (isinstance(value, str) and value == "auto") or _real(value):
            return None
        return f'expected "auto", None or a number in [0, 1), got {value!r}'
    if name == "singletons":
        if value is None or isinstance(value, (bool, np.bool_)) or (isinstance(value, str) and value in ("auto", "on", "off")):
            return None
        return f'expected "auto", True (or "on") or False (or "off"), got {value!r}'
    if name == "broad_peels":
        return None if isinstance(value, (bool, np.bool_)) else f"expected True or False, got {value!r}"
    if name == "progress":
        if value is None or isinstance(value, (bool, np.bool_)) or callable(value):
            return None
        return f"expected None, True, False or a callable, got {value!r}"
    return None


class _LocalNotFittedError(ValueError, AttributeError):
    """A GraspDensity used before fit() or load(), where scikit-learn is not installed."""


def not_fitted_error():
    """The exception of a density used before fit() or load(): scikit-learn's NotFittedError when it
    can be imported (so that its check_is_fitted and estimator checks recognise it), else a local
    class with the same bases (ValueError, AttributeError). Looked up on first use: importing
    scikit-learn takes half a second, and it is not a dependency."""
    global _not_fitted
    if _not_fitted is None:
        try:
            from sklearn.exceptions import NotFittedError as _not_fitted
        except ImportError:
            _not_fitted = _LocalNotFittedError
    return _not_fitted


_not_fitted = None


class ConvergenceWarning(UserWarning):
    """A fit stopped at max_iterations (or ran a fixed count) with its chains still disagreeing:
    diagnostics_["converged"] is False (garrt-fit exits 1 in this case under iterations="auto")."""


class GraspDensity:
    """A grasp-affordance density: a Dirichlet-process mixture of 3-D Gaussians (wrist position)
    x von Mises-Fisher distributions on unit quaternions (orientation), fitted by MCMC.

    Parameters are garrt-fit's options (docs/fitting.md): the defaults need no tuning, the
    sampler stops by itself when its chains agree (``iterations="auto"``). ``threads=None`` uses
    every core; the result does not depend on it. ``progress``: None (a line on a terminal),
    False, True, or a callable receiving a dict (iteration, max_iteration, k, k_per_chain,
    log_posterior, rhat, seconds). Ctrl-C stops a fit (KeyboardInterrupt).

    Fitted attributes: ``weights_`` (K,), ``means_`` (K, 3), ``covariances_`` (K, 3, 3),
    ``orientation_means_`` (K, 4) [w, x, y, z], ``kappas_`` (K,), ``n_components_``, ``labels_``
    (the training poses' components, -1 for dropped ones), ``diagnostics_`` (rhat, ess,
    converged, iterations, burn_in, seconds), ``record_`` (the fit record of the density file).
    """

    def __init__(self, mode="joint", combine="product", moves=None, orientation_model="antipodal-vmf",
                 iterations="auto", max_iterations=20000, min_iterations=None, chains=4, seed=1,
                 kappa_prior=None, min_weight="auto", summary="binder", initial_clusters=1, units="cm",
                 threads=None, progress=None, singletons="auto", broad_peels=True):
        self.mode = mode
        self.combine = combine
        self.moves = moves
        self.orientation_model = orientation_model
        self.iterations = iterations
        self.max_iterations = max_iterations
        self.min_iterations = min_iterations
        self.chains = chains
        self.seed = seed
        self.kappa_prior = kappa_prior
        self.min_weight = min_weight
        self.summary = summary
        self.initial_clusters = initial_clusters
        self.units = units
        self.threads = threads
        self.progress = progress
        self.singletons = singletons
        self.broad_peels = broad_peels

    # ---- scikit-learn's estimator protocol (without depending on scikit-learn) ----

    @classmethod
    def _get_param_names(cls):
        sig = inspect.signature(cls.__init__)
        return sorted(p for p in sig.parameters if p != "self")

    def get_params(self, deep=True):
        """The constructor's parameters, as scikit-learn's clone and pipelines use them."""
        return {name: getattr(self, name) for name in self._get_param_names()}

    def set_params(self, **params):
        valid = self._get_param_names()
        for key, value in params.items():
            if key not in valid:
                raise ValueError(f"GraspDensity.set_params: unknown parameter {key!r} (valid: {', '.join(valid)})")
            setattr(self, key, value)
        return self

    def __repr__(self):
        defaults = {k: v.default for k, v in inspect.signature(type(self).__init__).parameters.items() if k != "self"}
        def same(a, b):  # an array parameter compares element-wise: not equal to its default then
            try:
                return bool(a == b)
            except (TypeError, ValueError):
                return False
        changed = [f"{k}={getattr(self, k)!r}" for k in self._get_param_names() if not same(getattr(self, k), defaults[k])]
        return f"GraspDensity({', '.join(changed)})"

    # ---- fitting ----

    def _check_types(self):
        """ValueErrors naming the parameter, as for every bad option (pybind11 said "Unable to cast Python
        instance to C++ type"), with garrt-fit's limits for the integers (it refuses the same values
        with exit 2; iterations=2**31 was clamped to 2**30)."""
        for name in _PARAMETER_NAMES:
            message = _parameter_error(name, getattr(self, name))
            if message is not None:
                raise ValueError(f"GraspDensity: {name}: {message}")

    def _options(self):
        self._check_types()
        opts = {"mode": self.mode, "combine": self.combine, "moves": self.moves,
                "orientation_model": self.orientation_model, "iterations": self.iterations,
                "max_iterations": self.max_iterations, "min_iterations": self.min_iterations,
                "chains": self.chains, "seed": self.seed,
                "min_weight": None if self.min_weight in (None, "auto") else self.min_weight,
                "summary": self.summary, "initial_clusters": self.initial_clusters,
                "singletons": _singletons_name(self.singletons),
                "broad_peels": self.broad_peels,
                "threads": self.threads if self.threads is not None else (os.cpu_count() or 1)}
        if self.kappa_prior is not None:
            opts["kappa_prior"] = list(self.kappa_prior)
        return opts

    def fit(self, X=None, y=None, *, positions=None, quaternions=None):
        """Fits the density to poses: X (n, 7) = x, y, z, qw, qx, qy, qz, or positions (n, 3) and
        quaternions (n, 4). Quaternions within 1e-3 of unit length are normalised. ``y`` is ignored."""
        p, q = _split(X, positions, quaternions, "GraspDensity.fit")
        opts = self._options()  # checks the parameters, progress included, before a progress line starts
        callback = fit_progress(self.progress)
        try:
            out = _garrt.fit(p, q, opts, self.units, callback)
        finally:
            end_line(callback, self.progress)
        self._set_fitted(out["mixture"], json.loads(out["record"]))
        self.labels_ = out["labels"]
        if not out["converged"]:
            rhat, ess = self.diagnostics_.get("rhat", {}), self.diagnostics_.get("ess", {})
            settings = self.record_.get("settings", {})
            warnings.warn(f"GraspDensity.fit: not converged after {out['iterations']} iterations per chain "
                          f"(needs split R-hat < {settings.get('rhat_target')} and bulk ESS >= "
                          f"{settings.get('min_ess')} of each; R-hat: "
                          f"{', '.join(f'{k} {v:.3f}' for k, v in rhat.items())}; ESS: "
                          f"{', '.join(f'{k} {v:.0f}' for k, v in ess.items())}); raise max_iterations "
                          f"or check diagnostics_", ConvergenceWarning, stacklevel=2)
        return self

    def fit_predict(self, X=None, y=None, **kwargs):
        """Fits, then returns the training poses' components (``labels_``)."""
        return self.fit(X, y, **kwargs).labels_

    def _set_fitted(self, mixture, record):
        self.mixture_ = mixture
        self.record_ = record
        self.weights_ = mixture.weights
        self.means_ = mixture.means
        self.covariances_ = mixture.covariances
        self.orientation_means_ = mixture.orientation_means
        self.kappas_ = mixture.kappas
        self.n_components_ = mixture.size
        self.units_ = mixture.units
        diag = record.get("diagnostics") if isinstance(record, dict) else None
        diag = dict(diag) if isinstance(diag, dict) else {}
        if isinstance(record, dict):
            diag["iterations"] = record.get("iterations_per_chain")
            diag["burn_in"] = record.get("burn_in")
            diag["seconds"] = record.get("wall_time_s")
        self.diagnostics_ = diag

    def _check_fitted(self, what):
        if not hasattr(self, "mixture_"):
            raise not_fitted_error()(f"GraspDensity.{what}: this density is not fitted yet; call fit() or load() first")

    # ---- using the fitted density ----

    def predict_proba(self, X=None, *, positions=None, quaternions=None):
        """(n, K) membership probabilities p(component j | pose) of any poses under the fitted mixture."""
        self._check_fitted("predict_proba")
        return self.mixture_.membership(*_split(X, positions, quaternions, "GraspDensity.predict_proba"))

    def predict(self, X=None, *, positions=None, quaternions=None):
        """The most probable component of each pose (argmax of predict_proba)."""
        return np.argmax(self.predict_proba(X, positions=positions, quaternions=quaternions), axis=1)

    def score_samples(self, X=None, *, positions=None, quaternions=None):
        """log f(pose) of each pose under the fitted mixture."""
        self._check_fitted("score_samples")
        return self.mixture_.log_pdf(*_split(X, positions, quaternions, "GraspDensity.score_samples"))

    def score(self, X=None, y=None, *, positions=None, quaternions=None):
        """Mean log-density of the poses."""
        return float(np.mean(self.score_samples(X, positions=positions, quaternions=quaternions)))

    def sample(self, n_samples=1, truncate=False, seed=None, sigma=3.0, orientation_mass=0.997, threads=None):
        """Draws poses: (X (n, 7), components (n,)). ``truncate`` keeps draws inside each component's
        ``sigma`` ellipsoid and ``orientation_mass`` cone (docs/sampling.md). The same seed gives the
        same poses as garrt-sample, whatever ``threads``."""
        self._check_fitted("sample")
        seed = self.seed if seed is None else seed
        threads = threads if threads is not None else min(os.cpu_count() or 1, 1024)
        # garrt-sample's limits (tools/garrt-sample.cpp): -n up to 2^40, --seed up to 2^64 - 1,
        # --threads up to 1024 (seed=2**64 was pybind11's TypeError, n_samples=2**63 "vector::reserve").
        for name, value, hi in (("n_samples", n_samples, _MAX_SAMPLES), ("seed", seed, _SEED_MAX)):
            if not _integer(value) or not 0 <= value <= hi:
                raise ValueError(f"GraspDensity.sample: {name} must be an integer in [0, {hi}], got {value!r}")
        if not _integer(threads) or not 1 <= threads <= 1024:
            raise ValueError(f"GraspDensity.sample: threads must be None or an integer in [1, 1024], got {threads!r}")
        if not isinstance(truncate, (bool, np.bool_)):
            raise ValueError(f"GraspDensity.sample: truncate must be True or False, got {truncate!r}")
        for name, value in (("sigma", sigma), ("orientation_mass", orientation_mass)):
            if not _real(value):
                raise ValueError(f"GraspDensity.sample: {name} must be a number, got {value!r}")
        X, comp, _ = self.mixture_.sample(int(n_samples), int(seed), bool(truncate), float(sigma),
                                          float(orientation_mass), int(threads))
        return X, comp

    # ---- pickling (joblib, copy.deepcopy): the mixture travels as its density JSON, exactly ----

    def __getstate__(self):
        state = self.__dict__.copy()
        if "mixture_" in state:
            state["mixture_"] = self.to_json()
        return state

    def __setstate__(self, state):
        text = state.get("mixture_")
        self.__dict__.update(state)
        if isinstance(text, str):
            mixture, record = _garrt.parse_density(text, "<pickle>")
            self._set_fitted(mixture, json.loads(record))

    # ---- files ----

    def to_json(self):
        """The density JSON text (docs/formats.md), as garrt-fit writes it."""
        self._check_fitted("to_json")
        return self.mixture_.to_json(json.dumps(self.record_))

    def save(self, path):
        """Writes the density JSON (atomically), readable by garrt-sample, garrt-plan and load()."""
        self._check_fitted("save")
        self.mixture_.write(os.fspath(path), json.dumps(self.record_))
        return self

    @classmethod
    def load(cls, path):
        """A fitted GraspDensity from a density JSON file (garrt-fit's or a hand-written spec)."""
        mixture, record = _garrt.read_density(os.fspath(path))
        return cls._from_parts(mixture, json.loads(record))

    @classmethod
    def from_json(cls, text, source="<string>"):
        mixture, record = _garrt.parse_density(text, source)
        return cls._from_parts(mixture, json.loads(record))

    @classmethod
    def _from_parts(cls, mixture, record):
        # The fit record is free-form (docs/formats.md) and kept as read; its settings give the
        # parameters (get_params) only where they are well-formed, the others keep their defaults.
        settings = record.get("settings") if isinstance(record, dict) else None
        settings = settings if isinstance(settings, dict) else {}
        keys = ("mode", "combine", "moves", "orientation_model", "iterations", "max_iterations", "chains",
                "min_weight", "summary", "initial_clusters", "kappa_prior", "singletons", "broad_peels")
        known = {}
        for k in keys:
            if k not in settings:
                continue
            v = tuple(settings[k]) if k == "kappa_prior" and isinstance(settings[k], list) else settings[k]
            if _parameter_error(k, v) is None and (k not in _CHOICES or v in _CHOICES[k]):
                known[k] = v
        if isinstance(record, dict) and _parameter_error("seed", record.get("seed")) is None:
            known["seed"] = record["seed"]
        d = cls(**known)
        d.units = mixture.units
        d._set_fitted(mixture, record)
        return d
