"""garrt.Mixture: its methods name the argument of a wrong type (TypeError) as the rest of the
package does (pybind11 said "incompatible function arguments" and named none), and refuse wrong
values with a ValueError."""

import numpy as np
import pytest

import garrt


def parameters():
    return dict(weights=[0.5, 0.5], means=[[0, 0, 0], [10, 0, 0]], covariances=[np.eye(3), np.eye(3)],
                orientation_means=[[1, 0, 0, 0], [0, 1, 0, 0]], kappas=[20.0, 40.0])


@pytest.fixture(scope="module")
def mixture():
    return garrt.Mixture(**parameters())


POSES = np.array([[0, 0, 0, 1, 0, 0, 0], [10, 0, 0, 0, 1, 0, 0.0]])
TYPE_ERROR = r"^{}: expected .*, got .* \({}\)$"


def test_a_mixture_from_parameters_and_from_a_fit_is_one_class(mixture, data_dir):
    assert isinstance(mixture, garrt.Mixture) and mixture.size == 2 and mixture.units == "cm"
    assert np.array_equal(mixture.weights, [0.5, 0.5]) and mixture.orientation_model == "antipodal-vmf"
    loaded = garrt.GraspDensity.load(data_dir / "synthetic" / "validation.json")
    assert isinstance(loaded.mixture_, garrt.Mixture)
    assert np.array_equal(loaded.mixture_.log_pdf(POSES), loaded.score_samples(POSES))


def test_the_methods_still_compute(mixture, tmp_path):
    assert np.argmax(mixture.membership(POSES), axis=1).tolist() == [0, 1]
    assert np.array_equal(mixture.log_pdf(POSES[:, :3], POSES[:, 3:]), mixture.log_pdf(POSES))
    X, comp, proposals = mixture.sample(50, 3, False, 3.0, 0.997, 1)  # the binding's positional order
    assert X.shape == (50, 7) and comp.shape == (50,) and proposals >= 50
    assert np.array_equal(mixture.sample(50, seed=3, threads=2)[0], X)
    mixture.write(tmp_path / "m.json", {"note": "hand-made"})
    back = garrt.GraspDensity.load(tmp_path / "m.json")
    assert back.record_ == {"note": "hand-made"} and np.array_equal(back.score_samples(POSES), mixture.log_pdf(POSES))
    assert garrt.GraspDensity.from_json(mixture.to_json()).mixture_.size == 2


@pytest.mark.parametrize("name, value, kind", [("weights", "0.5", "str"), ("means", b"0 0 0", "bytes"),
                                               ("covariances", 1j, "complex"),
                                               ("orientation_model", 1, "int"), ("units", None, "NoneType"),
                                               ("frame", b"object", "bytes")])
def test_the_constructor_names_an_argument_of_the_wrong_type(name, value, kind):
    with pytest.raises(TypeError, match=TYPE_ERROR.format(f"Mixture: {name}", kind)):
        garrt.Mixture(**{**parameters(), name: value})


@pytest.mark.parametrize("name, value, message", [("kappas", [20.0, np.nan], "kappa"), ("weights", [0.5, -0.5], "weight"),
                                                  ("orientation_model", "gaussian", "gaussian"),
                                                  ("means", [[0, 0, 0]], "expected weights"),
                                                  ("means", [["a", 0, 0]] * 2, "^Mixture: means: not an array of numbers")])
def test_the_constructor_refuses_wrong_values(name, value, message):
    with pytest.raises(ValueError, match=message):
        garrt.Mixture(**{**parameters(), name: value})


@pytest.mark.parametrize("method", ["log_pdf", "membership"])
def test_pose_methods_name_an_argument_of_the_wrong_type(mixture, method):
    with pytest.raises(TypeError, match=TYPE_ERROR.format(f"Mixture.{method}: positions", "str")):
        getattr(mixture, method)("poses.csv")
    with pytest.raises(TypeError, match=TYPE_ERROR.format(f"Mixture.{method}: quaternions", "bytes")):
        getattr(mixture, method)(POSES[:, :3], b"1 0 0 0")
    with pytest.raises(TypeError, match=f"^Mixture.{method}: quaternions: not an array of numbers: .*'dict'"):
        getattr(mixture, method)(POSES[:, :3], {"w": 1})


