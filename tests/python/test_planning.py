"""garrt.Scene: kinematics and collisions of the scene's robot, and plans with a density fitted in Python."""

import json
import os

import numpy as np
import pytest

import garrt
from conftest import interrupt_script


@pytest.fixture(scope="module")
def env1(data_dir):
    return garrt.Scene.load(data_dir / "scenes" / "env1.yaml")


@pytest.fixture(scope="module")
def mug_density(data_dir):
    """A density fitted in Python to 600 draws of the mug's shipped density."""
    shipped = garrt.GraspDensity.load(data_dir / "objects" / "mug" / "density.json")
    X, _ = shipped.sample(600, seed=2)
    return garrt.GraspDensity(seed=1, progress=False).fit(X)


def test_fk_and_ik_agree(env1):
    rng = np.random.default_rng(4)
    lo, hi = env1.robot.lower_limits, env1.robot.upper_limits
    assert env1.robot.dof == 6 and len(env1.robot.joint_names) == 6 and env1.robot.analytic_ik
    assert env1.robot.ik_method == "analytic (OPW)", env1.robot.ik_method
    for _ in range(20):
        q = lo + (hi - lo) * rng.uniform(0.1, 0.9, size=6)
        T = env1.robot.fk(q)
        sols = env1.robot.ik(T)
        assert sols.shape[1] == 6 and len(sols) >= 1
        assert min(np.abs(s - q).max() for s in sols) < 1e-6  # q itself is among the solutions
        for s in sols:
            assert np.allclose(env1.robot.fk(s), T, atol=1e-9)
        G = env1.grasp_fk(q)
        assert any(np.abs(s - q).max() < 1e-6 for s in env1.grasp_ik(G))


def test_numerical_ik_for_an_arm_without_opw(data_dir):
    """The UR5-like arm has no spherical wrist: Scene.robot.ik and grasp_ik go numerical, untold."""
    ur5 = garrt.Scene.load(data_dir / "scenes" / "ur5_env1.yaml")
    assert not ur5.robot.analytic_ik
    assert ur5.robot.ik_method.startswith("numerical"), ur5.robot.ik_method
    rng = np.random.default_rng(8)
    lo, hi = ur5.robot.lower_limits, ur5.robot.upper_limits
    for _ in range(10):
        q = lo + (hi - lo) * rng.uniform(0.1, 0.9, size=6)
        T = ur5.robot.fk(q)
        sols = ur5.robot.ik(T)
        assert sols.shape[1] == 6 and len(sols) >= 2  # several distinct solutions
        for s in sols:
            assert np.allclose(ur5.robot.fk(s), T, atol=1e-9)
        for a in range(len(sols)):
            for b in range(a + 1, len(sols)):
                assert np.abs(sols[a] - sols[b]).max() > 1e-3
        assert len(ur5.grasp_ik(ur5.grasp_fk(q))) >= 1


