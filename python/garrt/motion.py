"""Reach-to-grasp recordings: the per-trial analysis of garrt-stroke (docs/motion.md)."""

import csv
import io

import numpy as np

from . import _garrt
from ._args import reading as _reading, path as _path


# trials.csv's labels and texts: lists of str whatever they hold (an all-numeric subject column, or
# reason / detail when every trial was accepted, came back as float arrays).
_TEXT_COLUMNS = ("subject", "group", "affected_side", "target", "trial", "reason", "detail")


def _records(text):
    """The lines of a CSV text without its comments: lines whose raw text starts with '#', outside
    a quoted field (a quoted subject "#P01" is a field, not a comment: its trials vanished)."""
    quoted = False  # inside a quoted field that runs over a line break
    for line in io.StringIO(text):
        if not quoted and line.startswith("#"):
            continue
        if line.count('"') % 2:
            quoted = not quoted
        yield line


class TrialAnalysis:
    """The analysis of a recordings file.

    ``trials``: the per-trial table, a dict column -> numpy array (numbers) or list of str (the labels
    subject, group, affected_side, target, trial and the texts reason, detail, always), with
    the columns and order of trials.csv; ``columns``: the column names; ``poses``: (m, 7) final
    wrist poses x, y, z, qw, qx, qy, qz of the accepted trials (target frame, the recording's
    ``units``), ready for ``GraspDensity().fit``; ``pose_info``: per pose, its subject, group,
    affected_side, target and trial; ``poses_of(group)`` the poses of one group."""

    def __init__(self, out):
        rows = [r for r in csv.reader(_records(out["trials_csv"])) if r]
        self.columns = rows[0]
        body = rows[1:]
        self.trials = {}
        for c, name in enumerate(self.columns):
            values = [r[c] for r in body]
            if name in _TEXT_COLUMNS:  # by name, not by content: subjects "01" and "1" stay apart
                self.trials[name] = values
                continue
            try:
                self.trials[name] = np.array([float(v) if v != "" else np.nan for v in values])
            except ValueError:
                self.trials[name] = values
        self.poses = out["poses"]
        self.pose_info = {name: [row[i] for row in out["pose_values"]] for i, name in enumerate(out["pose_columns"])}
        self.units = out["units"]
        self.accepted = out["accepted"]

    def poses_of(self, group):
        """The accepted final poses of one group (e.g. "patient", "control")."""
        mask = np.array([g == group for g in self.pose_info.get("group", [])], dtype=bool)
        return self.poses[mask] if mask.size else self.poses[:0]

    def __len__(self):
        return len(next(iter(self.trials.values()))) if self.trials else 0

    def __repr__(self):
        return f"TrialAnalysis({len(self)} trials, {self.accepted} accepted, units {self.units})"


def analyse(recordings, targets, **options):
    """Analyses every trial of a recordings CSV against a targets CSV (garrt-stroke's first step).

    Options: wrist_sensor, hand_sensor, trunk_sensor, filter_order, cutoff_hz, min_peak_speed (m/s),
    max_gap (s), and sampling_rate / units for files whose header lacks them."""
    names = (_path(recordings, "garrt.motion.analyse: recordings"), _path(targets, "garrt.motion.analyse: targets"))
    return TrialAnalysis(_reading(lambda: _garrt.analyse_motion(*names, options), recordings, targets))
