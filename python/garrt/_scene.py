"""Scene: a planning scene, its robot's kinematics and collisions, and GA-RRT plans."""

from collections.abc import Iterable
import os

import numpy as np

from . import _garrt
from ._args import floats as _floats, output_path as _output_path, path as _path, reading as _reading, wrong_type
from ._density import GraspDensity, _integer
from ._progress import end_line, plan_progress


class Robot:
    """The scene's arm (its URDF): ``fk(q)`` the tip link's pose in the robot base frame (4 x 4,
    metres), ``ik(pose)`` all joint solutions (k, dof) for such a pose (4 x 4 or x, y, z, qw, qx,
    qy, qz; analytic OPW solver where the arm fits it, else numerical); ``ik_method`` names the
    solver as garrt-scene does (an arm within 1e-5 of OPW: analytic, refined on the exact model)."""

    def __init__(self, scene):
        self._s = scene

    dof = property(lambda self: self._s.dof, doc="The number of active joints.")
    joint_names = property(lambda self: self._s.joint_names, doc="The active joints' names, base to tip.")
    lower_limits = property(lambda self: self._s.lower_limits, doc="The joints' lower limits (radians).")
    upper_limits = property(lambda self: self._s.upper_limits, doc="The joints' upper limits (radians).")
    tip_link = property(lambda self: self._s.tip_link, doc="The link whose pose fk gives and ik solves for.")
    analytic_ik = property(lambda self: self._s.ik_analytic(), doc="Whether ik is the analytic OPW solver.")
    ik_method = property(lambda self: self._s.ik_method(),
                         doc='The IK solver as garrt-scene names it, e.g. "analytic (OPW, refined on the exact model)".')

    def fk(self, q):
        """The tip link's pose (4 x 4, metres) in the robot base frame at joint values q (dof,), radians."""
        return self._s.fk(_floats(q, "q"))

    def ik(self, pose):
        """Every joint solution (k, dof), radians, within the limits that puts the tip link at ``pose``
        (4 x 4, or x, y, z, qw, qx, qy, qz; metres, robot base frame); (0, dof) when there is none."""
        return self._s.ik(_floats(pose, "pose"))

    def __repr__(self):
        return f"Robot({self.dof} joints, tip {self.tip_link!r}, IK {self.ik_method})"


class Run:
    """One planning run: the fields of a run in the results JSON (docs/formats.md) as attributes,
    with ``path`` the smoothed path as an (n, 6) array in radians (empty without a path) and
    ``path_deg`` the same in degrees, as in the file (an (n, 6) array too)."""

    def __init__(self, fields, path):
        self.__dict__.update(fields)
        self.path = path

    @property
    def solved(self):
        """Whether the run found a path (``status`` is "exact_solution")."""
        return self.status == "exact_solution"

    def __repr__(self):
        return (f"Run({self.run}: {self.status}, {self.time_s * 1e3:.1f} ms, grade_measure={self.grade_measure}, "
                f"grasp_success={self.grasp_success})")


class PlanResult:
    """The runs of a plan batch: ``runs`` (of the first planner), ``summary``, ``baselines``
    (the other planners: name -> (runs, summary)); ``save(path)`` writes the results JSON that
    garrt-scene --path draws."""

    def __init__(self, results, paths):
        self.results = results
        self.planner = results["planner"]
        self.runs = self._runs(results["runs"], paths[0])
        self.summary = results["summary"]
        self.baselines = {b["planner"]: (self._runs(b["runs"], p), b["summary"])
                          for b, p in zip(results.get("baselines", []), paths[1:])}

    @staticmethod
    def _runs(items, paths):
        out = []
        for r, p in zip(items, paths):
            fields = dict(r)
            fields["path_deg"] = np.asarray(fields.pop("path"), dtype=float).reshape(-1, 6)
            out.append(Run(fields, np.asarray(p, dtype=float).reshape(-1, 6)))
        return out

    def save(self, path):
        """Writes the results JSON through the library's AtomicFile, as garrt-plan writes its files: a
        symbolic link is followed (its target replaced, the link kept), a device or FIFO is written
        straight through, a name of one of the process's descriptors (``/dev/stdout``) to that
        descriptor, and a regular file is replaced only when complete (docs/reliability.md)."""
        _garrt.write_json(_output_path(path, "PlanResult.save: path"), self.results)

    def __repr__(self):
        s = self.summary
        return f"PlanResult({self.planner}: {s.get('solved')}/{s.get('runs')} solved)"


