"""Scenarios on a robot with a planar joint and with "mimic": true, from Python: rbd.simulate
and rbd.Simulation run them with the CLI's columns; Controller.from_scenario refuses mimic."""

import numpy as np
import pytest

import rbd
from conftest import SCENARIOS

PLANAR = SCENARIOS / "planar-base-arm.json"
GRIPPER = SCENARIOS / "panda-gripper.json"


def test_a_planar_base_runs_on_the_unit_circle():
    run = rbd.simulate(PLANAR, "minimum-norm", duration=1.0)
    assert run.summary["status"] == "completed"
    c = run.columns
    for name in ["q_base_planar_x", "q_base_planar_cos", "q_base_planar_sin",
                 "v_base_planar_theta", "tau_base_planar_theta"]:
        assert name in c, name
    assert "q_base_planar" not in c
    drift = np.abs(c["q_base_planar_cos"] ** 2 + c["q_base_planar_sin"] ** 2 - 1).max()
    assert drift < 1e-13
    assert run.summary["max_position_error"] < 1e-3


def test_a_mimic_gripper_runs_on_the_reduced_model():
    run = rbd.simulate(GRIPPER, "minimum-norm", duration=1.0)
    assert run.summary["status"] == "completed"
    q = [k for k in run.columns if k.startswith("q_")]
    assert q[-1] == "q_panda_finger_joint1" and len(q) == 8
    assert "q_panda_finger_joint2" not in run.columns
    sim = rbd.Simulation(GRIPPER, "stability-qp", duration=0.2)
    sim.step(10)
    assert sim.q.shape == (8,) and sim.v.shape == (8,) and sim.tau.shape == (8,)


def test_the_controller_alone_refuses_mimic():
    with pytest.raises(ValueError, match="mimic"):
        rbd.Controller.from_scenario(GRIPPER)
