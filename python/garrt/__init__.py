"""GARRT from Python: grasp-affordance densities, reach-to-grasp planning, stroke analysis.

    import garrt
    d = garrt.GraspDensity(seed=1).fit(X)          # X: (n, 7) = x, y, z, qw, qx, qy, qz
    d.predict_proba(X_new); d.score_samples(X_new); d.sample(1000)
    d.save("density.json")                          # the file garrt-plan reads
    scene = garrt.Scene.load("data/scenes/env1.yaml")
    result = scene.plan(d, runs=20, seed=1)

The numbers come from the C++ library (the module garrt._garrt); errors carry its messages:
ValueError for bad input (naming the argument, row or field), TypeError for an argument of the
wrong type (naming it and the type given), OSError for files,
garrt.NumericalError when a computation fails in floating point.
"""

from . import _garrt
from ._version import __version__
from ._density import ConvergenceWarning, GraspDensity, Mixture, not_fitted_error as _not_fitted_error
from ._scene import PlanResult, Robot, Run, Scene
from . import motion

NumericalError = _garrt.NumericalError

__all__ = ["__version__", "GraspDensity", "ConvergenceWarning", "NotFittedError", "Scene", "Robot", "PlanResult", "Run", "Mixture", "NumericalError", "motion"]


def __getattr__(name):
    # garrt.NotFittedError: scikit-learn's when it can be imported, looked up on first use.
    if name == "NotFittedError":
        return _not_fitted_error()
    raise AttributeError(f"module 'garrt' has no attribute {name!r}")
