#!/usr/bin/python3
"""Writes the four synthetic data-set specifications of the thesis (Duani 2017, Appendix 1,
Tables A.1-A.4) as garrt density JSON files in this directory.

These are the generating models of the thesis's synthetic validation data, transcribed from its
tables: weights 0.33 each (renormalised to 1/3 on read), covariances as printed ("S" in the
tables), concentrations and mean quaternions [w, x, y, z] as printed (normalised on read; e.g.
[0, 0.707, 0.707, 0] has length 0.99985). Units: cm. The thesis drew its orientations from a plain
vMF, hence "orientation_model": "vmf".

Run:  /usr/bin/python3 data/synthetic/make_specs.py
"""
import json
import os

COV1 = [[1, 0.1, 0.1], [0.1, 1, 0.1], [0.1, 0.1, 1]]
COV3 = [[3, 0.1, 0.1], [0.1, 3, 0.1], [0.1, 0.1, 3]]

SETS = {
    "validation": ("Table A.1: total separation (validation set)",
                   [[200, 200, 200], [100, 100, 100], [1, 1, 1]], COV1, 200,
                   [[0, 0.707, 0.707, 0], [0, 1, 0, 0], [0, 0, 0.707, 0.707]]),
    "op": ("Table A.2: overlap in position (OP)",
           [[0, 0, 0], [3, 3, 3], [6, 6, 6]], COV3, 200,
           [[0.462, 0.191, -0.845, -0.191], [0.733, 0.462, -0.191, 0.462], [0.854, 0.354, 0.354, -0.1460]]),
    "oo": ("Table A.3: overlap in orientation (OO)",
           [[1, 1, 1], [10, 10, 10], [20, 20, 20]], COV1, 50,
           [[0.707, -0.707, 0, 0], [0, -1, 0, 0], [0.854, 0.354, -0.354, 0.146]]),
    "opo": ("Table A.4: overlap in position and orientation (OPO)",
            [[0, 0, 0], [3, 3, 3], [6, 6, 6]], COV3, 50,
            [[0.707, -0.707, 0, 0], [0, -1, 0, 0], [0.854, 0.354, -0.354, 0.146]]),
}

here = os.path.dirname(os.path.abspath(__file__))
for name, (title, means, cov, kappa, quats) in SETS.items():
    doc = {
        "format": "garrt-density",
        "version": 1,
        "description": "SYNTHETIC generating model, not a fit: R. Duani (2017) thesis, Appendix 1, " + title
                       + ". Written by data/synthetic/make_specs.py.",
        "units": "cm",
        "frame": "object",
        "orientation_model": "vmf",
        "components": [
            {"weight": 0.33,
             "position": {"mean": m, "covariance": cov},
             "orientation": {"mean": q, "kappa": kappa}}
            for m, q in zip(means, quats)
        ],
    }
    with open(os.path.join(here, name + ".json"), "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    print("wrote", name + ".json")
