"""garrt at its edges: the program ending during a fit or plan, load's parameters, plan's keywords,
callback tracebacks, read-only fitted arrays, messages that name the Python parameter."""

import json
import pathlib
import subprocess
import sys
import textwrap
import traceback
import warnings

import numpy as np
import pytest

import garrt


@pytest.fixture(scope="module")
def poses(data_dir):
    """300 poses of the validation density (three components), drawn as garrt-sample draws them."""
    return garrt.GraspDensity.load(data_dir / "synthetic" / "validation.json").sample(300, seed=11)[0]


@pytest.fixture(scope="module")
def env1(data_dir):
    return garrt.Scene.load(data_dir / "scenes" / "env1.yaml")


@pytest.fixture(scope="module")
def fitted(poses):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return garrt.GraspDensity(seed=2, iterations=100, progress=False).fit(poses)


@pytest.mark.parametrize("what", ["fit", "plan"])
def test_the_program_ends_normally_while_a_daemon_thread_fits_or_plans(what, tmp_path, poses, data_dir):
    # It aborted (SIGABRT, "terminate called without an active exception"): the thread took the GIL
    # back during finalisation and Python ended it by an unwinding through a noexcept destructor.
    np.save(tmp_path / "X.npy", poses)
    script = tmp_path / "daemon.py"
    script.write_text(textwrap.dedent(f"""
        import threading, time, warnings
        import numpy as np, garrt
        warnings.simplefilter("ignore")
        def work():
            if {what!r} == "fit":
                garrt.GraspDensity(seed=1, iterations=200000, progress=False).fit(np.load({str(tmp_path / "X.npy")!r}))
            else:
                garrt.Scene.load({str(data_dir / "scenes" / "env4.yaml")!r}).plan(runs=500, threads=1, progress=False)
        threading.Thread(target=work, daemon=True).start()
        time.sleep(1.5)
        print("done")
    """))
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "done"


