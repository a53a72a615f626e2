"""GraspDensity: the Dirichlet-process Gaussian x vMF fit in scikit-learn's vocabulary."""

import inspect
import os
import warnings

import numpy as np

from . import _garrt
from ._args import floats as _floats, output_path as _output_path, path as _path, reading as _reading, wrong_type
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


def _utf8(text):
    """Whether a str can be recorded in a JSON file (a name from os.listdir may hold lone surrogates)."""
    try:
        text.encode("utf-8")
        return True
    except UnicodeEncodeError:
        return False


def _real(v):
    """A real number, not a bool."""
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def _number(v, digits):
    """A diagnostic for a message: None (the record's null, an R-hat of +inf when the chains are each
    constant but differ) as "not finite"."""
    return "not finite" if v is None else f"{v:.{digits}f}"


def _split(X, positions, quaternions, what):
    """(n, 3) positions and (n, 4) quaternions from X (n, 7) or the two arrays given separately."""
    if X is not None:
        if positions is not None or quaternions is not None:
            raise ValueError(f"{what}: give X or positions and quaternions, not both")
        X = _floats(X, f"{what}: X")
        if X.ndim != 2 or X.shape[1] != 7:
            raise ValueError(f"{what}: X: expected an array of shape (n, 7) = x, y, z, qw, qx, qy, qz, "
                             f"got shape {X.shape}")
        return X, None  # read in place when C-contiguous
    if positions is None or quaternions is None:
        raise ValueError(f"{what}: give X (n, 7) or both positions (n, 3) and quaternions (n, 4)")
    return _floats(positions, f"{what}: positions"), _floats(quaternions, f"{what}: quaternions")



_INT_MAX = 2**31 - 1  # garrt-fit reads the iteration counts as int
_SEED_MAX = 2**64 - 1
_MAX_SAMPLES = 2**40  # garrt-sample -n

# The integer parameters and garrt-fit's limits for them (tools/garrt-fit.cpp), and whether None is allowed.
_INTEGER_LIMITS = {"iterations": (1, _INT_MAX, False), "max_iterations": (1, _INT_MAX, False),
                   "min_iterations": (1, _INT_MAX, True), "chains": (1, 64, False), "seed": (0, _SEED_MAX, False),
                   "initial_clusters": (1, 100000, False), "threads": (1, 1024, True)}
_STRING_PARAMETERS = ("mode", "combine", "orientation_model", "mean_prior", "summary", "units")
_PARAMETER_NAMES = ("iterations", "max_iterations", "min_iterations", "chains", "seed", "initial_clusters",
                    "threads", "mode", "combine", "orientation_model", "mean_prior", "summary", "units", "moves",
                    "kappa_prior",
                    "min_weight", "singletons", "broad_peels", "progress")


# The values the library takes for the string parameters a density file's settings can give.
_CHOICES = {"mode": ("joint", "position", "orientation"), "combine": ("product", "thesis"),
            "summary": ("binder", "final"), "orientation_model": ("antipodal-vmf", "vmf"),
            "mean_prior": ("uniform", "data"),
            "moves": ("split-merge", "split-merge-peel", "gibbs")}


def _parameter_error(name, value):
    """Why ``value`` is not a valid GraspDensity parameter ``name``, or None: a TypeError for a value of
    the wrong type, a ValueError for an integer beyond garrt-fit's limits, a string that is not one of
    the parameter's words or a kappa_prior that is not a pair. Their messages follow "NAME: ". The
    values of the other strings and numbers are checked by the library."""
    if name in _INTEGER_LIMITS:
        return _integer_error(name, value)
    if name in _STRING_PARAMETERS:
        if not isinstance(value, str):
            return wrong_type(name, "a string", value)
        return None if _utf8(value) else ValueError(f"{name}: not valid UTF-8 text: {value!r}")
    if name == "moves":
        return None if value is None or isinstance(value, str) else wrong_type(name, "a string or None", value)
    if name == "kappa_prior":
        return _kappa_prior_error(value)
    if name == "min_weight":
        if value is None or _real(value):
            return None
        if isinstance(value, str):
            return None if value == "auto" else ValueError(f'{name}: expected "auto", None or a number in [0, 1), '
                                                           f'got {value!r}')
        return wrong_type(name, '"auto", None or a number in [0, 1)', value)
    if name == "singletons":
        expected = '"auto", True (or "on") or False (or "off")'
        if value is None or isinstance(value, (bool, np.bool_)):
            return None
        if isinstance(value, str):
            return None if value in ("auto", "on", "off") else ValueError(f"{name}: expected {expected}, got {value!r}")
        return wrong_type(name, expected, value)
    if name == "broad_peels":
        return None if isinstance(value, (bool, np.bool_)) else wrong_type(name, "True or False", value)
    if name == "progress":
        if value is None or isinstance(value, (bool, np.bool_)) or callable(value):
            return None
        return wrong_type(name, "None, True, False or a callable", value)
    return None