def test_collision_queries(env1):
    assert not env1.in_collision(env1.start)
    assert env1.contacts(env1.start) == []
    # Folding the elbow fully back drives the arm into itself or the table somewhere in its range.
    lo, hi = env1.robot.lower_limits, env1.robot.upper_limits
    hits = [env1.in_collision(np.r_[env1.start[:2], u, env1.start[3:]]) for u in np.linspace(lo[2], hi[2], 41)]
    assert any(hits) and not all(hits)
    with pytest.raises(ValueError, match="expected 6 joint values"):
        env1.in_collision([0, 0, 0])
    with pytest.raises(ValueError, match="not finite"):
        env1.in_collision([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="7-vector"):
        env1.robot.ik(np.zeros(5))
    # A reflection is orthogonal but no rotation: it gave IK "solutions" 1.2-1.4 m off; a bad last row passed.
    T = env1.robot.fk(env1.start)
    mirrored = T.copy()
    mirrored[:3, 0] *= -1
    with pytest.raises(ValueError, match="determinant"):
        env1.robot.ik(mirrored)
    with pytest.raises(ValueError, match="determinant"):
        env1.grasp_ik(mirrored)
    skewed = T.copy()
    skewed[3] = [1, 2, 3, 4]
    with pytest.raises(ValueError, match=r"last row .* \[0, 0, 0, 1\]"):
        env1.robot.ik(skewed)


def test_plan_with_a_python_density_in_python_and_in_garrt_plan(env1, mug_density, tmp_path, run_tool, data_dir):
    result = env1.plan(mug_density, runs=4, seed=1, progress=False)
    assert result.planner == "ga-rrt" and len(result.runs) == 4
    solved = [r for r in result.runs if r.solved]
    assert solved, [r.status for r in result.runs]
    for r in solved:
        assert r.path.ndim == 2 and r.path.shape[1] == 6 and len(r.path) >= 2
        assert np.allclose(r.path[0], env1.start)
        assert np.allclose(np.degrees(r.path), np.asarray(r.path_deg))
        assert not any(env1.in_collision(q) for q in r.path)
        assert r.final_pose is not None and r.grade_measure is not None
    # The same density through the file and the CLI: the same runs (same seeds, same planner).
    mug_density.save(tmp_path / "py_density.json")
    run_tool("garrt-plan", data_dir / "scenes" / "env1.yaml", "--density", tmp_path / "py_density.json",
             "--runs", 4, "--seed", 1, "-q", "-o", tmp_path / "r.json")
    cli = json.loads((tmp_path / "r.json").read_text())
    assert [r["status"] for r in cli["runs"]] == [r.status for r in result.runs]
    assert all(np.array_equal(np.asarray(c["path"], dtype=float).reshape(-1, 6), r.path_deg)
               for c, r in zip(cli["runs"], result.runs, strict=True))
    assert all(isinstance(r.path_deg, np.ndarray) and r.path_deg.shape == r.path.shape for r in result.runs)
    (tmp_path / "adir").mkdir()
    with pytest.raises(OSError):  # onto a directory: it left adir.tmp-PID behind
        result.save(tmp_path / "adir")
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("adir")) == ["adir"]
    result.save(tmp_path / "py_results.json")
    assert json.loads((tmp_path / "py_results.json").read_text())["runs"][0]["status"] == result.runs[0].status


def test_plan_bad_input(env1, mug_density, data_dir):
    with pytest.raises(ValueError, match="unknown option"):
        env1.plan(mug_density, runs=1, time_limt=1)
    with pytest.raises(ValueError):
        env1.plan(mug_density, planner="no-such-planner", runs=1)
    with pytest.raises(TypeError, match=r"runs: expected an integer, got True \(bool\)"):  # was one run
        env1.plan(mug_density, runs=True)
    with pytest.raises(TypeError, match=r"time_limit: expected a number, got True \(bool\)"):
        env1.plan(mug_density, runs=1, time_limit=True)
    with pytest.raises(OSError):
        garrt.Scene.load("no/such/scene.yaml")
    doc = json.loads(mug_density.to_json())
    doc["frame"] = "world"
    with pytest.raises(ValueError, match="frame"):
        env1.plan(garrt.GraspDensity.from_json(json.dumps(doc)), runs=1)


def test_ctrl_c_interrupts_a_plan_batch(tmp_path, data_dir):
    code, out, err, seconds = interrupt_script(tmp_path, """
        import sys, time, garrt
        scene = garrt.Scene.load(sys.argv[1])
        print("planning", flush=True)
        t = time.time()
        try:
            scene.plan(runs=100000, threads=1, progress=False)
        except KeyboardInterrupt:
            print("interrupted after %.1f s" % (time.time() - t), flush=True)
            sys.exit(3)
    """, data_dir / "scenes" / "env4.yaml", "planning")
    assert code == 3, err
    assert "interrupted" in out
    assert seconds < 5  # the run in progress ends at once (it finished first, up to time_limit, 10 s)


def test_ctrl_c_ends_the_run_in_progress(tmp_path, data_dir):
    # One run that would plan for its minute (a motion step of 1e-6 m checks millions of states per
    # motion) and then smooth for up to another: it was interrupted only when it had finished (91 s).
    code, out, err, seconds = interrupt_script(tmp_path, """
        import sys, time, garrt
        scene = garrt.Scene.load(sys.argv[1])
        print("planning", flush=True)
        t = time.time()
        try:
            result = scene.plan(None, runs=1, time_limit=60, motion_step=1e-6, max_iterations=10**9,
                                progress=False, threads=1)
            print("finished with", result.runs[0].status, flush=True)
        except KeyboardInterrupt:
            print("interrupted after %.1f s" % (time.time() - t), flush=True)
            sys.exit(3)
    """, data_dir / "scenes" / "env5.yaml", "planning")
    assert code == 3, (out, err)
    assert "interrupted" in out
    assert seconds < 3  # measured: 0.02-0.03 s from the signal


def test_progress_of_a_plan_batch(env1):
    seen = []
    env1.plan(runs=3, threads=1, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(1, 3), (2, 3), (3, 3)]


