"""rbd.simulate and rbd.compare: the simulator's runs from Python."""

import json
import re

import numpy as np
import pytest

import rbd
from conftest import ROBOTS, SCENARIOS

PAPER = SCENARIOS / "paper.json"

# the keys a comparison reads; the rest of the contract is the CLI's (test_controller.py
# compares the whole summary with `rbd-sim run --json`)
SUMMARY_KEYS = {
    "method", "status", "peak_torque", "peak_torque_time", "peak_torque_joint", "rms_torque",
    "peak_stability_index", "branch_flips", "aspect_switches", "steps", "simulated_time",
}


def test_paper_comparison_from_python():
    runs = rbd.compare(PAPER)
    # labels carry the parameters (`damped-torque:beta=0.5`)
    assert [label.split(":")[0] for label in runs] == [
        "minimum-norm", "hollerbach-suh", "inertia-weighted", "norm-switching", "damped-torque",
        "damped-null-space", "unweighted-null-space", "stability-switching",
    ]
    for label, run in runs.items():
        assert SUMMARY_KEYS <= set(run.summary), label
        assert run.summary["method"] == label
    paper = runs["stability-switching"].summary
    # the paper's method holds the peak near 130 N·m; the pseudoinverse needs ≈1400 N·m
    # (the band of docs/paper-reproduction.md and the Rust tests: [100, 170) N·m)
    assert 100 <= paper["peak_torque"] < 170 and paper["status"] == "completed"
    assert 1000 < runs["minimum-norm"].summary["peak_torque"] < 2000
    assert len(paper["aspect_switches"]) == 1


def test_compare_in_parallel_equals_serial():
    methods = ["minimum-norm", "stability-switching", "damped-null-space"]
    serial = rbd.compare(PAPER, methods, threads=1)
    parallel = rbd.compare(PAPER, methods, threads=3)
    assert list(serial) == list(parallel)
    assert [label.split(":")[0] for label in serial] == methods
    for m in serial:
        assert serial[m].summary == parallel[m].summary
        for name, column in serial[m].columns.items():
            assert np.array_equal(column, parallel[m].columns[name]), (m, name)


def test_columns_are_the_csv_columns():
    run = rbd.simulate(PAPER, "stability-switching")
    names = list(run.columns)
    assert names[:4] == ["t", "q_joint1", "q_joint2", "q_joint3"]
    assert names[-1] == "manipulability"
    assert {"tau_joint1", "tip_x", "e_x", "e_y", "position_error", "stability_index", "rank", "minor_1-2"} <= set(names)
    assert run.columns["homogeneous_applied"].dtype == bool
    assert run.columns["rank"].dtype == np.int64
    assert np.all(run.columns["rank"] == 2)
    steps = run.summary["steps"]
    assert all(len(c) == steps for c in run.columns.values())


def test_overrides_and_dicts():
    short = rbd.simulate(PAPER, "minimum-norm", duration=0.5, step=0.001)
    assert short.summary["steps"] == 501
    assert short.columns["t"][-1] == 0.5
    spec = json.loads(PAPER.read_text())
    spec["urdf"] = str(ROBOTS / "planar3.urdf")
    same = rbd.simulate(spec, "minimum-norm", duration=0.5, step=0.001)
    assert same.summary == short.summary
    # q0 replaces q0_deg
    moved = rbd.simulate(spec, "minimum-norm", duration=0.1, q0=np.radians([170.0, -80.0, 5.0]))
    assert moved.columns["q_joint1"][0] == np.radians(170.0)


def test_secondary_objectives_through_the_scenario():
    # scenarios/iiwa-limits.json: the joint-limit barrier keeps minimum-norm's self-motion inside
    # the limits; with gain 0 and no damping its cost is measured and nothing else changes
    spec = json.loads((SCENARIOS / "iiwa-limits.json").read_text())
    spec["urdf"] = str(ROBOTS / "iiwa.urdf")
    on = rbd.simulate(spec, "minimum-norm").summary
    spec["secondary"] = {"joint_limits": 0, "damping": 0}
    off = rbd.simulate(spec, "minimum-norm").summary
    del spec["secondary"]
    plain = rbd.simulate(spec, "minimum-norm").summary
    assert "secondary_costs" not in plain
    assert off.pop("secondary_costs")["mean"]["joint_limits"] > 1.0
    assert off == plain
    assert plain["limit_violations_by_kind"]["position"] > 500
    assert on["limit_violations_by_kind"]["position"] == 0
    costs = on["secondary_costs"]
    assert costs["mean"]["joint_limits"] < 1e-2
    assert costs["mean"]["posture"] is None and costs["last"]["manipulability"] is None
    spec["secondary"] = {"posture": {"gain": 1, "q_deg": [0, 0]}}
    expected = "`secondary.posture.q`: expected one position per joint (7), found 2"
    with pytest.raises(rbd.ScenarioError, match=re.escape(expected)):
        rbd.simulate(spec, "minimum-norm")


def test_joint_space_scenarios_are_referred_to_the_joint_controller():
    # rbd-sim runs joint-space goals; the task controller of rbd.simulate does not
    joint = SCENARIOS / "iiwa-joint-goals.json"
    for call in (
        lambda: rbd.simulate(joint),
        lambda: rbd.compare(joint),
        lambda: rbd.Controller.from_scenario(joint),
    ):
        with pytest.raises(rbd.ScenarioError, match=r"trajectory\.type.*rbd\.JointController"):
            call()
