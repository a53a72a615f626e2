"""Progress lines on a terminal, in the style of the command-line tools."""

import sys


def _interactive():
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


def fit_progress(progress):
    """The callback for a fit: the user's callable, a terminal line (None on a terminal, True), or nothing."""
    if callable(progress):
        return progress
    if progress is False or (progress is None and not _interactive()):
        return None

    def line(p):
        eta = p["seconds"] / p["iteration"] * (p["max_iteration"] - p["iteration"])
        rhat = "-" if p["rhat"] != p["rhat"] else "%.3f" % p["rhat"]
        ks = ",".join(str(k) for k in p["k_per_chain"])
        sys.stderr.write("\rgarrt: iteration %d/%d  K=%s  R-hat %s  %.0fs, at most %.0fs to go "
                         % (p["iteration"], p["max_iteration"], ks, rhat, p["seconds"], eta))
        sys.stderr.flush()
    return line


def plan_progress(progress):
    """The callback for a batch of plans: called with (done, total)."""
    if callable(progress):
        return progress
    if progress is False or (progress is None and not _interactive()):
        return None

    def line(p):
        done, total = p
        sys.stderr.write("\rgarrt: run %d/%d " % (done, total))
        sys.stderr.flush()
    return line


def end_line(callback, progress):
    """Ends a terminal progress line (not a user's callable)."""
    if callback is not None and not callable(progress):
        sys.stderr.write("\n")