def test_plan_options_are_checked_as_garrt_plan_checks_them(env1, mug_density, data_dir):
    # Scene.plan took range=-1, a NaN grade (written as null), padding 5 m and success_grade 5. The
    # messages name Scene.plan's parameters (they said "garrt::planning::run_experiment: padding_m").
    for bad, match in [({"range": -1}, "range must be 0"), ({"goal_min_measure_grade": float("nan")}, "goal_min_measure_grade"),
                       ({"padding": 5}, r"^Scene\.plan: padding must be in"), ({"motion_step": 5}, r"^Scene\.plan: motion_step must be 0"),
                       ({"success_grade": 5}, "success_grade must be in"),
                       ({"time_limit": 0}, r"^Scene\.plan: time_limit must be > 0, got 0$"),
                       # As garrt-plan: steps that failed inside the broad phase or OMPL, a planner twice.
                       ({"motion_step": 1e-21}, "motion_step must be 0"), ({"motion_step": -1}, "motion_step must be 0"),
                       ({"motion_step": 0, "resolution": 1e-13}, "resolution must be in"),
                       ({"resolution": 1000}, r"^Scene\.plan: resolution must be in"), ({"range": 1e-300}, "range must be 0"),
                       ({"planner": ["ga-rrt", "ga-rrt"]}, "ga-rrt is given twice")]:
        with pytest.raises(ValueError, match=match):
            env1.plan(mug_density, runs=1, seed=1, progress=False, **bad)
    with pytest.raises(OSError, match="nothere.csv"):  # was a ValueError; a missing density file is an OSError
        env1.plan(mug_density, runs=1, seed=1, progress=False, graspmap=str(data_dir / "nothere.csv"))


def _small_result():
    return garrt.PlanResult({"planner": "ga-rrt", "runs": [], "summary": {"runs": 0}}, [[]])


def test_plan_result_save_follows_a_symlink(tmp_path):
    # It did its own temporary file + os.replace: the link became a regular file, its target kept
    # the old contents.
    target = tmp_path / "results.json"
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    _small_result().save(link)
    assert link.is_symlink() and json.loads(target.read_text())["planner"] == "ga-rrt"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.json", "results.json"]  # no temporary left


def test_plan_result_save_writes_through_a_fifo(tmp_path):
    # A FIFO is written through, not replaced by a regular file.
    import os, stat, threading
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text()), daemon=True)
    reader.start()
    try:
        _small_result().save(fifo)
    finally:
        reader.join(10)
        if reader.is_alive():  # nothing was written into the FIFO: release the reader
            os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
            reader.join(10)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and json.loads(got[0])["planner"] == "ga-rrt"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo"]


