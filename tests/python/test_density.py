"""garrt.GraspDensity: the fit, the scikit-learn protocol, agreement with the C++ tools, bad input."""

import copy
import json
import os
import pickle
import warnings

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.metrics import adjusted_rand_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import FunctionTransformer

import garrt
from conftest import interrupt_script, read_pose_csv


@pytest.fixture(scope="module")
def fitted(validation_poses):
    _, X, _ = validation_poses
    return garrt.GraspDensity(seed=3, progress=False).fit(X)


def test_fit_recovers_the_validation_components(fitted, validation_poses):
    _, _, truth = validation_poses
    assert fitted.n_components_ == 3
    assert adjusted_rand_score(truth, fitted.labels_) >= 0.99
    assert fitted.diagnostics_["converged"] is True
    assert fitted.diagnostics_["rhat"]["k"] < 1.01
    assert fitted.weights_.shape == (3,) and abs(fitted.weights_.sum() - 1) < 1e-12
    assert fitted.means_.shape == (3, 3) and fitted.covariances_.shape == (3, 3, 3)
    assert fitted.orientation_means_.shape == (3, 4) and fitted.kappas_.shape == (3,)
    assert np.allclose(np.linalg.norm(fitted.orientation_means_, axis=1), 1.0)


def test_predict_proba_rows_sum_to_one_and_predict_is_argmax(fitted, validation_poses):
    _, X, _ = validation_poses
    P = fitted.predict_proba(X)
    assert P.shape == (len(X), fitted.n_components_)
    assert np.all(P >= 0) and np.allclose(P.sum(axis=1), 1.0, atol=1e-12)
    assert np.array_equal(fitted.predict(X), P.argmax(axis=1))
    # New poses, given as positions and quaternions separately, far from the training set too.
    Y, _ = fitted.sample(50, seed=9)
    Y[:10, :3] += 500.0
    Q = fitted.predict_proba(positions=Y[:, :3], quaternions=Y[:, 3:])
    assert np.allclose(Q.sum(axis=1), 1.0, atol=1e-12)


def test_scores_and_memberships_equal_the_cpp_library(fitted, validation_poses, tmp_path, run_tool):
    path, X, _ = validation_poses
    density = tmp_path / "d.json"
    fitted.save(density)
    out = tmp_path / "scored.csv"
    run_tool("garrt-predict", density, path, "-o", out, "-q")
    header, table = read_pose_csv(out)
    k = fitted.n_components_
    cluster = header.index("cluster")
    assert header[-1] == "log_density" and header[cluster + 1:cluster + 1 + k] == [f"p{j}" for j in range(k)]
    assert np.array_equal(fitted.score_samples(X), table[:, -1])
    assert np.array_equal(fitted.predict_proba(X), table[:, cluster + 1:cluster + 1 + k])
    assert np.array_equal(fitted.predict(X), table[:, cluster].astype(int))


def test_save_load_round_trip_gives_identical_predictions(fitted, validation_poses, tmp_path):
    _, X, _ = validation_poses
    fitted.save(tmp_path / "d.json")
    back = garrt.GraspDensity.load(tmp_path / "d.json")
    assert back.n_components_ == fitted.n_components_
    assert np.array_equal(back.predict_proba(X), fitted.predict_proba(X))
    assert np.array_equal(back.score_samples(X), fitted.score_samples(X))
    assert back.get_params()["seed"] == 3
    assert back.diagnostics_["converged"] is True
    assert json.loads(back.to_json())["components"] == json.loads(fitted.to_json())["components"]


def test_a_fitted_density_pickles_and_deep_copies_exactly(fitted, validation_poses):
    # pickle.dumps raised "cannot pickle 'garrt._garrt.Mixture' object" (joblib.dump too).
    _, X, _ = validation_poses
    for back in (pickle.loads(pickle.dumps(fitted)), copy.deepcopy(fitted)):
        assert back.n_components_ == fitted.n_components_
        assert np.array_equal(back.predict_proba(X), fitted.predict_proba(X))
        assert np.array_equal(back.score_samples(X), fitted.score_samples(X))
        assert np.array_equal(back.labels_, fitted.labels_)
        assert back.get_params() == fitted.get_params()
    unfitted = pickle.loads(pickle.dumps(garrt.GraspDensity(seed=4)))
    assert unfitted.get_params()["seed"] == 4 and not hasattr(unfitted, "mixture_")


def test_same_seed_gives_the_same_fit_as_garrt_fit(validation_poses, tmp_path, run_tool):
    path, X, _ = validation_poses
    cli = tmp_path / "cli.json"
    run_tool("garrt-fit", path, "-o", cli, "--seed", 5, "--threads", 2, "-q")
    py = garrt.GraspDensity(seed=5, threads=1, progress=False).fit(X)
    py.save(tmp_path / "py.json")
    a = json.loads(cli.read_text())
    b = json.loads((tmp_path / "py.json").read_text())
    assert a["components"] == b["components"]  # bit for bit: JSON numbers are shortest round-trip
    assert a["fit"]["iterations_per_chain"] == b["fit"]["iterations_per_chain"]


