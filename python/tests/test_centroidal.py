"""The centre of mass, centroidal momentum and joint-torque regressor through Python: against
Pinocchio 4.1's values (tests/fixtures/*_centroidal.json), one state at a time and as one batch
equal to the loop of single calls, and the regressor's Y π = rnea − armature · a."""

import numpy as np
import pytest

import rbd
from conftest import assert_close, load_reference, reference_model

CENTROIDAL = [
    "panda_arm_centroidal.json",
    "iiwa_centroidal.json",
    "solo12_floating_centroidal.json",
]


def states(ref):
    return [np.array([s[key] for s in ref["samples"]]) for key in ("q", "v", "a")]


@pytest.mark.parametrize("name", CENTROIDAL)
def test_single_states_match_pinocchio(name):
    ref = load_reference(name)
    model = reference_model(ref)
    data = model.create_data()
    for k, s in enumerate(ref["samples"]):
        q, v, a = (np.array(s[key]) for key in ("q", "v", "a"))
        at = f"{name}[{k}]"
        assert_close(f"{at} com", rbd.center_of_mass(model, data, q), s["com"])
        com, vcom, acom = rbd.center_of_mass_motion(model, data, q, v, a)
        assert_close(f"{at} com", com, s["com"])
        assert_close(f"{at} vcom", vcom, s["vcom"])
        assert_close(f"{at} acom", acom, s["acom"])
        assert_close(f"{at} Jcom", rbd.center_of_mass_jacobian(model, data, q), s["Jcom"])
        assert_close(f"{at} hg", rbd.centroidal_momentum(model, data, q, v), s["hg"])
        ag = rbd.centroidal_momentum_matrix(model, data, q)
        assert_close(f"{at} Ag", ag, s["Ag"])
        dag = rbd.centroidal_momentum_matrix_dot(model, data, q, v)
        assert_close(f"{at} dAg", dag, s["dAg"])
        assert_close(f"{at} dhg", ag @ a + dag @ v, s["dhg"])
        y = rbd.joint_torque_regressor(model, data, q, v, a)
        assert y.shape == (model.nv, len(ref["parameters"]))
        pi = rbd.dynamic_parameters(model)
        assert_close(f"{at} Y π", y @ pi, np.array(s["tau"]) - np.array(ref["armature"]) * a)
        if "Y" in s and not ref["floating_base"]:
            # the arms' joint axes are z: rbd's body frames are Pinocchio's
            assert_close(f"{at} Y", y, s["Y"])


@pytest.mark.parametrize("name", CENTROIDAL)
def test_batches_equal_single_calls(name):
    ref = load_reference(name)
    model = reference_model(ref)
    data = model.create_data()
    q, v, a = states(ref)
    batches = {
        "center_of_mass": rbd.center_of_mass(model, data, q, threads=2),
        "center_of_mass_jacobian": rbd.center_of_mass_jacobian(model, data, q, threads=2),
        "centroidal_momentum": rbd.centroidal_momentum(model, data, q, v, threads=2),
        "centroidal_momentum_matrix": rbd.centroidal_momentum_matrix(model, data, q, threads=2),
        "centroidal_momentum_matrix_dot": rbd.centroidal_momentum_matrix_dot(
            model, data, q, v, threads=2
        ),
        "joint_torque_regressor": rbd.joint_torque_regressor(model, data, q, v, a, threads=2),
    }
    motion = rbd.center_of_mass_motion(model, data, q, v, a, threads=2)
    for k in range(len(q)):
        one = {
            "center_of_mass": rbd.center_of_mass(model, data, q[k]),
            "center_of_mass_jacobian": rbd.center_of_mass_jacobian(model, data, q[k]),
            "centroidal_momentum": rbd.centroidal_momentum(model, data, q[k], v[k]),
            "centroidal_momentum_matrix": rbd.centroidal_momentum_matrix(model, data, q[k]),
            "centroidal_momentum_matrix_dot": rbd.centroidal_momentum_matrix_dot(
                model, data, q[k], v[k]
            ),
            "joint_torque_regressor": rbd.joint_torque_regressor(model, data, q[k], v[k], a[k]),
        }
        for key, value in one.items():
            assert np.array_equal(batches[key][k], value), (name, key, k)
        for batch, single in zip(motion, rbd.center_of_mass_motion(model, data, q[k], v[k], a[k])):
            assert np.array_equal(batch[k], single), (name, k)
    assert batches["center_of_mass_jacobian"].shape == (len(q), 3, model.nv)
    assert batches["centroidal_momentum_matrix_dot"].shape == (len(q), 6, model.nv)


def test_bad_inputs_raise_value_errors():
    model = rbd.Model.from_urdf(str(load_reference.__globals__["ROBOTS"] / "panda_arm.urdf"))
    data = model.create_data()
    with pytest.raises(ValueError, match="q"):
        rbd.center_of_mass(model, data, np.zeros(3))
    with pytest.raises(ValueError, match="v"):
        rbd.centroidal_momentum_matrix_dot(model, data, np.zeros(7), np.zeros(6))
    with pytest.raises(ValueError, match="a"):
        rbd.joint_torque_regressor(model, data, np.zeros(7), np.zeros(7), np.zeros((2, 7)))