class Scene:
    """A planning scene (docs/scenes.md): ``Scene.load("data/scenes/env4.yaml")``."""

    def __init__(self, native):
        self._s = native
        self.robot = Robot(native)

    @classmethod
    def load(cls, path):
        """The scene of a scene YAML file (docs/scenes.md), with its robot, gripper, object and
        obstacles; a missing file is a FileNotFoundError, a bad one a ValueError naming file and line."""
        name = _path(path, "Scene.load: path")
        return cls(_reading(lambda: _garrt.Scene.load(name), path))

    name = property(lambda self: self._s.name, doc="The scene's name (its file's ``name``, else the file name's stem).")
    source = property(lambda self: self._s.source, doc="The scene file's name, as given to load.")
    start = property(lambda self: self._s.start, doc="The start configuration (dof,), radians.")
    world_T_base = property(lambda self: self._s.world_T_base, doc="The robot base's pose in the world (4 x 4, metres).")

    def __reduce__(self):
        # pickle and copy.deepcopy: the scene file's text as loaded and its name, parsed again (the files it
        # names, URDF, gripper, object, meshes, are read again from beside that name).
        return (_scene_from_text, (self._s.text, self._s.source_bytes))

    def in_collision(self, q):
        """Whether the robot at joint values q (radians) collides with itself, the obstacles or the object."""
        return self._s.in_collision(_floats(q, "q"))

    def contacts(self, q):
        """The colliding pairs (names) at q."""
        return self._s.contacts(_floats(q, "q"))

    def grasp_ik(self, pose):
        """All joint solutions (k, 6) that put the gripper's TCP at ``pose`` in the object frame
        (metres; 4 x 4 or x, y, z, qw, qx, qy, qz), within the joint limits; collisions not checked."""
        return self._s.grasp_ik(_floats(pose, "pose"))

    def grasp_fk(self, q):
        """The gripper TCP's pose in the object frame (4 x 4, metres) at q."""
        return self._s.grasp_fk(_floats(q, "q"))

    def plan(self, density=None, planner="ga-rrt", runs=20, seed=1, graspmap="", grade_with_measure=True,
             threads=None, progress=None, **options):
        """Runs ``runs`` plans (garrt-plan's experiment) and returns a PlanResult.

        ``density``: a GraspDensity, a density file, or None for the scene's own (object.density).
        ``planner``: a registered planner name or a list of them (the first is the result's,
        the others its baselines). Further options are garrt-plan's, with underscores
        (time_limit, max_iterations, p_sample, range, padding, motion_step, resolution, shortcut,
        try_roll_180, success_grade, truncation, orientation_mass, goal_min_map_grade — default, as
        in garrt-plan, 0.7 when the scene has a graspability map, 0 for the thesis's unscreened
        goals —, goal_max_map_distance (default 1, as in garrt-plan), goal_min_measure_grade, broad_phase — False: FCL for every state, garrt-plan's
        --exact-check). ``progress``: None (a line on a terminal), False, or a callable
        (done, total). Ctrl-C stops the batch (KeyboardInterrupt)."""
        mixture, record, source = None, "{}", ""
        if density is not None:
            if isinstance(density, (str, bytes, os.PathLike)):
                source = _path(density, "Scene.plan: density")
                mixture, record = _reading(lambda: _garrt.read_density(source), density)
            elif not isinstance(density, GraspDensity):
                raise wrong_type("Scene.plan: density", "a GraspDensity, a density file (str or path) or None", density)
            else:
                density._check_fitted("plan", "Scene.plan: density")
                mixture, record, source = density.mixture_._native, density.record_, "<GraspDensity>"
        graspmap = _path(graspmap, "Scene.plan: graspmap")
        if not isinstance(grade_with_measure, (bool, np.bool_)):
            raise wrong_type("Scene.plan: grade_with_measure", "True or False", grade_with_measure)
        if not (progress is None or isinstance(progress, (bool, np.bool_)) or callable(progress)):
            raise wrong_type("Scene.plan: progress", "None, True, False or a callable", progress)
        if "planners" in options:  # the library's own key for a list: given here it was overridden by planner
            raise ValueError("Scene.plan: unknown option(s): planners (planner takes a name or a list of names)")
        # garrt-plan's limits (tools/garrt-plan.cpp); beyond them the messages named the C++ types' ranges
        # (threads up to 2^31 - 1, max_iterations=-1 "[0, 18446744073709551615]" when 0 is refused too).
        for name, value, lo, hi in (("runs", runs, 1, 100000), ("seed", seed, 0, 2**64 - 1),
                                    ("threads", threads, 1, 256),
                                    ("max_iterations", options.get("max_iterations"), 1, 2**64 - 1)):
            if _integer(value) and not lo <= value <= hi:
                alternative = "None or " if name == "threads" else ""
                raise ValueError(f"Scene.plan: {name}: must be {alternative}an integer in [{lo}, {hi}], got {value!r}")
        opts = dict(options, runs=runs, seed=seed, threads=threads if threads is not None else min(os.cpu_count() or 1, 256))
        if isinstance(planner, str):
            if not planner:  # the library read "" as "not given": the default planner ran
                raise ValueError("Scene.plan: planner: an empty planner name")
            opts["planner"] = planner
        elif isinstance(planner, bytes) or not isinstance(planner, Iterable):
            raise wrong_type("Scene.plan: planner", "a planner name or an iterable of them", planner)
        else:  # a list, tuple, dict keys, generator, numpy array of names ...
            opts["planners"] = list(planner)
            if "" in opts["planners"]:  # as garrt-plan refuses --planner "ga-rrt," (it was "unknown planner ''")
                raise ValueError("Scene.plan: planner: an empty planner name")
        callback = plan_progress(progress)
        wrapped = None if callback is None else (lambda p: callback(*p)) if callable(progress) else callback
        try:
            results, paths = self._s._plan(mixture, record, source, graspmap, grade_with_measure, opts, wrapped)
        finally:
            end_line(callback, progress)
        return PlanResult(results, paths)

    def __repr__(self):
        return f"Scene({self.name!r}, {self.source!r})"



def _scene_from_text(text, source):
    """The Scene of a pickle (Scene.__reduce__)."""
    return Scene(_garrt.Scene.parse(text, source))
