#!/usr/bin/python3
"""Acceptance probability of the thesis's orientation truncation test (§4.2) against the one
GARRT uses. Prints the table quoted in docs/sampling.md.

The thesis keeps a vMF draw q only if its distance to the mean m is below 1/(3κ). Even the most
lenient reading of that test, the 4-vector angle θ = acos(mᵀq) < 1/(3κ) alone, keeps a fraction
P(θ < 1/(3κ)) of the draws. On S³ the angle has density ∝ e^{κ cos θ} sin² θ on [0, π].
GARRT instead keeps θ below the 99.7 % quantile of that law.
"""
import numpy as np
from scipy import integrate, optimize


def cdf(kappa, theta):
    f = lambda t: np.exp(kappa * (np.cos(t) - 1.0)) * np.sin(t) ** 2
    hi = min(np.pi, 40.0 / np.sqrt(kappa))
    total = integrate.quad(f, 0.0, hi, limit=200, epsabs=0, epsrel=1e-12)[0]
    return integrate.quad(f, 0.0, min(theta, hi), limit=200, epsabs=0, epsrel=1e-12)[0] / total


print("| κ | thesis bound 1/(3κ) (deg) | draws kept by the thesis test | GARRT 99.7 % angle (deg) |")
print("|---|---|---|---|")
for kappa in [10, 50, 200, 1000, 10000]:
    eps = 1.0 / (3.0 * kappa)
    kept = cdf(kappa, eps)
    q = optimize.brentq(lambda t: cdf(kappa, t) - 0.997, 1e-9, np.pi)
    print("| %g | %.4f | %.2e | %.2f |" % (kappa, np.degrees(eps), kept, np.degrees(q)))