def test_singletons_option_is_garrt_fits(validation_poses, tmp_path, run_tool):
    path, X, _ = validation_poses
    cli = tmp_path / "cli.json"
    run_tool("garrt-fit", path, "-o", cli, "--seed", 3, "--singletons", "-q")
    py = garrt.GraspDensity(seed=3, singletons=True, threads=1, progress=False).fit(X)
    assert py.record_["settings"]["singletons"] == "on"
    assert py.record_["moves"]["births_proposed"] > 0
    a = json.loads(cli.read_text())
    assert a["fit"]["moves"] == py.record_["moves"]  # the same chains
    with pytest.warns(garrt.ConvergenceWarning):  # 30 iterations: too few for the rule's ESS
        off = garrt.GraspDensity(seed=3, singletons=False, iterations=30, threads=1, progress=False).fit(X)
    assert off.record_["settings"]["singletons"] == "off"
    assert garrt.GraspDensity().singletons == "auto"
    with pytest.raises(ValueError, match="singletons"):
        garrt.GraspDensity(singletons="sometimes", iterations=5, progress=False).fit(X)
    # A record of before 2026-12-24 07:40 holds a bool: false (no singleton moves) refits as "off".
    text = json.loads(py.to_json())
    text["fit"]["settings"]["singletons"] = False
    old = garrt.GraspDensity.from_json(json.dumps(text))
    assert old.get_params()["singletons"] is False
    with pytest.warns(garrt.ConvergenceWarning):
        old.set_params(iterations=5, threads=1, progress=False).fit(X)
    assert old.record_["settings"]["singletons"] == "off"


def test_broad_peels_option_is_garrt_fits(validation_poses, tmp_path, run_tool):
    path, X, _ = validation_poses
    cli = tmp_path / "cli.json"
    run_tool("garrt-fit", path, "-o", cli, "--seed", 3, "--no-broad-peels", "--iterations", 40, "-q")
    with pytest.warns(garrt.ConvergenceWarning):
        py = garrt.GraspDensity(seed=3, broad_peels=False, iterations=40, threads=1, progress=False).fit(X)
    a = json.loads(cli.read_text())
    assert a["fit"]["settings"]["broad_peels"] is False
    assert py.record_["settings"]["broad_peels"] is False
    assert a["components"] == json.loads(py.to_json())["components"]  # the same chains
    assert garrt.GraspDensity().broad_peels is True
    with pytest.warns(garrt.ConvergenceWarning):
        on = garrt.GraspDensity(seed=3, iterations=40, threads=1, progress=False).fit(X)
    assert on.record_["settings"]["broad_peels"] is True
    assert "peel_splits_proposed" in on.record_["moves"]
    assert garrt.GraspDensity.from_json(py.to_json()).get_params()["broad_peels"] is False
    with pytest.raises(TypeError, match="broad_peels"):
        garrt.GraspDensity(broad_peels="yes", iterations=5, progress=False).fit(X)


def test_sample_matches_garrt_sample(fitted, tmp_path, run_tool):
    fitted.save(tmp_path / "d.json")
    for truncate in (False, True):
        X, comp = fitted.sample(2000, seed=4, truncate=truncate)
        out = tmp_path / "s.csv"
        run_tool("garrt-sample", tmp_path / "d.json", "-n", 2000, "--seed", 4, "-q", "-o", out,
                 *(["--truncate"] if truncate else []))
        _, table = read_pose_csv(out)
        assert np.array_equal(X, table[:, :7]) and np.array_equal(comp, table[:, 7].astype(int))
    assert np.array_equal(fitted.sample(100, seed=4, threads=1)[0], fitted.sample(100, seed=4, threads=2)[0])


def test_a_sample_of_several_chunks_matches_garrt_sample(data_dir, tmp_path, run_tool):
    # The binding fills its arrays chunk by chunk (2^18 poses each, without the GIL): 2^18 + 4097
    # poses cross a chunk's end and a block's, on 2 threads, truncated and not.
    n = 2**18 + 4097
    d = garrt.GraspDensity.load(data_dir / "objects" / "mug" / "density.json")
    for truncate in (False, True):
        X, comp, proposals = d.mixture_.sample(n, seed=9, truncate=truncate, threads=2)
        assert X.shape == (n, 7) and X.flags.c_contiguous and comp.dtype == np.int64
        assert proposals >= n if truncate else proposals == n
        out = tmp_path / "s.csv"
        run_tool("garrt-sample", data_dir / "objects" / "mug" / "density.json", "-n", n, "--seed", 9, "-q", "-o", out,
                 *(["--truncate"] if truncate else []))
        _, table = read_pose_csv(out)
        assert np.array_equal(X, table[:, :7]) and np.array_equal(comp, table[:, 7].astype(int))