def _integer_error(name, value):
    """The error of an integer parameter (garrt-fit's limits), or None."""
    lo, hi, none_ok = _INTEGER_LIMITS[name]
    if value is None and none_ok:
        return None
    if name == "iterations" and isinstance(value, str):
        return None if value == "auto" else ValueError(f'{name}: expected "auto" or an integer, got {value!r}')
    alternative = '"auto" or ' if name == "iterations" else "None or " if none_ok else ""
    if not _integer(value):
        return wrong_type(name, f"{alternative}an integer", value)
    if not lo <= value <= hi:
        return ValueError(f"{name}: must be {alternative}an integer in [{lo}, {hi}], got {value!r}")
    return None


def _kappa_prior_error(value):
    """The error of a kappa_prior: None or a pair of numbers a, b (their values are the library's)."""
    if value is None:
        return None
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or not all(_real(v) for v in value):
        return wrong_type("kappa_prior", "None or two numbers (a, b)", value)
    if len(value) != 2:
        return ValueError(f"kappa_prior: expected None or two numbers (a, b), got {len(value)}: {value!r}")
    return None


def _float(value, where):
    """A real number as a float: an int beyond one (10**400) is a ValueError (it was numpy's "ufunc
    'isfinite' not supported"); 2**64 is 1.8e19, as garrt-sample reads it."""
    if not _real(value):
        raise wrong_type(where, "a number", value)
    try:
        return float(value)
    except OverflowError:
        raise ValueError(f"{where}: must be a finite number, got an integer beyond the range of a float") from None


def _checked_sample(native, where, count_name, n, seed, truncate, sigma, orientation_mass, threads):
    """native.sample(...) after the checks of garrt-sample's limits (tools/garrt-sample.cpp): -n up to
    2^40, --seed up to 2^64 - 1, --threads up to 1024, None for every core (seed=2**64 was pybind11's
    TypeError, n=2**63 "vector::reserve"). Messages start with "WHERE: NAME"."""
    threads = threads if threads is not None else min(os.cpu_count() or 1, 1024)
    for name, value, lo, hi in ((count_name, n, 0, _MAX_SAMPLES), ("seed", seed, 0, _SEED_MAX),
                                ("threads", threads, 1, 1024)):
        expected = "None or an integer" if name == "threads" else "an integer"
        if not _integer(value):
            raise wrong_type(f"{where}: {name}", expected, value)
        if not lo <= value <= hi:
            raise ValueError(f"{where}: {name} must be {expected} in [{lo}, {hi}], got {value!r}")
    if not isinstance(truncate, (bool, np.bool_)):
        raise wrong_type(f"{where}: truncate", "True or False", truncate)
    sigma = _float(sigma, f"{where}: sigma")
    orientation_mass = _float(orientation_mass, f"{where}: orientation_mass")
    # The truncation's domain, checked here: it was the library's "TruncatedSampler: sigma must be > 0", untruncated too.
    if not (np.isfinite(sigma) and sigma > 0):
        raise ValueError(f"{where}: sigma must be a finite number > 0, got {sigma!r}")
    if not 0 < orientation_mass < 1:
        raise ValueError(f"{where}: orientation_mass must be in (0, 1), got {orientation_mass!r}")
    try:
        return native.sample(int(n), int(seed), bool(truncate), float(sigma), float(orientation_mass), int(threads))
    except MemoryError:  # it said only "std::bad_alloc"
        raise MemoryError(f"{where}: not enough memory for {count_name}={n} poses (their (n, 7) array alone is "
                          f"{n * 56 / 2**30:.3g} GiB)") from None


def _poses(positions, quaternions, where):
    """The pose arrays of Mixture.log_pdf and membership: positions (n, 7), or (n, 3) with quaternions (n, 4)."""
    p = _floats(positions, f"{where}: positions")
    q = None if quaternions is None else _floats(quaternions, f"{where}: quaternions")
    want = 7 if q is None else 3  # the library's own message named an "X" the caller never passed
    if p.ndim != 2 or p.shape[1] != want:
        raise ValueError(f"{where}: positions: expected an array of shape (n, {want}), got shape {p.shape}")
    if q is not None and (q.ndim != 2 or q.shape != (p.shape[0], 4)):
        raise ValueError(f"{where}: quaternions: expected an array of shape ({p.shape[0]}, 4), got shape {q.shape}")
    return p, q


