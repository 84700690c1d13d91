"""rbd through Python against Pinocchio 4.1's values (tests/fixtures/*.json), one state at a
time and as one batch of all 20 states of a robot."""

import json

import numpy as np
import pytest

import rbd
from conftest import FIXTURES, REFERENCES, assert_close, load_reference, reference_model


@pytest.mark.parametrize("name", REFERENCES)
def test_model_matches_pinocchio(name):
    ref = load_reference(name)
    model = reference_model(ref)
    assert model.joint_names == ref["joint_names"]
    assert model.nq == ref["nq"] and model.nv == ref["nv"]
    assert abs(model.total_mass - ref["total_mass"]) < 1e-9 * ref["total_mass"]
    assert list(model.gravity) == ref["gravity"]


@pytest.mark.parametrize("name", REFERENCES)
def test_single_states_match_pinocchio(name):
    ref = load_reference(name)
    model = reference_model(ref)
    data = model.create_data()
    ee = ref["ee_frame"]
    for k, sample in enumerate(ref["samples"]):
        q, v, a = (np.array(sample[key]) for key in ("q", "v", "a"))
        assert_close(f"{name}[{k}] rnea", rbd.rnea(model, data, q, v, a), sample["tau"])
        assert_close(f"{name}[{k}] crba", rbd.crba(model, data, q), sample["M"])
        assert_close(f"{name}[{k}] nle", rbd.nonlinear_effects(model, data, q, v), sample["nle"])
        assert_close(f"{name}[{k}] g", rbd.gravity_torque(model, data, q), sample["g"])
        assert_close(
            f"{name}[{k}] aba",
            rbd.aba(model, data, q, v, np.array(sample["tau_test"])),
            sample["ddq_aba"],
        )
        assert_close(
            f"{name}[{k}] kinetic energy",
            rbd.kinetic_energy(model, data, q, v),
            sample["kinetic_energy"],
        )
        translation, rotation = rbd.frame_placement(model, data, q, ee)
        assert_close(f"{name}[{k}] translation", translation, sample["ee_translation"])
        assert_close(
            f"{name}[{k}] rotation", rotation, np.reshape(sample["ee_rotation"], (3, 3))
        )
        for reference, key in [
            ("local_world_aligned", "J_lwa"),
            ("world", "J_world"),
            ("local", "J_local"),
        ]:
            assert_close(
                f"{name}[{k}] {key}",
                rbd.frame_jacobian(model, data, q, ee, reference),
                sample[key],
            )
        jdot_qdot = rbd.frame_jdot_qdot(model, data, q, v, ee)
        assert_close(f"{name}[{k}] dJv_lwa", jdot_qdot, sample["dJv_lwa"])
        assert_close(f"{name}[{k}] dJ_lwa v", jdot_qdot, np.array(sample["dJ_lwa"]) @ v)


@pytest.mark.parametrize("name", REFERENCES)
def test_one_batch_matches_pinocchio(name):
    ref = load_reference(name)
    model = reference_model(ref)
    data = model.create_data()
    samples = ref["samples"]
    s = {key: np.array([sample[key] for sample in samples]) for key in samples[0]}
    q, v, a = s["q"], s["v"], s["a"]
    assert_close(f"{name} rnea", rbd.rnea(model, data, q, v, a), s["tau"])
    assert_close(f"{name} crba", rbd.crba(model, data, q), s["M"])
    assert_close(f"{name} nle", rbd.nonlinear_effects(model, data, q, v), s["nle"])
    assert_close(f"{name} g", rbd.gravity_torque(model, data, q), s["g"])
    assert_close(f"{name} aba", rbd.aba(model, data, q, v, s["tau_test"]), s["ddq_aba"])
    assert_close(f"{name} ke", rbd.kinetic_energy(model, data, q, v), s["kinetic_energy"])
    translation, rotation = rbd.frame_placement(model, data, q, ref["ee_frame"])
    assert_close(f"{name} translation", translation, s["ee_translation"])
    assert_close(f"{name} rotation", rotation, s["ee_rotation"].reshape(-1, 3, 3))
    assert_close(f"{name} J_world", rbd.frame_jacobian(model, data, q, ref["ee_frame"], "world"), s["J_world"])
    assert_close(f"{name} dJv", rbd.frame_jdot_qdot(model, data, q, v, ref["ee_frame"]), s["dJv_lwa"])


@pytest.mark.parametrize("reference", ["local_world_aligned", "world", "local"])
def test_jdot_qdot_is_the_rate_of_the_jacobian(panda, reference):
    """J̇ v = d/dt J(q + t v) v at t = 0, by central differences (no Pinocchio value for the
    world and local frames)."""
    data = panda.create_data()
    rng = np.random.default_rng(3)
    frame = "panda_link8"
    for _ in range(5):
        q, v = rng.uniform(-1.5, 1.5, panda.nq), rng.uniform(-1.5, 1.5, panda.nv)
        h = 1e-6
        dj = (
            rbd.frame_jacobian(panda, data, q + h * v, frame, reference)
            - rbd.frame_jacobian(panda, data, q - h * v, frame, reference)
        ) / (2 * h)
        assert_close(f"J̇v {reference}", rbd.frame_jdot_qdot(panda, data, q, v, frame, reference), dj @ v, rel=1e-7)


def test_coriolis_and_potential_energy_identities(panda):
    """C v + g = N; M, C satisfy Ṁ = C + Cᵀ (by central differences); the potential energy's
    gradient is g."""
    data = panda.create_data()
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, v = rng.uniform(-1.5, 1.5, panda.nq), rng.uniform(-1.5, 1.5, panda.nv)
        c = rbd.coriolis_matrix(panda, data, q, v)
        g = rbd.gravity_torque(panda, data, q)
        assert_close("C v + g", c @ v + g, rbd.nonlinear_effects(panda, data, q, v))
        h = 1e-6
        m_dot = (rbd.crba(panda, data, q + h * v) - rbd.crba(panda, data, q - h * v)) / (2 * h)
        assert_close("Ṁ = C + Cᵀ", c + c.T, m_dot, rel=1e-7)
        grad = np.array(
            [
                (rbd.potential_energy(panda, data, q + h * e) - rbd.potential_energy(panda, data, q - h * e)) / (2 * h)
                for e in np.eye(panda.nq)
            ]
        )
        assert_close("∂U/∂q = g", grad, g, rel=1e-7)


def test_minverse_matches_pinocchio():
    """`rbd.minverse` against `pin.computeMinverse` (tests/fixtures/minv.json), one state at a
    time and as one batch per robot."""
    fixture = json.loads((FIXTURES / "minv.json").read_text())
    assert len(fixture["sources"]) == 4
    for source in fixture["sources"]:
        model = reference_model(load_reference(source["fixture"]))
        data = model.create_data()
        qs = np.array([s["q"] for s in source["samples"]])
        expected = np.array([s["Minv"] for s in source["samples"]])
        for k in range(len(qs)):
            assert_close(f"{source['fixture']}[{k}] minv", rbd.minverse(model, data, qs[k]), expected[k])
        assert_close(f"{source['fixture']} minv batch", rbd.minverse(model, data, qs), expected)