def test_sample_output_is_what_it_was_before_the_arrays_were_filled_chunk_by_chunk(data_dir):
    # SHA-256 of X.tobytes() + components.tobytes() given by the binding before it filled its arrays
    # chunk by chunk without the GIL (e79052d, x86-64 Linux, glibc): the same bytes after.
    # (Another libm may round the draws otherwise; test_a_sample_of_several_chunks_matches_garrt_sample
    # is the platform-independent check.)
    import hashlib
    d = garrt.GraspDensity.load(data_dir / "objects" / "mug" / "density.json")
    expected = {(1000, False, 7, 1): "f255866dd6d31dabce8038ff27a863b19f09289b75a35bba7f6dc6025dd9d783",
                (300000, True, 3, 2): "1277e3d0dd8270a9ec7995a2e5ed4f27bd54c51eccac66ad6e653921fa053c07",
                (300000, False, 3, None): "c3ee1e5a1703581fea6976b2250679a10975d8c3d1f1f8c06559dd9f641d1c5b",
                (4097, True, 11, 3): "6ab9cdf651a5e268335630ab7e82a3338671f9c65f8b3e44a80b96c0f41708aa"}
    for (n, truncate, seed, threads), digest in expected.items():
        X, comp = d.sample(n, truncate=truncate, seed=seed, threads=threads)
        assert hashlib.sha256(X.tobytes() + comp.tobytes()).hexdigest() == digest, (n, truncate, seed, threads)
    X, comp, proposals = d.mixture_.sample(50000, seed=5, truncate=True, threads=2)
    assert proposals == 51669
    assert hashlib.sha256(X.tobytes() + comp.tobytes()).hexdigest() == \
        "6c43badd64d09dcd70d9364fc6852a408f198c36aced2e9c6bda3fb9b19a96cd"


def test_ctrl_c_interrupts_a_sample(tmp_path, data_dir):
    # 30 million poses on one thread (about 8 s here): KeyboardInterrupt came only when all were drawn.
    code, out, err, seconds = interrupt_script(tmp_path, """
        import sys, time, garrt
        d = garrt.GraspDensity.load(sys.argv[1])
        print("sampling", flush=True)
        t = time.time()
        try:
            X, _ = d.sample(30_000_000, seed=1, threads=1)
            print("finished with", len(X), flush=True)
        except KeyboardInterrupt:
            print("interrupted after %.1f s" % (time.time() - t), flush=True)
            sys.exit(3)
    """, data_dir / "objects" / "mug" / "density.json", "sampling")
    assert code == 3, (out, err)
    assert "interrupted" in out
    assert seconds < 3  # one chunk of 2^18 poses at most; measured 0.03-0.07 s


def test_sampling_on_a_thread_lets_the_main_thread_run(fitted):
    # The conversion into numpy held the GIL: a thread drawing 3 million poses stalled the others
    # for 0.5-1.2 s. The arrays are filled without it now.
    import threading, time
    done = threading.Event()
    worker = threading.Thread(target=lambda: (fitted.sample(3_000_000, seed=1), done.set()))
    worker.start()
    stall, last = 0.0, time.perf_counter()
    while not done.is_set():
        time.sleep(0.001)
        now = time.perf_counter()
        stall, last = max(stall, now - last), now
    worker.join()
    assert stall < 0.25  # measured 0.005 s


@pytest.mark.parametrize("kwargs, name", [({"n_samples": True}, "n_samples"), ({"n_samples": np.bool_(True)}, "n_samples"),
                                          ({"n_samples": 2.0}, "n_samples"), ({"n_samples": 5, "seed": True}, "seed"),
                                          ({"n_samples": 5, "threads": "2"}, "threads"),
                                          ({"n_samples": 5, "truncate": "no"}, "truncate"),
                                          ({"n_samples": 5, "sigma": True}, "sigma"),
                                          ({"n_samples": 5, "orientation_mass": "0.9"}, "orientation_mass")])
def test_sample_refuses_bools_and_wrong_types(fitted, kwargs, name):
    # True is an int to Python: sample(True) drew one pose, truncate="no" truncated.
    with pytest.raises(TypeError, match=rf"^GraspDensity.sample: {name}: expected .*, got .* \((bool|float|str|bool_)\)$"):
        fitted.sample(**kwargs)


@pytest.mark.parametrize("kwargs, name", [({"n_samples": -1}, "n_samples"), ({"n_samples": 5, "seed": -1}, "seed"),
                                          ({"n_samples": 5, "threads": 0}, "threads")])
def test_sample_refuses_values_out_of_range(fitted, kwargs, name):
    with pytest.raises(ValueError, match=f"GraspDensity.sample: {name} must be"):
        fitted.sample(**kwargs)


def test_sklearn_clone_and_pipeline(fitted, validation_poses):
    unfitted = garrt.GraspDensity(seed=7, chains=2, kappa_prior=(5, 4.7))
    c = clone(unfitted)
    assert c is not unfitted and c.get_params() == unfitted.get_params()
    c2 = clone(fitted)
    assert c2.get_params() == fitted.get_params() and not hasattr(c2, "mixture_")
    with pytest.raises(ValueError, match="not fitted"):
        c2.predict(validation_poses[1])
    assert c.set_params(seed=8).seed == 8
    with pytest.raises(ValueError, match="unknown parameter 'sed'"):
        c.set_params(sed=1)
    _, X, truth = validation_poses
    pipe = make_pipeline(FunctionTransformer(lambda A: A), garrt.GraspDensity(seed=3, progress=False))
    labels = pipe.fit(X).predict(X)
    assert adjusted_rand_score(truth, labels) >= 0.99