def test_plan_result_save_writes_through_a_device(tmp_path):
    # As root, r.save("/dev/null") replaced the null device by a regular file.
    import os, stat
    null = tmp_path / "null"
    try:
        os.mknod(null, stat.S_IFCHR | 0o666, os.makedev(1, 3))  # a node of the null device, in the temp dir
    except PermissionError:
        pytest.skip("making a device node needs root")
    _small_result().save(null)
    assert stat.S_ISCHR(os.lstat(null).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["null"]


def test_kinematics_and_plan_refuse_wrong_shapes_and_types(env1, mug_density):
    q = env1.start
    for f in (env1.robot.fk, env1.in_collision, env1.contacts, env1.grasp_fk):  # were pybind11's TypeError dumps
        with pytest.raises(ValueError, match=r"q: expected an array of shape \(6,\) .*got shape \(1, 6\)"):
            f(q[None])
        with pytest.raises(TypeError, match=r"q: expected an array of numbers, not of bools"):  # fk gave a pose
            f(np.zeros(6, dtype=bool))
    T = env1.robot.fk(q)
    T[0, 3] = np.nan  # was "the 3 x 3 block is not a rotation matrix"
    with pytest.raises(ValueError, match="pose: not finite: row 0, column 3"):
        env1.robot.ik(T)
    with pytest.raises(ValueError, match="pose: not finite"):
        env1.grasp_ik(T)
    with pytest.raises(TypeError, match="Scene.plan: density: expected a GraspDensity"):  # was an AttributeError
        env1.plan(density={}, runs=1)
    with pytest.raises(TypeError, match=r"Scene.plan: progress: expected .*, got 'yes' \(str\)"):
        env1.plan(mug_density, runs=1, progress="yes")


def test_plan_options_wrong_types_are_type_errors_and_bad_values_value_errors(env1, mug_density, tmp_path):
    # shortcut="no" or 1 was read as True; runs=-1 said "incompatible"; a planner name that is not UTF-8
    # "expected a string"; a directory as the map a ValueError (a density directory is an OSError).
    for bad, error, match in [({"shortcut": "no"}, TypeError, r"shortcut: expected True or False, got 'no' \(str\)"),
                              ({"try_roll_180": 1}, TypeError, r"try_roll_180: expected True or False, got 1 \(int\)"),
                              ({"runs": 2.5}, TypeError, r"runs: expected an integer, got 2.5 \(float\)"),
                              ({"time_limit": "1"}, TypeError, r"time_limit: expected a number, got '1' \(str\)"),
                              ({"planner": 3}, TypeError, r"planner: expected a planner name or an iterable of them"),
                              ({"planner": ["ga-rrt", 3]}, TypeError, r"planners: expected a list of strings"),
                              ({"grade_with_measure": "no"}, TypeError, r"grade_with_measure: expected True or False"),
                              ({"graspmap": 3}, TypeError, r"graspmap: expected a file name"),
                              ({"seed": -1}, ValueError, r"seed: must be an integer in \[0, 18446744073709551615\]"),
                              ({"planner": "ga-\udcffrrt"}, ValueError, r"planner: not valid UTF-8 text"),
                              ({"graspmap": tmp_path}, OSError, "Is a directory"),
                              ({"density": tmp_path}, OSError, "Is a directory")]:
        kwargs = dict({"density": mug_density, "runs": 1, "progress": False}, **bad)
        with pytest.raises(error, match=match):
            env1.plan(**kwargs)
    with pytest.raises(TypeError, match=r"Scene.load: path: expected a file name .*\(list\)"):
        garrt.Scene.load(["env1.yaml"])
    with pytest.raises(ValueError, match=r"^q: not an array of numbers"):  # numpy's message named nothing
        env1.robot.fk(["a"] * 6)
    # A str is not an array (it was a ValueError from numpy), a number beyond the doubles a value error
    # naming the argument (it was a bare OverflowError).
    with pytest.raises(TypeError, match=r"^q: expected an array of numbers, got '000000' \(str\)"):
        env1.robot.fk("000000")
    with pytest.raises(ValueError, match=r"^q: not an array of numbers"):
        env1.robot.fk([10**400] + [0] * 5)
    # Any iterable of planner names, as list(planner) took before (dict keys, a generator).
    planned = env1.plan(mug_density, runs=1, seed=1, progress=False, planner=(p for p in ["ga-rrt"]))
    assert len(planned.runs) == 1


def test_plan_with_a_density_file_whose_name_is_not_utf8(env1, mug_density, tmp_path):
    # A bytes name reached the library, whose results JSON could not be written (nlohmann's
    # "invalid UTF-8 byte", a RuntimeError); a str one was pybind11's TypeError. As garrt-plan, the
    # name is recorded with U+FFFD.
    name = os.fsdecode(os.fsencode(str(tmp_path)) + b"/mug\xff.json")
    mug_density.save(name)
    for density in (name, os.fsencode(name)):
        result = env1.plan(density, runs=1, seed=1, time_limit=2, progress=False)
        assert result.results["settings"]["density"].endswith("mug\ufffd.json")
    result.save(tmp_path / "r.json")
    assert json.loads((tmp_path / "r.json").read_text())["settings"]["density"].endswith("mug\ufffd.json")


@pytest.mark.parametrize("kwargs, message", [
    ({"threads": 257}, r"^Scene.plan: threads: must be None or an integer in \[1, 256\], got 257$"),
    ({"threads": 2**31 - 1}, r"^Scene.plan: threads: must be None or an integer in \[1, 256\]"),
    ({"threads": 0}, r"^Scene.plan: threads: must be None or an integer in \[1, 256\], got 0$"),
    ({"runs": 100001}, r"^Scene.plan: runs: must be an integer in \[1, 100000\], got 100001$"),
    ({"runs": 0}, r"^Scene.plan: runs: must be an integer in \[1, 100000\], got 0$"),
    ({"max_iterations": -1}, r"^Scene.plan: max_iterations: must be an integer in \[1, 18446744073709551615\], got -1$"),
    ({"max_iterations": 0}, r"^Scene.plan: max_iterations: must be an integer in \[1, ")])
def test_plan_refuses_what_garrt_plan_refuses_stating_the_range(env1, kwargs, message):
    # threads up to 2^31 - 1 were accepted (garrt-plan: 1 to 256); max_iterations=-1 said "[0, ...]",
    # 0 being refused too.
    with pytest.raises(ValueError, match=message):
        env1.plan(progress=False, **kwargs)


def test_plan_threads_256_is_accepted(env1, tmp_path, run_tool, data_dir):
    r = run_tool("garrt-plan", data_dir / "scenes" / "env1.yaml", "--threads", 257, "--runs", 1, "-q",
                 "-o", tmp_path / "r.json", check=False)
    assert r.returncode == 2  # the limit is garrt-plan's
    assert env1.plan(runs=1, threads=256, time_limit=2, progress=False).runs[0].status


@pytest.mark.parametrize("planner", ["", [""], ["ga-rrt", ""]])
def test_an_empty_planner_name_is_refused(env1, planner):
    # planner="" ran the default planner silently (garrt-plan --planner "" is refused); [""] was "unknown planner ''".
    with pytest.raises(ValueError, match=r"^Scene.plan: planner: an empty planner name$"):
        env1.plan(planner=planner, runs=1, progress=False)


def test_a_scene_pickles_and_copies_by_its_file_text_and_name(env1, data_dir):
    # It was "cannot pickle 'garrt._garrt.Scene' object". The copy parses the text it was loaded from
    # (the URDF, gripper and object are read again from beside the scene's name).
    import copy
    import pickle
    for other in (pickle.loads(pickle.dumps(env1)), copy.deepcopy(env1)):
        assert (other.name, other.source) == (env1.name, env1.source)
        assert np.array_equal(other.start, env1.start) and np.array_equal(other.world_T_base, env1.world_T_base)
        assert np.array_equal(other.robot.fk(env1.start), env1.robot.fk(env1.start))
        assert other.in_collision(env1.start) == env1.in_collision(env1.start)
        a = env1.plan(runs=1, seed=3, time_limit=2, progress=False).results
        b = other.plan(runs=1, seed=3, time_limit=2, progress=False).results
        assert a["runs"][0]["path"] == b["runs"][0]["path"] and a["scene_sha256"] == b["scene_sha256"]


def test_a_robot_with_package_meshes_loads_and_collides_like_its_primitives(tmp_path, data_dir, run_tool, env1):
    """The UP6 base box as package://up6_description/meshes/base.stl inside a ROS-style package."""
    pkg = tmp_path / "ws" / "up6_description"
    (pkg / "meshes").mkdir(parents=True)
    (pkg / "urdf").mkdir()
    run_tool("garrt-mesh", "--box", "0.4,0.4,0.12", "--units", "mm", "-q", "-o", pkg / "meshes" / "base.stl")
    box = '<geometry><box size="0.4 0.4 0.12"/></geometry></collision>'
    urdf = (data_dir / "robots" / "up6" / "up6.urdf").read_text()
    at = urdf.index(box, urdf.index("<collision>"))
    mesh = '<geometry><mesh filename="package://up6_description/meshes/base.stl" scale="0.001 0.001 0.001"/></geometry></collision>'
    (pkg / "urdf" / "up6.urdf").write_text(urdf[:at] + mesh + urdf[at + len(box):])
    text = (data_dir / "scenes" / "env1.yaml").read_text().replace("../robots/up6/up6.urdf", str(pkg / "urdf" / "up6.urdf"))
    (tmp_path / "s.yaml").write_text(text.replace("../", str(data_dir) + "/"))
    scene = garrt.Scene.load(tmp_path / "s.yaml")
    rng = np.random.default_rng(7)
    lo, hi = env1.robot.lower_limits, env1.robot.upper_limits
    qs = rng.uniform(lo, hi, size=(300, 6))
    prim = [env1.in_collision(q) for q in qs]
    meshed = [scene.in_collision(q) for q in qs]
    assert any(prim)
    assert all(p or not m for p, m in zip(prim, meshed))  # the mesh box is the primitive's surface
    assert sum(p and not m for p, m in zip(prim, meshed)) <= 3
    # Outside the package (no folder above it holds up6_description) the package is not found.
    (tmp_path / "up6.urdf").write_text(urdf[:at] + mesh + urdf[at + len(box):])
    (tmp_path / "t.yaml").write_text(text.replace(str(pkg / "urdf" / "up6.urdf"), str(tmp_path / "up6.urdf")).replace("../", str(data_dir) + "/"))
    with pytest.raises(ValueError, match="package 'up6_description' not found"):
        garrt.Scene.load(tmp_path / "t.yaml")
