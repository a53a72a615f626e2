"""From a graspability map to a planned grasp, in Python: CSV -> fit -> sample -> plan -> figure.

    PYTHONPATH=build/python python3 examples/python/plan_a_grasp.py [output-dir]

Fits a grasp-affordance density to the mug's good grasps (quality >= 0.7), draws 1,000 wrist
poses from it, plans 5 reach-to-grasp motions in scene env1 with GA-RRT, and draws the draws and
the planned grasps (PNG). Run by tests/python/test_example.py.
"""

import pathlib
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import garrt

root = pathlib.Path(__file__).resolve().parents[2]
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

# 1. The map: x, y, z (cm, mug frame), qw, qx, qy, qz, quality, type.
names = np.genfromtxt(root / "data/objects/mug/graspmap.csv", delimiter=",", comments="#", max_rows=1, dtype=str)
table = np.genfromtxt(root / "data/objects/mug/graspmap.csv", delimiter=",", comments="#", skip_header=1,
                      usecols=range(8))
good = table[table[:, list(names).index("quality")] >= 0.7, :7]

# 2. The density (the defaults stop by themselves when the chains agree).
density = garrt.GraspDensity(seed=1, min_weight=0.01).fit(good)
print(f"{len(good)} grasps -> K = {density.n_components_}, converged: {density.diagnostics_['converged']}")
density.save(out / "mug_density.json")  # the file garrt-plan and garrt-sample read

# 3. Wrist poses drawn from it.
X, component = density.sample(1000, seed=2, truncate=True)

# 4. Plans in env1.
scene = garrt.Scene.load(root / "data/scenes/env1.yaml")
result = scene.plan(density, runs=5, seed=1)
for r in result.runs:
    print(r)

# 5. The figure: the draws (top and side views, coloured by component) and the planned grasps.
fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
for ax, (i, j, label) in zip(axes, [(0, 1, "top view (x, y)"), (0, 2, "side view (x, z)")]):
    ax.scatter(X[:, i], X[:, j], c=component, cmap="tab10", s=4, alpha=0.6)
    for r in result.runs:
        if r.final_pose is not None:
            p = 100.0 * np.asarray(r.final_pose["position"])  # metres -> cm
            ax.plot(p[i], p[j], "k*", markersize=12)
    ax.set_title(label)
    ax.set_xlabel("xyz"[i] + " (cm)")
    ax.set_ylabel("xyz"[j] + " (cm)")
    ax.set_aspect("equal")
fig.suptitle(f"Mug grasp density: {len(X)} draws, K = {density.n_components_}; stars: planned grasps in env1")
fig.tight_layout()
fig.savefig(out / "plan_a_grasp.png", dpi=100)
print(f"figure -> {out / 'plan_a_grasp.png'}")