@pytest.mark.parametrize("X, message", [
    (np.zeros((5, 6)), r"shape \(n, 7\) = x, y, z, qw, qx, qy, qz, got shape \(5, 6\)"),
    (np.array([[0, 0, 0, 1, 0, 0, 0], [0, np.nan, 0, 1, 0, 0, 0]], float), "row 1: column y: not finite"),
    (np.array([[0, 0, 0, 1, 0, 0, 0], [1, 2, 3, 0, 0, 0, 0]], float), "row 1: columns qw,qx,qy,qz: quaternion length 0"),
    (np.zeros((0, 7)), "no poses"),
])
def test_bad_input_raises_value_error(X, message):
    with pytest.raises(ValueError, match=message):
        garrt.GraspDensity(iterations=5, progress=False).fit(X)


def test_bad_options_name_the_option(validation_poses):
    _, X, _ = validation_poses
    with pytest.raises(ValueError, match="mode"):
        garrt.GraspDensity(mode="sideways", progress=False).fit(X)
    with pytest.raises(ValueError, match="iterations"):
        garrt.GraspDensity(iterations=0, progress=False).fit(X)
    with pytest.raises(ValueError, match="kappa_prior"):
        garrt.GraspDensity(kappa_prior=(1, 2, 3), progress=False).fit(X)
    with pytest.raises(ValueError, match='min_weight: expected "auto"'):
        garrt.GraspDensity(min_weight="heavy", progress=False).fit(X)
    with pytest.raises(ValueError, match="min_weight"):
        garrt.GraspDensity(min_weight=1.5, progress=False).fit(X)
    with pytest.raises(TypeError, match=r"^GraspDensity: chains: expected an integer, got 'four' \(str\)$"):
        garrt.GraspDensity(chains="four", progress=False).fit(X)
    with pytest.raises(OSError, match="missing.json"):
        garrt.GraspDensity.load("missing.json")
    with pytest.raises(ValueError, match="components"):
        garrt.GraspDensity.from_json('{"format": "garrt-density", "version": 1, "components": []}')


def test_progress_callback_and_errors_from_it(validation_poses):
    _, X, _ = validation_poses
    seen = []
    with warnings.catch_warnings():  # 120 fixed iterations need not converge; not what this test is about
        warnings.simplefilter("ignore", garrt.ConvergenceWarning)
        garrt.GraspDensity(iterations=120, chains=2, progress=seen.append).fit(X)
    assert [p["iteration"] for p in seen] == [50, 100, 120]
    assert all(len(p["k_per_chain"]) == 2 for p in seen)

    def stop(p):
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        garrt.GraspDensity(iterations=500, progress=stop).fit(X)


def test_ctrl_c_interrupts_a_fit(tmp_path, data_dir):
    code, out, err, seconds = interrupt_script(tmp_path, """
        import sys, time, numpy as np, garrt
        d = garrt.GraspDensity.load(sys.argv[1])
        X, _ = d.sample(20000, seed=1)
        print("fitting", flush=True)
        t = time.time()
        try:
            garrt.GraspDensity(iterations=1000000, progress=False).fit(X)
        except KeyboardInterrupt:
            print("interrupted after %.1f s" % (time.time() - t), flush=True)
            sys.exit(3)
    """, data_dir / "synthetic" / "validation.json", "fitting")
    assert code == 3, err
    assert "interrupted" in out
    assert seconds < 30  # one block of iterations at most


def test_a_fit_that_does_not_converge_warns(validation_poses):
    _, X, _ = validation_poses
    with pytest.warns(garrt.ConvergenceWarning, match="not converged after 8 iterations"):
        d = garrt.GraspDensity(iterations=8, initial_clusters=40, progress=False).fit(X)
    assert d.diagnostics_["converged"] is False


def test_a_record_with_an_infinite_r_hat_saves_loads_and_pickles(validation_poses, tmp_path):
    # Chains each constant over both halves of their last draws but at different K have split-R-hat
    # +inf; the record then held float("inf"), which save(), to_json(), pickle and Scene.plan refused
    # ("record_: not finite: inf"). As in garrt-fit's JSON it is None.
    _, X, _ = validation_poses
    # (The warning's text formatted None with ".3f" and raised TypeError: it now says "not finite".)
    infinite = 0
    for seed in range(1, 21):
        with pytest.warns(garrt.ConvergenceWarning, match="not converged after 10 iterations") as caught:
            # (the thesis's prior of the mean orientations: its 10-iteration chains stop at different K)
            d = garrt.GraspDensity(iterations=10, chains=2, seed=seed, progress=False, mean_prior="data").fit(X[:60])
        rhat = d.diagnostics_["rhat"]
        if any(v is None for v in rhat.values()):
            infinite += 1
            assert "not finite" in str(caught[0].message)
        assert all(v is None or np.isfinite(v) for v in rhat.values()), rhat
        d.save(tmp_path / "d.json")
        again = pickle.loads(pickle.dumps(d))
        assert again.to_json() == d.to_json()
        assert garrt.GraspDensity.load(tmp_path / "d.json").diagnostics_["rhat"] == rhat
    assert infinite > 0  # some seed gave chains at different constant K