@pytest.mark.parametrize("method", ["log_pdf", "membership"])
def test_pose_methods_refuse_wrong_values(mixture, method):
    bad = POSES.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="row 1: column z: not finite: nan"):
        getattr(mixture, method)(bad)
    with pytest.raises(ValueError, match=r"Mixture.{}: positions: expected an array of shape \(n, 7\), got shape \(2, 6\)".format(method)):
        getattr(mixture, method)(POSES[:, :6])
    with pytest.raises(ValueError, match="Mixture.{}: positions: not an array of numbers".format(method)):
        getattr(mixture, method)([[0, 0, "zero", 1, 0, 0, 0]])


@pytest.mark.parametrize("kwargs, name, kind", [({"n": 2.0}, "n", "float"), ({"n": True}, "n", "bool"),
                                                ({"n": 5, "seed": "1"}, "seed", "str"),
                                                ({"n": 5, "truncate": 1}, "truncate", "int"),
                                                ({"n": 5, "sigma": None}, "sigma", "NoneType"),
                                                ({"n": 5, "orientation_mass": "0.9"}, "orientation_mass", "str"),
                                                ({"n": 5, "threads": 1.0}, "threads", "float")])
def test_sample_names_an_argument_of_the_wrong_type(mixture, kwargs, name, kind):
    with pytest.raises(TypeError, match=TYPE_ERROR.format(f"Mixture.sample: {name}", kind)):
        mixture.sample(**kwargs)


@pytest.mark.parametrize("kwargs, message", [({"n": -1}, r"n must be an integer in \[0, "),
                                             ({"n": 5, "seed": -1}, r"seed must be an integer in \[0, "),
                                             ({"n": 5, "threads": 0}, r"threads must be None or an integer in \[1, 1024\]"),
                                             ({"n": 5, "sigma": np.nan}, "sigma must be a finite number > 0, got nan"),
                                             ({"n": 5, "orientation_mass": 1.0}, r"orientation_mass must be in \(0, 1\)")])
def test_sample_refuses_wrong_values(mixture, kwargs, message):
    with pytest.raises(ValueError, match="^Mixture.sample: " + message):
        mixture.sample(**kwargs)


def test_files_and_json_name_an_argument_of_the_wrong_type(mixture, tmp_path):
    with pytest.raises(TypeError, match=TYPE_ERROR.format("Mixture.write: path", "int")):
        mixture.write(3)
    with pytest.raises(TypeError, match=r"^Mixture.write: fit: a set cannot be written as JSON"):
        mixture.write(tmp_path / "m.json", {"s": {1, 2}})
    with pytest.raises(TypeError, match=r"^Mixture.to_json: fit: a key is int 1; JSON keys are str"):
        mixture.to_json({1: "one"})


def test_files_and_json_refuse_wrong_values(mixture, tmp_path):
    with pytest.raises(ValueError, match="^Mixture.write: path: a file name cannot contain a NUL byte"):
        mixture.write("m\0.json")
    with pytest.raises(ValueError, match="^Mixture.to_json: fit: not finite: nan"):
        mixture.to_json({"x": float("nan")})
    assert not (tmp_path / "m.json").exists()


def test_log_pdf_and_membership_name_the_wrong_shape(mixture):
    X = np.zeros((5, 7))
    X[:, 3] = 1.0
    for f in (mixture.log_pdf, mixture.membership):
        with pytest.raises(ValueError, match=r"positions: expected an array of shape \(n, 7\), got shape \(5, 3\)"):
            f(X[:, :3])
        with pytest.raises(ValueError, match=r"quaternions: expected an array of shape \(5, 4\), got shape \(4, 4\)"):
            f(X[:, :3], X[:4, 3:])
        assert f(X[:, :3], X[:, 3:]).shape[0] == 5
