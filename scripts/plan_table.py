#!/usr/bin/python3
"""The analogue of the thesis's Table 10 from garrt-plan results files.

Usage: scripts/plan_table.py RESULTS.json... [--markdown]

One row per results file (scene × planner × density): runs, solved, grasp success (grade by map
projection >= 0.7, over all runs: a run without a plan is not a successful grasp), line-of-sight
share, ND_e and ND_cb (thesis eqs. 26-27, mean over the runs that are not line of sight, as in
Table 10), planning time (median, min, max over all runs), the median number of states checked for
collision per run (and of those decided by FCL) and the mean grades of the final grasps.
Standard library only.
"""
import json
import statistics
import sys


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def rows_of(path):
    """One row per planner of a results file: the main planner, then its baselines."""
    with open(path) as f:
        doc = json.load(f)
    settings = doc.get("settings", {})
    screen = settings.get("goal_min_measure_grade", 0) or 0
    screen_map = settings.get("goal_min_map_grade", 0) or 0
    map_distance = settings.get("goal_max_map_distance")  # None: no cap (or an older file)
    fcl_only = settings.get("collision_check") == "fcl"

    def label(name):
        notes = []
        if name in ("ga-rrt", "rrtconnect-density"):
            if screen_map > 0:
                within = f" within {map_distance:g}" if map_distance is not None else ""
                notes.append(f"goals: map grade ≥ {screen_map:g}{within}")
            if screen > 0:
                notes.append(f"goals: measure ≥ {screen:g}")
        if fcl_only:
            notes.append("FCL only")
        return f"{name} ({', '.join(notes)})" if notes else name

    out = [row(doc, label(doc["planner"]), doc["runs"])]
    for b in doc.get("baselines", []):
        out.append(row(doc, label(b["planner"]), b["runs"]))
    return out


def row(doc, planner, runs):
    ok = [r for r in runs if r.get("success")]
    not_los = [r for r in ok if not r.get("line_of_sight")]
    times = [1000.0 * r["time_s"] for r in runs]
    grade_map = [r["grade_map"] for r in ok if r.get("grade_map") is not None]
    grade_measure = [r["grade_measure"] for r in ok if r.get("grade_measure") is not None]
    statuses = {}
    for r in runs:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    density = doc.get("density") or doc.get("settings", {}).get("density", "") or ""
    return {
        "scene": str(doc.get("scene", "?")).rsplit("/", 1)[-1].replace(".yaml", ""),
        "planner": planner,
        "density": str(density).rsplit("/", 1)[-1],
        "runs": len(runs),
        "solved": len(ok),
        "grasp": sum(1 for r in runs if r.get("grasp_success")),
        "los": sum(1 for r in ok if r.get("line_of_sight")),
        "nd_e": statistics.mean(r["nd_e"] for r in not_los) if not_los else None,
        "nd_cb": statistics.mean(r["nd_cb"] for r in not_los) if not_los else None,
        "t_med": statistics.median(times) if times else None,
        "t_min": min(times) if times else None,
        "t_max": max(times) if times else None,
        "checks": statistics.median(r["collision_checks"] for r in runs) if runs else None,
        "fcl": statistics.median(r.get("fcl_checks", r["collision_checks"]) for r in runs) if runs else None,
        "g_map": statistics.mean(grade_map) if grade_map else None,
        "g_measure": statistics.mean(grade_measure) if grade_measure else None,
        "fine": sum(1 for r in ok if r.get("path_valid_fine")),
        "status": ", ".join(f"{k} {v}" for k, v in sorted(statuses.items())),
    }


def main(argv):
    files = [a for a in argv if not a.startswith("--")]
    if not files:
        print(__doc__, file=sys.stderr)
        return 2
    rows = [r for p in files for r in rows_of(p)]
    head = ["scene", "planner", "density", "solved", "grasp success", "line of sight", "ND_e", "ND_cb",
            "time ms median [min, max]", "checks (FCL) median", "grade map", "grade measure", "paths valid at 0.1°", "status"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        pct = lambda k: f"{100.0 * r[k] / r['runs']:.0f} %" if r["runs"] else "-"
        cells = [r["scene"], r["planner"], r["density"], f"{r['solved']}/{r['runs']}", pct("grasp"),
                 f"{r['los']}/{r['solved']}", fmt(r["nd_e"], ".3f"), fmt(r["nd_cb"], ".3f"),
                 f"{fmt(r['t_med'], '.1f')} [{fmt(r['t_min'], '.1f')}, {fmt(r['t_max'], '.1f')}]",
                 f"{fmt(r['checks'], '.0f')} ({fmt(r['fcl'], '.0f')})",
                 fmt(r["g_map"], ".3f"), fmt(r["g_measure"], ".3f"), f"{r['fine']}/{r['solved']}", r["status"]]
        print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
