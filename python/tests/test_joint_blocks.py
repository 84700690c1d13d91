"""Joint blocks from Python: URDF planar joints (q = [x, y, cos θ, sin θ], v = [vx, vy, ω]) and
floating joints below links load with Pinocchio's layout, and one state or a batch matches
Pinocchio 4.1 (tests/fixtures/gen_joint_fixtures.py): τ, M, N, g, ABA, the energies,
integrate / difference, three frames' placements, Jacobians and J̇q̇."""

import numpy as np
import pytest

import rbd
from conftest import FIXTURES, assert_close, load_reference

JOINT_FIXTURES = ["planar_base_arm.json", "arm_floating_body.json", "arm_floating_body_armature.json"]


def joint_model(ref):
    model = rbd.Model.from_urdf(FIXTURES / "urdf" / ref["urdf"])
    return model.with_gravity(ref["gravity"]).with_armature(ref["armature"])


@pytest.mark.parametrize("name", JOINT_FIXTURES)
def test_layout_matches_pinocchio(name):
    ref = load_reference(name)
    model = joint_model(ref)
    assert (model.nq, model.nv) == (ref["nq"], ref["nv"])
    assert list(model.joint_names) == ref["joint_names"]
    assert not model.floating_base
    q = model.neutral()
    planar = ref["joint_types"].index("JointModelPlanar")
    start = ref["idx_q"][planar]
    assert list(q[start:start + 4]) == [0, 0, 1, 0]


@pytest.mark.parametrize("name", JOINT_FIXTURES)
def test_single_states_match_pinocchio(name):
    ref = load_reference(name)
    model = joint_model(ref)
    data = model.create_data()
    for k, s in enumerate(ref["samples"]):
        q, v, a = (np.array(s[key]) for key in ("q", "v", "a"))
        at = f"{name}[{k}]"
        assert_close(f"{at} rnea", rbd.rnea(model, data, q, v, a), s["tau"], rel=1e-12)
        assert_close(f"{at} crba", rbd.crba(model, data, q), s["M"], rel=1e-12)
        assert_close(f"{at} nle", rbd.nonlinear_effects(model, data, q, v), s["nle"], rel=1e-12)
        assert_close(f"{at} g", rbd.gravity_torque(model, data, q), s["g"], rel=1e-12)
        assert_close(f"{at} aba", rbd.aba(model, data, q, v, np.array(s["tau_test"])), s["ddq_aba"], rel=1e-12)
        assert_close(f"{at} ke", rbd.kinetic_energy(model, data, q, v), s["kinetic_energy"], rel=1e-12)
        assert_close(f"{at} pe", rbd.potential_energy(model, data, q), s["potential_energy"], rel=1e-12)
        assert_close(f"{at} integrate", model.integrate(q, v, 1.0), s["q_int"], rel=1e-12)
        assert_close(f"{at} difference", model.difference(q, np.array(s["q1"])), s["diff"], rel=1e-12)
        for frame in ref["frames"]:
            want = s["frames"][frame]
            translation, rotation = rbd.frame_placement(model, data, q, frame)
            assert_close(f"{at} {frame} translation", translation, want["translation"], rel=1e-12)
            assert_close(f"{at} {frame} rotation", rotation, want["rotation"], rel=1e-12)
            for reference, key in [("local_world_aligned", "J_lwa"), ("world", "J_world"), ("local", "J_local")]:
                got = rbd.frame_jacobian(model, data, q, frame, reference)
                assert_close(f"{at} {frame} {key}", got, want[key], rel=1e-12)
            assert_close(f"{at} {frame} dJv", rbd.frame_jdot_qdot(model, data, q, v, frame), want["dJv_lwa"], rel=1e-12)


@pytest.mark.parametrize("name", JOINT_FIXTURES)
def test_one_batch_matches_pinocchio(name):
    ref = load_reference(name)
    model = joint_model(ref)
    data = model.create_data()
    s = {key: np.array([x[key] for x in ref["samples"]]) for key in ("q", "v", "a", "tau", "M", "ddq_aba", "tau_test")}
    assert_close(f"{name} rnea", rbd.rnea(model, data, s["q"], s["v"], s["a"]), s["tau"], rel=1e-12)
    assert_close(f"{name} crba", rbd.crba(model, data, s["q"]), s["M"], rel=1e-12)
    assert_close(f"{name} aba", rbd.aba(model, data, s["q"], s["v"], s["tau_test"]), s["ddq_aba"], rel=1e-12)


def test_a_zero_planar_rotation_is_refused_by_name():
    model = rbd.Model.from_urdf(FIXTURES / "urdf" / "planar_base_arm.urdf")
    q = model.neutral()
    q[2] = 0.0
    with pytest.raises(ValueError, match=r"base_planar.*|.*\(cos θ, sin θ\).*base_planar"):
        model.integrate(q, np.zeros(model.nv))


def test_configuration_jacobians_match_pinocchio():
    """model.integrate_jacobians / difference_jacobians against pin.dIntegrate / dDifference
    (tests/fixtures/gen_configuration_derivative_fixtures.py), on a planar base, a free body
    below an arm and Solo-12 on a free-flyer root."""
    ref = load_reference("configuration_derivatives.json")
    dt = ref["dt"]
    assert len(ref["models"]) == 3
    for m in ref["models"]:
        model = rbd.Model.from_urdf(
            FIXTURES / "urdf" / m["urdf"], joint_order="pinocchio", floating_base=m["free_flyer"]
        )
        for k, s in enumerate(m["samples"]):
            at = f"{m['name']}[{k}]"
            d_q, d_v = model.integrate_jacobians(s["q"], s["v"], dt)
            assert_close(f"{at} d_integrate_dq", d_q, s["d_integrate_dq"], rel=1e-12)
            assert_close(f"{at} d_integrate_dv", d_v, s["d_integrate_dv"], rel=1e-12)
            d_0, d_1 = model.difference_jacobians(s["q"], s["q1"])
            assert_close(f"{at} d_difference_dq0", d_0, s["d_difference_dq0"], rel=1e-12)
            assert_close(f"{at} d_difference_dq1", d_1, s["d_difference_dq1"], rel=1e-12)