def test_a_pose_too_far_for_every_component_is_an_error_not_nan(fitted):
    # At |x| ~ 1e155 every component's squared distance overflows: predict_proba gave a row of NaN.
    X = np.array([[1.0, 2.0, 3.0, 1, 0, 0, 0], [1e155, 0, 5, 1, 0, 0, 0]])
    with pytest.raises(ValueError, match="row 1: the pose at .* has density 0 under every component"):
        fitted.predict_proba(X)
    with pytest.raises(ValueError, match="row 1"):
        fitted.predict(X)
    assert np.isclose(fitted.predict_proba(X[:1]).sum(), 1.0)
    assert fitted.score_samples(X)[1] == -np.inf  # a log density of -inf is the right answer there


def test_parameters_of_the_wrong_type_are_type_errors_naming_them(validation_poses):
    # iterations=2.5 raised RuntimeError "Unable to cast Python instance to C++ type", kappa_prior=5
    # "'int' object is not iterable", and repr() of an array kappa_prior a ValueError; then all were
    # ValueErrors. A wrong type is a TypeError naming the parameter and the type, a wrong value a ValueError.
    _, X, _ = validation_poses
    for params, name, type_name in [({"iterations": 2.5}, "iterations", "float"), ({"chains": 2.0}, "chains", "float"),
                                    ({"seed": True}, "seed", "bool"), ({"kappa_prior": 5}, "kappa_prior", "int"),
                                    ({"kappa_prior": (1, "b")}, "kappa_prior", "tuple"), ({"units": 3}, "units", "int"),
                                    ({"threads": 1.5}, "threads", "float"), ({"min_weight": [0.1]}, "min_weight", "list"),
                                    ({"singletons": 1}, "singletons", "int"), ({"broad_peels": 0}, "broad_peels", "int"),
                                    ({"moves": 3}, "moves", "int"), ({"mode": None}, "mode", "NoneType")]:
        with pytest.raises(TypeError, match=rf"^GraspDensity: {name}: expected .*, got .* \({type_name}\)$"):
            garrt.GraspDensity(**params).fit(X)
    for params, name in [({"iterations": "many"}, "iterations"), ({"singletons": "sometimes"}, "singletons"),
                         ({"kappa_prior": (1, 2, 3)}, "kappa_prior"), ({"min_weight": "heavy"}, "min_weight")]:
        with pytest.raises(ValueError, match=f"^GraspDensity: {name}: expected"):
            garrt.GraspDensity(**params).fit(X)
    # The module's own options: a wrong type is a TypeError, an integer out of range a ValueError.
    with pytest.raises(TypeError, match=r"^GraspDensity: burn_in: expected an integer, got 2.5 \(float\)$"):
        garrt._garrt.fit(X, None, {"burn_in": 2.5, "threads": 1}, "cm", None)
    with pytest.raises(TypeError, match=r'^GraspDensity: iterations: expected "auto" or an integer, got 2.5'):
        garrt._garrt.fit(X, None, {"iterations": 2.5, "threads": 1}, "cm", None)
    with pytest.raises(TypeError, match=r"^GraspDensity: broad_peels: expected True or False, got 1 \(int\)$"):
        garrt._garrt.fit(X, None, {"broad_peels": 1, "threads": 1}, "cm", None)
    with pytest.raises(ValueError, match=r"^GraspDensity: chains: must be an integer in \[-2147483648, 2147483647\]"):
        garrt._garrt.fit(X, None, {"chains": 2**40, "threads": 1}, "cm", None)
    d = garrt.GraspDensity(kappa_prior=np.array([5, 4.7]), seed=np.int64(3), iterations=np.int64(20), progress=False)
    assert "kappa_prior=array" in repr(d)
    with pytest.warns(garrt.ConvergenceWarning):  # 20 iterations: too few for the rule's ESS
        assert d.fit(X).n_components_ >= 1


@pytest.mark.parametrize("params, name", [
    ({"iterations": 2**31}, "iterations"), ({"iterations": 2**70}, "iterations"), ({"iterations": -3}, "iterations"),
    ({"max_iterations": 2**31}, "max_iterations"), ({"max_iterations": 0}, "max_iterations"),
    ({"min_iterations": -1}, "min_iterations"), ({"min_iterations": 0}, "min_iterations"),
    ({"min_iterations": 2**31}, "min_iterations"), ({"chains": 0}, "chains"), ({"chains": 65}, "chains"),
    ({"threads": 0}, "threads"), ({"threads": 1025}, "threads"), ({"seed": -1}, "seed"), ({"seed": 2**64}, "seed"),
    ({"initial_clusters": 0}, "initial_clusters"), ({"initial_clusters": 100001}, "initial_clusters")])
def test_integer_parameters_have_garrt_fits_limits(validation_poses, params, name):
    # iterations=2**31 was clamped to 2**30 (garrt-fit refuses it, exit 2), 2**70 a RuntimeError
    # "Unable to cast Python instance to C++ type"; min_iterations=-1 said "must be >= 1".
    _, X, _ = validation_poses
    with pytest.raises(ValueError, match=rf"^GraspDensity: {name}: must be .*integer in \[\d+, \d+\], got"):
        garrt.GraspDensity(progress=_must_not_start, **params).fit(X)


def _must_not_start(progress):
    raise AssertionError("the fit started (a count of 2**31 ran for 2**30 iterations)")


