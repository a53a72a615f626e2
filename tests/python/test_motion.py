"""garrt.motion.analyse: the per-trial table and the accepted final poses."""

import numpy as np
import pytest

import garrt

TRIALS_COLUMNS = ["subject", "group", "affected_side", "target", "trial", "accepted", "reason", "detail",
                  "onset_s", "peak_speed_s", "offset_s", "closure_s", "closure_threshold", "movement_time_s",
                  "peak_speed", "time_to_peak_s", "velocity_peaks", "movement_units", "sparc", "ldlj",
                  "trunk_displacement", "path_length_ratio", "hand_peak_angular_speed_deg_s",
                  "x", "y", "z", "qw", "qx", "qy", "qz"]


def test_analyse_shipped_recordings(data_dir):
    a = garrt.motion.analyse(data_dir / "recordings" / "recordings.csv", data_dir / "recordings" / "targets.csv")
    assert a.columns == TRIALS_COLUMNS  # as trials.csv (docs/formats.md)
    accepted = a.trials["accepted"] == 1
    assert accepted.sum() == a.accepted == len(a.poses) > 0
    assert len(a) > a.accepted  # the shipped file has rejected trials too, each with its reason
    assert all(r != "" for r, ok in zip(a.trials["reason"], accepted) if not ok)
    table_poses = np.column_stack([a.trials[c] for c in ("x", "y", "z", "qw", "qx", "qy", "qz")])[accepted]
    assert np.allclose(a.poses, table_poses, rtol=0, atol=1e-9)  # trials.csv rounds to 1e-12
    assert np.allclose(np.linalg.norm(a.poses[:, 3:], axis=1), 1.0)
    assert a.units == "cm"
    groups = sorted(set(a.pose_info["group"]))
    assert groups == ["control", "patient"]
    assert sum(len(a.poses_of(g)) for g in groups) == len(a.poses)
    assert len(a.poses_of("no-such-group")) == 0
    assert np.all(a.trials["movement_time_s"][accepted] > 0)
    # Labels and texts are lists of str by name (a numeric "trial" column came back as floats).
    for c in ("subject", "group", "affected_side", "target", "trial", "reason", "detail"):
        assert isinstance(a.trials[c], list) and all(isinstance(v, str) for v in a.trials[c]), c


def test_analyse_bad_input(tmp_path, data_dir):
    bad = tmp_path / "rec.csv"
    bad.write_text("not,a,recording\n1,2,3\n")
    with pytest.raises(ValueError, match="rec.csv"):
        garrt.motion.analyse(bad, data_dir / "recordings" / "targets.csv")
    with pytest.raises(ValueError, match="unknown option"):
        garrt.motion.analyse(bad, data_dir / "recordings" / "targets.csv", cutof_hz=3)
    rec = data_dir / "recordings" / "recordings.csv"
    with pytest.raises(ValueError, match=r"filter_order must lie in \[1, 8\]"):  # order 20 gave "peak speed -nan"
        garrt.motion.analyse(rec, data_dir / "recordings" / "targets.csv", filter_order=20)
    with pytest.raises(ValueError, match="wrist_sensor and hand_sensor both name sensor 'M1'"):
        garrt.motion.analyse(rec, data_dir / "recordings" / "targets.csv", wrist_sensor="M1")
    with pytest.raises(OSError):
        garrt.motion.analyse(tmp_path / "missing.csv", data_dir / "recordings" / "targets.csv")


def test_a_subject_starting_with_hash_is_not_a_comment(tmp_path, data_dir):
    # trials.csv quotes a field "#P01" at the start of a line; the parser took those rows for comments
    # (after the quotes were removed) and the trials vanished.
    lines = (data_dir / "recordings" / "recordings.csv").read_text().splitlines(keepends=True)
    header = [l for l in lines if l.startswith("#")] + [next(l for l in lines if l.startswith("subject,"))]
    rows = [l for l in lines if l.startswith("P01,")]
    (tmp_path / "plain.csv").write_text("".join(header + rows))
    (tmp_path / "hash.csv").write_text("".join(header + ['"#P01"' + r[len("P01"):] for r in rows]))
    targets = (data_dir / "recordings" / "targets.csv").read_text()  # P01 has targets of its own
    (tmp_path / "hash_targets.csv").write_text(targets.replace("\nP01,", '\n"#P01",'))
    plain = garrt.motion.analyse(tmp_path / "plain.csv", data_dir / "recordings" / "targets.csv")
    hashed = garrt.motion.analyse(tmp_path / "hash.csv", tmp_path / "hash_targets.csv")
    assert len(plain) > 0 and len(hashed) == len(plain)
    assert set(plain.trials["subject"]) == {"P01"} and set(hashed.trials["subject"]) == {"#P01"}
    assert hashed.accepted == plain.accepted and np.array_equal(hashed.poses, plain.poses)
    assert set(hashed.pose_info["subject"]) == ({"#P01"} if hashed.accepted else set())


def test_analyse_refuses_bools(data_dir):
    # sampling_rate=True was read as 1 Hz.
    rec, targets = data_dir / "recordings" / "recordings.csv", data_dir / "recordings" / "targets.csv"
    for name in ("sampling_rate", "cutoff_hz", "filter_order", "max_gap"):
        with pytest.raises(TypeError, match=rf"garrt.motion.analyse: {name}: expected (a number|an integer), got True \(bool\)"):
            garrt.motion.analyse(rec, targets, **{name: True})


def test_analyse_refuses_a_bad_sampling_rate_and_names_wrong_paths(data_dir, tmp_path):
    # sampling_rate=nan (or -5) was silently ignored for files whose header gives the rate.
    rec, targets = data_dir / "recordings" / "recordings.csv", data_dir / "recordings" / "targets.csv"
    for rate in (float("nan"), -5.0, 0, float("inf")):
        with pytest.raises(ValueError, match=r"garrt.motion.analyse: sampling_rate: must be a finite number > 0"):
            garrt.motion.analyse(rec, targets, sampling_rate=rate)
    with pytest.raises(TypeError, match=r"garrt.motion.analyse: recordings: expected a file name .*\(int\)"):
        garrt.motion.analyse(3, targets)
    with pytest.raises(OSError, match="Is a directory"):
        garrt.motion.analyse(tmp_path, targets)