def _read_only(a):
    """A copy of the mixture's parameters, read-only: edits to it changed nothing the density computes."""
    a.flags.writeable = False
    return a


class Mixture:
    """A Gaussian x vMF mixture over wrist poses (garrt::density::Mixture): a fitted GraspDensity's
    ``mixture_``, or one made from its parameters — ``weights`` (K,), ``means`` (K, 3),
    ``covariances`` (K, 3, 3), ``orientation_means`` (K, 4) [w, x, y, z], ``kappas`` (K,), and the
    strings ``orientation_model`` ("antipodal-vmf" or "vmf"), ``units`` and ``frame``. An argument of
    the wrong type is a TypeError naming it, a wrong value a ValueError (the library's message)."""

    def __init__(self, weights, means, covariances, orientation_means, kappas, orientation_model="antipodal-vmf",
                 units="cm", frame="object"):
        arrays = [_floats(v, f"Mixture: {name}") for name, v in (
            ("weights", weights), ("means", means), ("covariances", covariances),
            ("orientation_means", orientation_means), ("kappas", kappas))]
        for name, value in (("orientation_model", orientation_model), ("units", units), ("frame", frame)):
            if not isinstance(value, str):
                raise wrong_type(f"Mixture: {name}", "a string", value)
            if not _utf8(value):  # was pybind11's "incompatible constructor arguments"
                raise ValueError(f"Mixture: {name}: not valid UTF-8 text: {value!r}")
        self._native = _garrt.Mixture(*arrays, orientation_model, units, frame)

    @classmethod
    def _of(cls, native):
        """The Mixture of a garrt._garrt.Mixture the library made (a fit, a density file)."""
        m = cls.__new__(cls)
        m._native = native
        return m

    size = property(lambda self: self._native.size, doc="The number of components K.")
    weights = property(lambda self: _read_only(self._native.weights),
                       doc="(K,) component weights, summing to 1 (a read-only copy).")
    means = property(lambda self: _read_only(self._native.means),
                     doc="(K, 3) means of the position Gaussians, in ``units`` (a read-only copy).")
    covariances = property(lambda self: _read_only(self._native.covariances),
                           doc="(K, 3, 3) covariances of the position Gaussians (a read-only copy).")
    orientation_means = property(lambda self: _read_only(self._native.orientation_means),
                                 doc="(K, 4) mean orientations, unit quaternions [w, x, y, z] (a read-only copy).")
    kappas = property(lambda self: _read_only(self._native.kappas),
                      doc="(K,) concentrations of the orientation vMFs (a read-only copy).")
    orientation_model = property(lambda self: self._native.orientation_model,
                                 doc='"antipodal-vmf" (q and -q the same orientation) or "vmf".')
    units = property(lambda self: self._native.units, doc='The length unit of the positions ("cm", "m", "mm").')
    frame = property(lambda self: self._native.frame, doc='The frame of the poses ("object").')

    def log_pdf(self, positions, quaternions=None):
        """log f(pose) of each pose: positions (n, 7) = x, y, z, qw, qx, qy, qz, or positions (n, 3)
        and quaternions (n, 4)."""
        return self._native.log_pdf(*_poses(positions, quaternions, "Mixture.log_pdf"))

    def membership(self, positions, quaternions=None):
        """(n, K) probabilities p(component j | pose), the poses as for log_pdf."""
        return self._native.membership(*_poses(positions, quaternions, "Mixture.membership"))

    def sample(self, n, seed=1, truncate=False, sigma=3.0, orientation_mass=0.997, threads=None):
        """n poses drawn as garrt-sample draws them: (X (n, 7), components (n,), proposals)."""
        return _checked_sample(self._native, "Mixture.sample", "n", n, seed, truncate, sigma, orientation_mass, threads)

    def to_json(self, fit=None):
        """The density JSON text (docs/formats.md), with ``fit`` (any JSON value) as its fit record."""
        return self._native.to_json({} if fit is None else fit, "Mixture.to_json: fit")

    def write(self, path, fit=None):
        """Writes the density JSON (atomically), as garrt-fit does."""
        self._native.write(_output_path(path, "Mixture.write: path"), {} if fit is None else fit, "Mixture.write: fit")

    def __repr__(self):
        return f"Mixture({self.size} components, {self.orientation_model}, units={self.units!r}, frame={self.frame!r})"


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
                 threads=None, progress=None, singletons="auto", broad_peels=True, mean_prior="uniform"):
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
        self.mean_prior = mean_prior

    # ---- scikit-learn's estimator protocol (without depending on scikit-learn) ----

    @classmethod
    def _get_param_names(cls):
        sig = inspect.signature(cls.__init__)
        return sorted(p for p in sig.parameters if p != "self")

    def get_params(self, deep=True):
        """The constructor's parameters, as scikit-learn's clone and pipelines use them."""
        return {name: getattr(self, name) for name in self._get_param_names()}

    def set_params(self, **params):
        """Sets parameters by name (scikit-learn's protocol): stored as given, checked by ``fit``; an
        unknown name is a ValueError. Returns the estimator."""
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
        """A TypeError naming the parameter for a value of the wrong type (pybind11 said "Unable to cast
        Python instance to C++ type"), a ValueError beyond garrt-fit's limits for the integers (it
        refuses the same values with exit 2; iterations=2**31 was clamped to 2**30)."""
        for name in _PARAMETER_NAMES:
            error = _parameter_error(name, getattr(self, name))
            if error is not None:
                raise type(error)(f"GraspDensity: {error}")

    def _options(self):
        self._check_types()
        opts = {"mode": self.mode, "combine": self.combine, "moves": self.moves,
                "orientation_model": self.orientation_model, "iterations": self.iterations,
                "max_iterations": self.max_iterations, "min_iterations": self.min_iterations,
                "chains": self.chains, "seed": self.seed,
                "min_weight": None if self.min_weight in (None, "auto") else self.min_weight,
                "summary": self.summary, "initial_clusters": self.initial_clusters,
                "singletons": _singletons_name(self.singletons),
                "broad_peels": self.broad_peels, "mean_prior": self.mean_prior,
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
        self._set_fitted(out["mixture"], out["record"])
        self.labels_ = out["labels"]
        if not out["converged"]:
            rhat, ess = self.diagnostics_.get("rhat", {}), self.diagnostics_.get("ess", {})
            settings = self.record_.get("settings", {})
            warnings.warn(f"GraspDensity.fit: not converged after {out['iterations']} iterations per chain "
                          f"(needs split R-hat < {settings.get('rhat_target')} and bulk ESS >= "
                          f"{settings.get('min_ess')} of each; R-hat: "
                          f"{', '.join(f'{k} {_number(v, 3)}' for k, v in rhat.items())}; ESS: "
                          f"{', '.join(f'{k} {_number(v, 0)}' for k, v in ess.items())}); raise max_iterations "
                          f"or check diagnostics_", ConvergenceWarning, stacklevel=2)
        return self

    def fit_predict(self, X=None, y=None, **kwargs):
        """Fits, then returns the training poses' components (``labels_``)."""
        return self.fit(X, y, **kwargs).labels_

    def _set_fitted(self, mixture, record):
        self.mixture_ = mixture if isinstance(mixture, Mixture) else Mixture._of(mixture)
        self.record_ = record
        mixture = self.mixture_  # its arrays are read-only copies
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

    def _check_fitted(self, what, where=None):
        """NotFittedError "GraspDensity.WHAT: ..." (or "WHERE: ...", the argument of another function) before fit or load."""
        if not hasattr(self, "mixture_"):
            raise not_fitted_error()(f"{where or 'GraspDensity.' + what}: this density is not fitted yet; "
                                     f"call fit() or load() first")

    # ---- using the fitted density ----

    def predict_proba(self, X=None, *, positions=None, quaternions=None):
        """(n, K) membership probabilities p(component j | pose) of any poses under the fitted mixture's
        joint density (garrt-predict's), whatever the fit's mode and combine: labels_ is the fit's
        summary partition, which can differ on the training poses (docs/python.md)."""
        self._check_fitted("predict_proba")
        where = "GraspDensity.predict_proba"  # not Mixture.membership's name in messages
        return self.mixture_._native.membership(*_poses(*_split(X, positions, quaternions, where), where))

    def predict(self, X=None, *, positions=None, quaternions=None):
        """The most probable component of each pose (argmax of predict_proba)."""
        self._check_fitted("predict")
        return np.argmax(self.predict_proba(X, positions=positions, quaternions=quaternions), axis=1)

    def score_samples(self, X=None, *, positions=None, quaternions=None):
        """log f(pose) of each pose under the fitted mixture."""
        self._check_fitted("score_samples")
        where = "GraspDensity.score_samples"  # not Mixture.log_pdf's name in messages
        return self.mixture_._native.log_pdf(*_poses(*_split(X, positions, quaternions, where), where))

    def score(self, X=None, y=None, *, positions=None, quaternions=None):
        """Mean log-density of the poses (a ValueError for none: the mean of nothing was NaN)."""
        self._check_fitted("score")
        scores = self.score_samples(X, positions=positions, quaternions=quaternions)
        if scores.size == 0:
            raise ValueError("GraspDensity.score: no poses (the mean log-density of none is undefined)")
        return float(np.mean(scores))

    def sample(self, n_samples=1, truncate=False, seed=None, sigma=3.0, orientation_mass=0.997, threads=None):
        """Draws poses: (X (n, 7), components (n,)). ``truncate`` keeps draws inside each component's
        ``sigma`` ellipsoid and ``orientation_mass`` cone (docs/sampling.md). The same seed gives the
        same poses as garrt-sample, whatever ``threads``."""
        self._check_fitted("sample")
        seed = self.seed if seed is None else seed
        X, comp, _ = _checked_sample(self.mixture_._native, "GraspDensity.sample", "n_samples", n_samples, seed,
                                     truncate, sigma, orientation_mass, threads)
        return X, comp

    # ---- pickling (joblib, copy.deepcopy): the mixture travels as its density JSON, exactly ----

    def __getstate__(self):
        state = self.__dict__.copy()
        if "mixture_" in state:
            state["mixture_"] = self.to_json()
            # In the JSON: a record nested ~1000 deep, as density files may be, overflowed pickle's recursion.
            state.pop("record_", None)
            state.pop("diagnostics_", None)
        return state

    def __setstate__(self, state):
        text = state.get("mixture_")
        self.__dict__.update(state)
        if isinstance(text, str):
            self._set_fitted(*_garrt.parse_density(text, "<pickle>"))

    # ---- files ----

    def to_json(self):
        """The density JSON text (docs/formats.md), as garrt-fit writes it."""
        self._check_fitted("to_json")
        return self.mixture_._native.to_json(self.record_, "record_")

    def save(self, path):
        """Writes the density JSON (atomically), readable by garrt-sample, garrt-plan and load()."""
        self._check_fitted("save")
        self.mixture_._native.write(_output_path(path, "GraspDensity.save: path"), self.record_, "record_")
        return self

    @classmethod
    def load(cls, path):
        """A fitted GraspDensity from a density JSON file (garrt-fit's or a hand-written spec)."""
        name = _path(path, "GraspDensity.load: path")
        return cls._from_parts(*_reading(lambda: _garrt.read_density(name), path))

    @classmethod
    def from_json(cls, text, source="<string>"):
        """A fitted GraspDensity from density JSON text, as ``load`` reads a file; ``source`` names the
        text in messages."""
        if not isinstance(text, (str, bytes)):
            raise wrong_type("GraspDensity.from_json: text", "a str", text)
        return cls._from_parts(*_garrt.parse_density(text, _path(source, "GraspDensity.from_json: source")))

    @classmethod
    def _from_parts(cls, mixture, record):
        # The fit record is free-form (docs/formats.md) and kept as read; its settings give the
        # parameters (get_params) only where they are well-formed, the others keep their defaults.
        settings = record.get("settings") if isinstance(record, dict) else None
        settings = settings if isinstance(settings, dict) else {}
        keys = ("mode", "combine", "moves", "iterations", "max_iterations", "min_iterations", "chains",
                "min_weight", "summary", "initial_clusters", "kappa_prior", "singletons", "broad_peels",
                "mean_prior")
        # garrt-fit's record (a well-formed kappa_prior) without mean_prior is of a fit before
        # 2026-12-25, under the thesis's prior of the mean orientations.
        kp = settings.get("kappa_prior")
        old_fit = isinstance(kp, list) and _kappa_prior_error(tuple(kp)) is None and "mean_prior" not in settings
        known = {"mean_prior": "data"} if old_fit else {}
        for k in keys:
            if k not in settings:
                continue
            v = tuple(settings[k]) if k == "kappa_prior" and isinstance(settings[k], list) else settings[k]
            if _parameter_error(k, v) is None and (k not in _CHOICES or v in _CHOICES[k]):
                known[k] = v
        if isinstance(record, dict) and _parameter_error("seed", record.get("seed")) is None:
            known["seed"] = record["seed"]
        d = cls(**known)
        # As the units: the mixture's own, also for a hand-written spec without settings.
        d.units = mixture.units
        d.orientation_model = mixture.orientation_model
        d._set_fitted(mixture, record)
        return d