def test_load_takes_min_iterations_and_the_mixtures_orientation_model(poses):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        d = garrt.GraspDensity(seed=5, iterations=60, min_iterations=1000, orientation_model="vmf",
                               progress=False).fit(poses[:100])
    loaded = garrt.GraspDensity.from_json(d.to_json())
    assert loaded.get_params()["min_iterations"] == 1000
    assert loaded.get_params()["orientation_model"] == "vmf"
    # A hand-written spec without settings: the model is the mixture's, as the units are.
    spec = {"format": "garrt-density", "version": 1, "units": "mm", "orientation_model": "vmf",
            "components": [{"weight": 1, "position": {"mean": [0, 0, 0], "covariance": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
                            "orientation": {"mean": [1, 0, 0, 0], "kappa": 50}}]}
    params = garrt.GraspDensity.from_json(json.dumps(spec)).get_params()
    assert (params["orientation_model"], params["units"]) == ("vmf", "mm")


def test_plan_refuses_planners_rather_than_ignoring_it(env1):
    with pytest.raises(ValueError, match="planners"):
        env1.plan(runs=1, planners=["gr-rrt", "rrtconnect-best"], progress=False)
    with pytest.raises(ValueError, match="planners"):
        env1.plan(runs=1, planner="gr-rrt", planners=["rrtconnect-best"], progress=False)
    r = env1.plan(runs=1, planner=["gr-rrt", "rrtconnect-best"], progress=False)
    assert r.planner == "gr-rrt" and list(r.baselines) == ["rrtconnect-best"]


def test_an_exception_of_a_progress_callback_keeps_its_traceback(poses):
    def my_callback(p):
        helper(p)

    def helper(p):
        raise RuntimeError("bug at iteration %d" % p["iteration"])

    with pytest.raises(RuntimeError, match="bug at iteration") as info:
        garrt.GraspDensity(iterations=500, progress=my_callback).fit(poses[:100])
    names = [f.name for f in traceback.extract_tb(info.value.__traceback__)]
    assert "my_callback" in names and "helper" in names


def test_fitted_arrays_are_read_only(fitted):
    for name in ("weights_", "means_", "covariances_", "orientation_means_", "kappas_"):
        a = getattr(fitted, name)
        assert not a.flags.writeable, name
        with pytest.raises(ValueError):
            a[...] = 0
    with pytest.raises(ValueError):
        fitted.mixture_.weights[0] = 1.0
    loaded = garrt.GraspDensity.from_json(fitted.to_json())
    with pytest.raises(ValueError):
        loaded.means_ += 100.0


@pytest.mark.parametrize("name", ["mode", "moves", "combine", "summary"])
def test_a_bad_word_names_the_python_parameter(name, poses):
    with pytest.raises(ValueError, match=f"^GraspDensity: {name}\\b") as info:
        garrt.GraspDensity(**{name: "bogus"}, iterations=50, progress=False).fit(poses[:50])
    assert "--" not in str(info.value)


def test_messages_name_the_argument(fitted, poses, env1):
    with pytest.raises(ValueError, match="sigma"):
        fitted.sample(5, truncate=True, sigma=10**400)
    X, _ = fitted.sample(5, truncate=True, sigma=2**64)  # 1.8e19, as garrt-sample --sigma reads it
    assert X.shape == (5, 7)
    for what in ("predict", "score"):
        with pytest.raises(garrt.NotFittedError, match=f"GraspDensity.{what}:"):
            getattr(garrt.GraspDensity(), what)(poses)
    with pytest.raises(ValueError, match="Scene.plan: time_limit: must be a finite number"):
        env1.plan(runs=1, time_limit=10**400, progress=False)


def test_more_messages_name_the_argument(fitted, env1):
    m = fitted.mixture_
    with pytest.raises(ValueError, match="Mixture: units: not valid UTF-8"):
        garrt.Mixture(m.weights, m.means, m.covariances, m.orientation_means, m.kappas, units="a\udcff")
    with pytest.raises(ValueError, match="^pose: not finite: element 0 is nan"):
        env1.robot.ik(np.array([np.nan, 0, 0, 1, 0, 0, 0]))
    # numpy scalars in a record are numbers and booleans, as the floats were already.
    g = garrt.GraspDensity.from_json(fitted.to_json())
    g.record_ = dict(g.record_, n_good=np.int64(5), flag=np.bool_(True), x=np.float64(0.5))
    record = json.loads(g.to_json())["fit"]
    assert (record["n_good"], record["flag"], record["x"]) == (5, True, 0.5)


def test_numpy_floats_and_arrays_in_a_record_are_json(fitted):
    # np.float32 and float16 were refused ("record_: a numpy.float32 cannot be written as JSON: 1.5"),
    # an array was numpy's "only integer scalar arrays can be converted to a scalar index".
    g = garrt.GraspDensity.from_json(fitted.to_json())
    g.record_ = dict(g.record_, f32=np.float32(1.5), f16=np.float16(0.25), ld=np.longdouble(2.5),
                     a=np.arange(3), z=np.array(3.0), m=np.eye(2, dtype=np.float32), b=np.array([True, False]))
    record = json.loads(g.to_json())["fit"]
    assert (record["f32"], record["f16"], record["ld"]) == (1.5, 0.25, 2.5)
    assert record["a"] == [0, 1, 2] and record["z"] == 3.0 and record["m"] == [[1.0, 0.0], [0.0, 1.0]]
    assert record["b"] == [True, False]
    for value, error, message in [(np.float32("nan"), ValueError, r"^record_: not finite: nan"),
                                  (np.array([1.0, np.inf]), ValueError, r"^record_: not finite: inf"),
                                  (np.array([1j]), TypeError, r"^record_: a complex cannot be written as JSON")]:
        g.record_ = {"x": value}
        with pytest.raises(error, match=message):
            g.to_json()
    if np.finfo(np.longdouble).max > np.finfo(np.float64).max:  # x86-64's 80-bit long double
        g.record_ = {"x": np.longdouble(10) ** 400}
        with pytest.raises(ValueError, match=r"^record_: beyond the range of a double"):
            g.to_json()


def test_a_missing_file_is_a_file_not_found_error_with_errno_and_filename(tmp_path, data_dir, env1):
    # It was a bare OSError (errno and filename None): `except FileNotFoundError` missed it.
    import errno
    import os

    missing = tmp_path / "none.json"
    recordings = data_dir / "recordings" / "recordings.csv"
    targets = data_dir / "recordings" / "targets.csv"
    for call, name in [(lambda: garrt.GraspDensity.load(missing), missing),
                       (lambda: garrt.GraspDensity.load(str(missing)), str(missing)),
                       (lambda: garrt.Scene.load(tmp_path / "none.yaml"), tmp_path / "none.yaml"),
                       (lambda: env1.plan(missing, runs=1, progress=False), missing),
                       (lambda: garrt.motion.analyse(tmp_path / "r.csv", targets), tmp_path / "r.csv"),
                       (lambda: garrt.motion.analyse(recordings, tmp_path / "t.csv"), tmp_path / "t.csv")]:
        with pytest.raises(FileNotFoundError) as info:
            call()
        e = info.value
        assert e.errno == errno.ENOENT and e.filename == os.fspath(name), (e.errno, e.filename)
        assert e.strerror.startswith(str(pathlib.Path(name))) and "No such file" in e.strerror  # the library's message
    with pytest.raises(OSError, match="Is a directory") as info:  # an existing file that cannot be read: as before
        garrt.GraspDensity.load(tmp_path)
    assert not isinstance(info.value, FileNotFoundError)


def test_messages_name_the_python_function_and_argument_not_the_cpp_one(fitted, env1, data_dir, tmp_path):
    P, Q = fitted.means_, np.tile([1.0, 0, 0, 0], (300, 1))
    P = np.repeat(P, 100, axis=0)
    m = fitted.mixture_
    args = dict(weights=m.weights, means=m.means, covariances=m.covariances, orientation_means=m.orientation_means,
                kappas=m.kappas)
    bad_cov = m.covariances.copy()
    bad_cov[1] = -np.eye(3)
    checks = [
        (lambda: garrt.GraspDensity().fit(np.zeros((0, 7))), ValueError, r"^GraspDensity.fit: no poses to fit"),
        (lambda: garrt.Mixture(**dict(args, weights=[1, -1, 1][:m.size])), ValueError, r"^Mixture: weights\[1\]: .*> 0, got -1"),
        (lambda: garrt.Mixture(**dict(args, covariances=bad_cov)), ValueError, r"^Mixture: covariances\[1\]: "),
        (lambda: garrt.Mixture(**dict(args, kappas=np.r_[m.kappas[:-1], np.nan])), ValueError,
         rf"^Mixture: kappas\[{m.size - 1}\]: "),
        (lambda: garrt.Mixture(**dict(args, orientation_means=np.zeros((m.size, 4)))), ValueError,
         r"^Mixture: orientation_means\[0\]: "),
        (lambda: garrt.motion.analyse(data_dir / "recordings" / "recordings.csv", data_dir / "recordings" / "targets.csv",
                                      max_gap=100.0), ValueError, r"^garrt.motion.analyse: max_gap must lie in \[0, 60\] s$"),
        (lambda: fitted.save(""), ValueError, r"^GraspDensity.save: path: an empty file name$"),
        (lambda: m.write(""), ValueError, r"^Mixture.write: path: an empty file name$"),
        (lambda: fitted.score_samples(positions=P[:5, :3], quaternions=Q), ValueError,
         r"^GraspDensity.score_samples: quaternions: expected an array of shape \(5, 4\)"),
        (lambda: fitted.predict_proba(positions=P[:5, :3], quaternions=Q), ValueError,
         r"^GraspDensity.predict_proba: quaternions: expected an array of shape \(5, 4\)"),
        (lambda: env1.plan(garrt.GraspDensity(), runs=1, progress=False), ValueError,
         r"^Scene.plan: density: this density is not fitted yet"),
    ]
    for call, error, message in checks:
        with pytest.raises(error, match=message):
            call()
    assert "garrt::" not in str(pytest.raises(ValueError, garrt.Mixture, **dict(args, covariances=bad_cov)).value)


def test_a_sample_too_large_for_memory_says_what_was_asked(fitted):
    # It was "MemoryError: std::bad_alloc".
    with pytest.raises(MemoryError, match=r"^GraspDensity.sample: not enough memory for n_samples=1099511627776 poses"):
        fitted.sample(2**40)
    with pytest.raises(MemoryError, match=r"^Mixture.sample: not enough memory for n=1099511627776 poses"):
        fitted.mixture_.sample(2**40)


def test_help_documents_the_api_robot_has_a_repr_and_the_package_a_version(env1, fitted):
    # help() showed nothing for these.
    import pydoc
    import re
    documented = [garrt.Robot.fk, garrt.Robot.ik, garrt.Scene.load, garrt.GraspDensity.set_params,
                  garrt.GraspDensity.from_json, garrt.Run.solved, garrt.NumericalError]
    documented += [getattr(garrt.Mixture, name) for name in ("size", "weights", "means", "covariances",
                                                             "orientation_means", "kappas", "orientation_model",
                                                             "units", "frame")]
    documented += [getattr(garrt.Scene, name) for name in ("name", "source", "start", "world_T_base")]
    documented += [getattr(garrt.Robot, name) for name in ("dof", "joint_names", "lower_limits", "upper_limits",
                                                           "tip_link", "analytic_ik", "ik_method")]
    for thing in documented:
        assert thing.__doc__ and thing.__doc__.strip(), thing
    assert "ArithmeticError" in garrt.NumericalError.__doc__
    assert "The tip link's pose" in pydoc.render_doc(garrt.Robot)
    text = repr(env1.robot)
    assert text.startswith(f"Robot({env1.robot.dof} joints, tip {env1.robot.tip_link!r}, IK ") and "analytic" in text
    cmake = (pathlib.Path(__file__).resolve().parents[2] / "CMakeLists.txt").read_text()
    version = re.search(r"project\(garrt VERSION (\S+)", cmake).group(1)
    assert garrt.__version__ == version and "__version__" in garrt.__all__
