"""Every error path: a Python exception with a message naming what is wrong and what was
expected; never a crash."""

import json

import numpy as np
import pytest

import rbd
from conftest import FIXTURES, ROBOTS, SCENARIOS

PLANAR = (ROBOTS / "planar3.urdf").read_text()


def test_urdf_errors_name_the_file_and_element(tmp_path):
    with pytest.raises(rbd.UrdfError, match="no_such.urdf"):
        rbd.Model.from_urdf(tmp_path / "no_such.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text(PLANAR.replace('name="joint2"', 'name="joint1"'))
    with pytest.raises(rbd.UrdfError, match="bad.urdf.*joint1"):
        rbd.Model.from_urdf(bad)
    with pytest.raises(rbd.UrdfError, match="<string>"):
        rbd.Model.from_urdf_string("<robot name='r'><link name='a'/><joint name='j' type='revolute'/></robot>")
    with pytest.raises(rbd.UrdfError):
        rbd.Model.from_urdf_string("not xml")
    assert issubclass(rbd.UrdfError, ValueError)
    with pytest.raises(ValueError, match="joint_order: expected 'file' or 'pinocchio', found 'name'"):
        rbd.Model.from_urdf(ROBOTS / "planar3.urdf", joint_order="name")


def test_wrong_lengths_say_the_expected_shape(panda):
    data = panda.create_data()
    z = np.zeros(7)
    with pytest.raises(ValueError, match=r"q: expected shape \(7,\) for one state or \(B, 7\) for a batch, found \(6,\)"):
        rbd.rnea(panda, data, np.zeros(6), z, z)
    with pytest.raises(ValueError, match=r"a: expected shape .*\(B, 7\).*found \(3, 8\)"):
        rbd.rnea(panda, data, np.zeros((3, 7)), np.zeros((3, 7)), np.zeros((3, 8)))
    with pytest.raises(ValueError, match=r"found \(2, 3, 7\)"):
        rbd.crba(panda, data, np.zeros((2, 3, 7)))
    with pytest.raises(ValueError, match="v: expected"):
        rbd.nonlinear_effects(panda, data, z, [1.0, 2.0])


def test_wrong_dtype_and_layout_are_refused_not_copied(panda):
    data = panda.create_data()
    z = np.zeros(7)
    with pytest.raises(ValueError, match="q: expected a float64 array .*found dtype int64"):
        rbd.rnea(panda, data, np.zeros(7, dtype=np.int64), z, z)
    with pytest.raises(ValueError, match="found dtype float32"):
        rbd.rnea(panda, data, z, np.zeros(7, dtype=np.float32), z)
    with pytest.raises(ValueError, match="q: the array is not C-contiguous"):
        rbd.crba(panda, data, np.zeros(14)[::2])
    with pytest.raises(ValueError, match="not C-contiguous"):
        rbd.crba(panda, data, np.zeros((7, 5)).T)
    with pytest.raises(ValueError, match="q: expected a float64 array .* found str"):
        rbd.crba(panda, data, "zeros")
    with pytest.raises(ValueError, match="q:"):
        rbd.crba(panda, data, [[0.0] * 7, [0.0] * 6])


def test_batches_and_single_states_do_not_mix(panda):
    data = panda.create_data()
    with pytest.raises(ValueError, match="v: is a batch of 3 .*q is one state"):
        rbd.nonlinear_effects(panda, data, np.zeros(7), np.zeros((3, 7)))
    with pytest.raises(ValueError, match="v: is a batch of 2 .*q is a batch of 3"):
        rbd.nonlinear_effects(panda, data, np.zeros((3, 7)), np.zeros((2, 7)))


def test_bad_out_arrays(panda):
    data = panda.create_data()
    q = np.zeros((4, 7))
    with pytest.raises(ValueError, match=r"out: expected shape \(4, 7, 7\), found \(4, 7\)"):
        rbd.crba(panda, data, q, out=np.zeros((4, 7)))
    with pytest.raises(ValueError, match=r"out: expected a float64 array of shape \(4, 7\)"):
        rbd.gravity_torque(panda, data, q, out=np.zeros((4, 7), dtype=np.float32))
    with pytest.raises(ValueError, match="out: the array must be C-contiguous"):
        rbd.gravity_torque(panda, data, q, out=np.zeros((7, 4)).T)
    readonly = np.zeros((4, 7))
    readonly.flags.writeable = False
    with pytest.raises(ValueError, match="out: cannot write"):
        rbd.gravity_torque(panda, data, q, out=readonly)
    with pytest.raises(ValueError, match="share no memory with an input"):
        rbd.gravity_torque(panda, data, q, out=q)


def test_threads_must_be_positive(panda):
    with pytest.raises(ValueError, match="threads: must be at least 1"):
        rbd.gravity_torque(panda, panda.create_data(), np.zeros((3, 7)), threads=0)
    with pytest.raises(OverflowError):
        rbd.gravity_torque(panda, panda.create_data(), np.zeros((3, 7)), threads=-1)


def test_frames_and_references(panda):
    data = panda.create_data()
    z = np.zeros(7)
    with pytest.raises(ValueError, match="no frame called 'hand'"):
        rbd.frame_jacobian(panda, data, z, "hand")
    with pytest.raises(ValueError, match="frame index 99 out of range: model 'panda' has"):
        rbd.frame_placement(panda, data, z, 99)
    with pytest.raises(ValueError, match="frame: expected a frame name"):
        rbd.frame_placement(panda, data, z, 1.5)
    with pytest.raises(ValueError, match="reference: expected 'local_world_aligned', 'world' or 'local', found 'LOCAL'"):
        rbd.frame_jacobian(panda, data, z, "panda_link8", "LOCAL")


def test_data_of_another_model(panda, planar3):
    with pytest.raises(ValueError, match="data was not created for model 'panda'"):
        rbd.gravity_torque(panda, planar3.create_data(), np.zeros(7))


def test_forward_dynamics_without_inertia_names_the_joint_and_state():
    # the last rod loses its inertial: M is singular and ABA is undefined
    start = PLANAR.index("<inertial>", PLANAR.index('name="link3"'))
    end = PLANAR.index("</inertial>", start) + len("</inertial>")
    model = rbd.Model.from_urdf_string(PLANAR[:start] + PLANAR[end:])
    data = model.create_data()
    with pytest.raises(rbd.DynamicsError, match="joint 'joint3'.*no inertia"):
        rbd.aba(model, data, np.zeros(3), np.zeros(3), np.ones(3))
    with pytest.raises(rbd.DynamicsError, match="state 0 of the batch: joint 'joint3'"):
        rbd.aba(model, data, np.zeros((5, 3)), np.zeros((5, 3)), np.ones((5, 3)))


def test_controller_errors(planar3):
    trajectory = {"type": "bang-bang-line", "acceleration": [2, -1], "duration": 2.8}
    good = dict(frame="tip", task="planar", strategy="stability-switching", kp=256, kv=32, trajectory=trajectory)
    with pytest.raises(ValueError, match="no frame called 'hand'"):
        rbd.Controller(planar3, **{**good, "frame": "hand"})
    with pytest.raises(ValueError, match="unknown task `plane`"):
        rbd.Controller(planar3, **{**good, "task": "plane"})
    with pytest.raises(ValueError, match="fastest"):
        rbd.Controller(planar3, **{**good, "strategy": "fastest"})
    with pytest.raises(ValueError, match="trajectory.acceleration.*expected 2 values"):
        rbd.Controller(planar3, **{**good, "trajectory": {**trajectory, "acceleration": [1, 2, 3]}})
    with pytest.raises(ValueError, match="gains.kp"):
        rbd.Controller(planar3, **{**good, "kp": [1, 2, 3]})
    with pytest.raises(ValueError, match="q0.*expected 3 values"):
        rbd.Controller(planar3, **good, q0=[0.0, 0.0])
    controller = rbd.Controller(planar3, **good, q0=[3.14, -1.57, 0.0])
    assert controller.diagnostics() is None
    with pytest.raises(ValueError, match=r"q: expected shape \(3,\)"):
        controller.torque(0.0, np.zeros(2), np.zeros(3))
    with pytest.raises(ValueError, match="torque: takes one state"):
        controller.torque(0.0, np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="t: must be finite"):
        controller.torque(float("nan"), np.zeros(3), np.zeros(3))
    # the strategy refuses what it cannot resolve, naming the input
    with pytest.raises(rbd.ControlError, match="not finite"):
        controller.torque(0.0, np.array([np.nan, 0.0, 0.0]), np.zeros(3))
    assert issubclass(rbd.ControlError, RuntimeError)


def test_scenario_errors(tmp_path):
    with pytest.raises(rbd.ScenarioError, match="nothing.json: cannot read file"):
        rbd.simulate(tmp_path / "nothing.json")
    spec = json.loads((SCENARIOS / "paper.json").read_text())
    spec["urdf"] = str(ROBOTS / "planar3.urdf")
    with pytest.raises(rbd.ScenarioError, match="<dict>: .*stepp"):
        rbd.simulate({**spec, "stepp": 1})
    with pytest.raises(rbd.ScenarioError, match="`step`"):
        rbd.simulate(spec, step=-1.0)
    with pytest.raises(ValueError, match="method 'fastest'"):
        rbd.simulate(spec, "fastest")
    with pytest.raises(rbd.ScenarioError, match="tip_frame"):
        rbd.simulate({**spec, "tip_frame": "hand"})
    with pytest.raises(rbd.ScenarioError, match="missing.urdf"):
        rbd.simulate({**spec, "urdf": str(tmp_path / "missing.urdf")})
    with pytest.raises(rbd.ScenarioError, match="expected a path"):
        rbd.simulate(42)
    with pytest.raises(rbd.ScenarioError, match="no_scenario"):
        rbd.Controller.from_scenario(tmp_path / "no_scenario.json")