def test_integer_limits_are_garrt_fits(validation_poses, run_tool):
    path, X, _ = validation_poses
    for flag, value in [("--iterations", 2**31), ("--max-iterations", 2**31), ("--min-iterations", 0),
                        ("--chains", 65), ("--threads", 1025), ("--seed", 2**64), ("--initial-clusters", 100001)]:
        assert run_tool("garrt-fit", path, "-o", "/dev/null", flag, value, "-q", check=False).returncode == 2, flag
    # The largest values are accepted (garrt-fit takes them too).
    with pytest.warns(garrt.ConvergenceWarning):
        d = garrt.GraspDensity(iterations=5, seed=2**64 - 1, chains=64, threads=2, max_iterations=2**31 - 1,
                               progress=False).fit(X[:40])
    assert d.record_["seed"] == 2**64 - 1
    # The module itself no longer clamps a count (nor fails to cast one).
    for options in [{"iterations": 2**31}, {"iterations": 2**70}, {"burn_in": 2**40}]:
        with pytest.raises(ValueError, match=next(iter(options))):
            garrt._garrt.fit(X, None, dict(options, threads=1), "cm", _must_not_start)


def test_sample_has_garrt_samples_limits(fitted, tmp_path, run_tool):
    # seed=2**64 was pybind11's TypeError dump, n_samples=2**63 "ValueError: vector::reserve".
    for kwargs, name in [({"n_samples": 2, "seed": 2**64}, "seed"), ({"n_samples": 2**63}, "n_samples"),
                         ({"n_samples": 2**40 + 1}, "n_samples"), ({"n_samples": 2, "threads": 1025}, "threads")]:
        with pytest.raises(ValueError, match=rf"GraspDensity.sample: {name} must be .*integer in \[\d+, \d+\]"):
            fitted.sample(**kwargs)
    fitted.save(tmp_path / "d.json")
    out = tmp_path / "s.csv"
    run_tool("garrt-sample", tmp_path / "d.json", "-n", 5, "--seed", 2**64 - 1, "-q", "-o", out)
    assert np.array_equal(fitted.sample(5, seed=2**64 - 1)[0], read_pose_csv(out)[1][:, :7])
    assert run_tool("garrt-sample", tmp_path / "d.json", "-n", 2**40 + 1, "-q", "-o", out, check=False).returncode == 2


