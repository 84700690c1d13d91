"""rbd.Simulation: a run stepped from Python equals rbd.simulate, its state is readable
between steps, and it can be stopped."""

import numpy as np
import pytest

import rbd
from conftest import SCENARIOS

PAPER = SCENARIOS / "paper.json"


def test_stepping_to_the_end_equals_simulate():
    whole = rbd.simulate(PAPER, "stability-switching")
    sim = rbd.Simulation(PAPER, "stability-switching")
    assert sim.steps == 1400 and sim.step_index == 0 and not sim.finished
    periods = 0
    while sim.step():
        periods += 1
    assert sim.finished and periods == sim.steps
    stepped = sim.finish()
    assert stepped.summary == whole.summary
    assert stepped.columns.keys() == whole.columns.keys()
    for name, column in whole.columns.items():
        np.testing.assert_array_equal(stepped.columns[name], column, err_msg=name)
    with pytest.raises(ValueError, match="already finished"):
        sim.step()


def test_state_between_steps_and_a_stop():
    sim = rbd.Simulation(PAPER, "minimum-norm")
    q0 = sim.q
    np.testing.assert_array_equal(q0, np.radians([180.0, -90.0, 0.0]))
    assert sim.step(100)
    assert sim.t == pytest.approx(0.2) and sim.step_index == 100
    assert np.any(sim.q != q0) and np.any(sim.tau != 0.0)
    whole = rbd.simulate(PAPER, "minimum-norm")
    # the state after 100 periods is the whole run's at step 100
    np.testing.assert_array_equal(sim.q, [whole.columns[f"q_joint{j}"][100] for j in (1, 2, 3)])
    sim.stop("enough")
    assert sim.finished and not sim.step()
    result = sim.finish()
    assert result.summary["status"] == "stopped"
    assert result.summary["stop_reason"] == "enough"
    assert result.summary["steps"] == 100
    assert len(result.columns["t"]) == 100


def test_joint_space_scenarios_take_no_method():
    goals = SCENARIOS / "iiwa-joint-goals.json"
    with pytest.raises(rbd.ScenarioError, match="joint computed torque"):
        rbd.Simulation(goals, "minimum-norm")
    sim = rbd.Simulation(goals, duration=0.1)
    while sim.step(10):
        pass
    assert sim.finish().summary["method"] == "joint-computed-torque"