_SPEC = {"format": "garrt-density", "version": 1,
         "components": [{"weight": 1, "position": {"mean": [0, 0, 0], "covariance": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
                         "orientation": {"mean": [1, 0, 0, 0], "kappa": 1}}]}


@pytest.mark.parametrize("fit", [{"settings": None}, {"settings": "mode"}, {"settings": {"kappa_prior": 3}},
                                 {"diagnostics": "x"}, {"settings": {"kappa_prior": "5,4.7"}},
                                 {"settings": {"chains": True, "iterations": [1], "mode": 3, "max_iterations": 2**40,
                                               "singletons": "sometimes", "broad_peels": "yes",
                                               "min_weight": "much"}, "seed": True},
                                 {"seed": -5}, {"diagnostics": None, "iterations_per_chain": "many"}])
def test_density_files_with_an_unusual_fit_record_load(fit, tmp_path, run_tool):
    # The fit record is free-form (docs/formats.md): these raised TypeError or ValueError, or gave
    # kappa_prior ('5', ',', '4', '.', '7'). Settings that are not well-formed keep the defaults.
    text = json.dumps(dict(_SPEC, fit=fit))
    (tmp_path / "d.json").write_text(text)
    defaults = garrt.GraspDensity().get_params()
    for d in (garrt.GraspDensity.from_json(text), garrt.GraspDensity.load(tmp_path / "d.json")):
        assert d.n_components_ == 1
        assert d.record_ == fit  # kept as read
        assert d.get_params() == defaults
        assert isinstance(d.diagnostics_, dict)
        assert np.isfinite(d.score_samples(np.array([[0, 0, 0, 1, 0, 0, 0.0]]))).all()
    run_tool("garrt-sample", tmp_path / "d.json", "-n", 3, "-q", "-o", tmp_path / "s.csv")  # as garrt-sample reads it
    # Well-formed settings still give the parameters.
    good = garrt.GraspDensity.from_json(json.dumps(dict(_SPEC, fit={"settings": {"kappa_prior": [5, 4.7], "chains": 2},
                                                                   "seed": 9})))
    assert good.kappa_prior == (5, 4.7) and good.chains == 2 and good.seed == 9


def test_not_fitted_is_sklearns_not_fitted_error(validation_poses):
    from sklearn.exceptions import NotFittedError
    _, X, _ = validation_poses
    assert garrt.NotFittedError is NotFittedError and issubclass(NotFittedError, (ValueError, AttributeError))
    for method in ("predict", "predict_proba", "score_samples", "score"):
        with pytest.raises(NotFittedError, match="not fitted"):
            getattr(garrt.GraspDensity(), method)(X)
    with pytest.raises(NotFittedError):
        garrt.GraspDensity().sample(3)


def test_fit_errors_name_the_python_parameters(validation_poses):
    # They said --max-iterations, --kappa-prior, --min-weight (garrt-fit's flags).
    _, X, _ = validation_poses
    for params, message in [({"min_weight": 1.5}, r"^GraspDensity: min_weight: must be auto or in \[0, 1\)"),
                            ({"kappa_prior": (1, 2)}, r"^GraspDensity: kappa_prior: needs a > b > 0"),
                            ({"kappa_prior": (1e9, 2)}, r"^GraspDensity: kappa_prior: a must be at most"),
                            ({"min_iterations": 300, "max_iterations": 200},
                             r"^GraspDensity: min_iterations: must not exceed max_iterations: got min_iterations 300"),
                            ({"moves": "split-merge", "mode": "position"}, r"^GraspDensity: moves: split-merge samples")]:
        with pytest.raises(ValueError, match=message) as e:
            garrt.GraspDensity(progress=False, **params).fit(X)
        assert "--" not in str(e.value), str(e.value)


@pytest.mark.parametrize("params, name", [({"kappa_prior": (True, 1)}, "kappa_prior"),
                                          ({"kappa_prior": (5, np.bool_(False))}, "kappa_prior"),
                                          ({"min_weight": True}, "min_weight"), ({"progress": "yes"}, "progress"),
                                          ({"progress": 1}, "progress")])
def test_bools_and_wrong_types_are_refused(validation_poses, params, name):
    # kappa_prior=(True, 1) was a = 1, progress="yes" a terminal line.
    _, X, _ = validation_poses
    with pytest.raises(TypeError, match=f"^GraspDensity: {name}: expected"):
        garrt.GraspDensity(**params).fit(X)
    with pytest.raises(TypeError, match=r"kappa_prior: expected a list of numbers, got \[True, 1\] \(list\)"):
        garrt._garrt.fit(X, None, {"kappa_prior": [True, 1], "threads": 1}, "cm", None)


def _nested(levels):
    """A JSON value of ``levels`` nested arrays: [[[...]]]."""
    return "[" * levels + "]" * levels


def _deep_list(levels):
    """``levels`` nested lists, built without recursion."""
    v = []
    for _ in range(levels - 1):
        v = [v]
    return v


def test_density_files_nested_too_deeply_are_refused_naming_the_file(tmp_path):
    # garrt-sample refuses JSON nested deeper than 1000 levels; the package said so too, but a fit
    # record nested less deeply than that (accepted by the tools) was a bare RecursionError of json.loads.
    path = tmp_path / "deep.json"
    path.write_text("[" * 100000)
    with pytest.raises(ValueError, match=r"deep.json: JSON nested deeper than 1000 levels"):
        garrt.GraspDensity.load(path)
    with pytest.raises(ValueError, match=r"^<string>: JSON nested deeper than 1000 levels"):
        garrt.GraspDensity.from_json("[" * 100000)
    text = json.dumps(dict(_SPEC, fit={}))
    path.write_text(text.replace('"fit": {}', '"fit": ' + _nested(1000)))
    with pytest.raises(ValueError, match=r"deep.json: JSON nested deeper than 1000 levels"):
        garrt.GraspDensity.load(path)


def test_a_fit_record_as_deep_as_the_tools_read_loads_saves_and_pickles(tmp_path, run_tool):
    # 999 levels in the fit record, 1000 in the file: garrt-sample reads it; load() and from_json()
    # raised RecursionError (json.loads), save() and pickle would have too.
    text = json.dumps(dict(_SPEC, fit={})).replace('"fit": {}', '"fit": ' + _nested(999))
    (tmp_path / "d.json").write_text(text)
    run_tool("garrt-sample", tmp_path / "d.json", "-n", 3, "-q", "-o", tmp_path / "s.csv")
    for d in (garrt.GraspDensity.load(tmp_path / "d.json"), garrt.GraspDensity.from_json(text)):
        assert d.n_components_ == 1 and isinstance(d.record_, list)
        d.save(tmp_path / "again.json")
        run_tool("garrt-sample", tmp_path / "again.json", "-n", 3, "-q", "-o", tmp_path / "s.csv")
        copy_ = pickle.loads(pickle.dumps(d))
        assert copy_.to_json() == d.to_json() and copy.deepcopy(d).to_json() == d.to_json()


def test_a_fit_record_that_cannot_be_written_is_a_clear_error(fitted, tmp_path):
    # One level more than a density file may hold, a record containing itself (a crash, or a
    # RecursionError), NaN (written as NaN, which is not JSON: a RuntimeError from the C++ parser).
    d = copy.deepcopy(fitted)
    loop = {}
    loop["self"] = loop
    for record, error, message in [(_deep_list(999), None, None),
                                   (_deep_list(1000), ValueError, r"^record_: nested deeper than 1000 levels"),
                                   (loop, ValueError, r"^record_: nested deeper than 1000 levels .*contains itself"),
                                   ({"x": float("nan")}, ValueError, r"^record_: not finite: nan"),
                                   ({"x": 2**64}, ValueError, r"^record_: an integer beyond 64 bits"),
                                   ({1: "x"}, TypeError, r"^record_: a key is int 1; JSON keys are str"),
                                   ({"x": object()}, TypeError, r"^record_: a object cannot be written as JSON")]:
        d.record_ = record
        if error is None:
            d.save(tmp_path / "ok.json")
            continue
        for write in (lambda: d.save(tmp_path / "bad.json"), d.to_json):
            with pytest.raises(error, match=message):
                write()
    assert not (tmp_path / "bad.json").exists()


def test_file_names_of_any_bytes_wrong_types_and_nul_bytes(fitted, tmp_path):
    # A str name with bytes that are not UTF-8 (as os.listdir gives it) was pybind11's "incompatible
    # function arguments" TypeError; a NUL byte opened the file named by the part before it.
    name = os.fsdecode(os.fsencode(str(tmp_path)) + b"/\xff.json")
    fitted.save(name)
    assert os.path.exists(name) and garrt.GraspDensity.load(name).to_json() == fitted.to_json()
    missing = os.fsdecode(os.fsencode(str(tmp_path)) + b"/\xfe.json")
    with pytest.raises(OSError, match="cannot open") as e:
        garrt.GraspDensity.load(missing)
    assert missing in str(e.value)  # the name as given, not a UnicodeDecodeError
    (tmp_path / "d.json").write_text("{}")
    with pytest.raises(ValueError, match="NUL byte"):
        garrt.GraspDensity.load(str(tmp_path / "d.json") + "\0.x")
    for call in (garrt.GraspDensity.load, fitted.save):
        with pytest.raises(TypeError, match=r"path: expected a file name .*, got \['a'\] \(list\)"):
            call(["a"])
    with pytest.raises(OSError, match="Is a directory"):
        garrt.GraspDensity.load(tmp_path)
    with pytest.raises(OSError, match=r"is a directory, not a file"):  # was: the whole write, then "cannot rename"
        fitted.save(tmp_path)
    with pytest.raises(ValueError, match="units: not valid UTF-8 text"):  # pybind11's TypeError dump
        garrt.GraspDensity(units="c\udcffm", progress=False).fit(np.zeros((3, 7)) + [0, 0, 0, 1, 0, 0, 0])


def test_hostile_arrays_and_sampling_arguments(fitted):
    with pytest.raises(ValueError, match=r"^GraspDensity.predict_proba: X: not an array of numbers"):  # named nothing
        fitted.predict([["a"] * 7])
    with pytest.raises(ValueError, match=r"^GraspDensity.predict_proba: X: not an array of numbers"):
        fitted.predict([[1, 2], [3]])
    with pytest.raises(TypeError, match=r"^GraspDensity.predict_proba: X: expected an array of real numbers"):
        fitted.predict(np.ones((1, 7)) * 1j)  # the imaginary parts were dropped with a warning
    with pytest.raises(ValueError, match="GraspDensity.score: no poses"):  # was NaN and a RuntimeWarning
        fitted.score(np.zeros((0, 7)))
    assert fitted.predict_proba(np.zeros((0, 7))).shape == (0, fitted.n_components_)
    for kwargs, message in [({"sigma": float("nan")}, "sigma must be a finite number > 0, got nan"),
                            ({"sigma": float("inf"), "truncate": True}, "sigma must be a finite number > 0"),
                            ({"sigma": 0}, "sigma must be"), ({"orientation_mass": 1.0}, r"orientation_mass must be in \(0, 1\)"),
                            ({"orientation_mass": float("nan")}, "orientation_mass must be in")]:
        with pytest.raises(ValueError, match="^GraspDensity.sample: " + message):  # "TruncatedSampler: ..."
            fitted.sample(5, **kwargs)


def test_mean_prior_is_a_parameter_recorded_and_read_back(tmp_path):
    # 30 poses of one grasp family (kappa = 100): one component under the uniform prior of the
    # mean orientations (the default), many one-pose components under the thesis's ("data").
    rng = np.random.default_rng(4)
    p = rng.normal([20.0, 0.0, 5.0], 0.5, size=(30, 3))
    q = np.array([0.0, 0.707, 0.707, 0.0]) + rng.normal(0.0, 0.07, size=(30, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    d = garrt.GraspDensity(progress=False).fit(positions=p, quaternions=q)
    assert d.n_components_ == 1 and d.diagnostics_["converged"]
    assert d.record_["settings"]["mean_prior"] == "uniform"
    assert garrt.GraspDensity.from_json(d.to_json()).get_params()["mean_prior"] == "uniform"
    thesis = garrt.GraspDensity(mean_prior="data", iterations=600, progress=False)
    with warnings.catch_warnings():  # whether its chains agree by then is not the point here
        warnings.simplefilter("ignore", garrt.ConvergenceWarning)
        thesis.fit(positions=p, quaternions=q)
    assert thesis.n_components_ > 5
    thesis.save(tmp_path / "t.json")
    assert garrt.GraspDensity.load(tmp_path / "t.json").mean_prior == "data"
    # A record of a fit before the parameter existed was fitted under the thesis's prior.
    record = json.loads(d.to_json())
    del record["fit"]["settings"]["mean_prior"]
    assert garrt.GraspDensity.from_json(json.dumps(record)).mean_prior == "data"
    with pytest.raises(ValueError, match="mean_prior"):
        garrt.GraspDensity(mean_prior="vmf", progress=False).fit(positions=p, quaternions=q)
