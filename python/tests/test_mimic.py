"""Mimic joints through Python: rbd.Model.from_urdf(path, mimic=True) has the reduced
coordinates (the independent joints), and rnea, nonlinear_effects, gravity_torque, crba, aba,
frame_placement, frame_jacobian and frame_jdot_qdot agree with Pinocchio 4.1's mimic model of
the Panda gripper (tests/fixtures/panda_mimic.json), one state and batched; a batch equals the
loop of one-state calls bit for bit at any thread count; the energies obey T = ½ vᵀ M v and
g = ∂V/∂q; the functions with no reduced form raise ValueError naming themselves."""

import pickle

import numpy as np
import pytest

import rbd
from conftest import FIXTURES, assert_close, load_reference

REL = 1e-9


@pytest.fixture(scope="module")
def reference():
    return load_reference("panda_mimic.json")


@pytest.fixture(scope="module")
def model():
    return rbd.Model.from_urdf(FIXTURES / "urdf" / "panda.urdf", joint_order="pinocchio",
                               mimic=True)


def test_the_reduced_model_has_the_independent_joints(model, reference):
    assert model.mimic
    assert (model.nq, model.nv) == (8, 8)
    assert model.joint_names == reference["joint_names"][:8]
    full = rbd.Model.from_urdf(FIXTURES / "urdf" / "panda.urdf", joint_order="pinocchio")
    assert not full.mimic and full.nv == 9
    assert model.neutral().shape == (8,)
    lower, upper = model.position_limits
    assert lower.shape == upper.shape == (8,)
    again = pickle.loads(pickle.dumps(model))
    assert again.mimic and again.nv == 8


def test_reduced_dynamics_match_pinocchio_one_state_and_batched(model, reference):
    data = model.create_data()
    samples = reference["samples"]
    frame = reference["ee_frame"]
    for k, s in enumerate(samples):
        q, v, a, tau = (np.array(s[key]) for key in ("q", "v", "a", "tau_test"))
        at = f"sample {k}"
        assert_close(f"{at} rnea", rbd.rnea(model, data, q, v, a), s["tau"], REL)
        assert_close(f"{at} nle", rbd.nonlinear_effects(model, data, q, v), s["nle"], REL)
        assert_close(f"{at} g", rbd.gravity_torque(model, data, q), s["g"], REL)
        assert_close(f"{at} M", rbd.crba(model, data, q), s["M"], REL)
        assert_close(f"{at} aba", rbd.aba(model, data, q, v, tau), s["ddq_aba"], REL)
        assert_close(f"{at} T", rbd.kinetic_energy(model, data, q, v), s["kinetic_energy"],
                     REL)
        t, r = rbd.frame_placement(model, data, q, frame)
        assert_close(f"{at} translation", t, s["ee_translation"], REL)
        assert_close(f"{at} rotation", r, s["ee_rotation"], REL)
        assert_close(f"{at} J", rbd.frame_jacobian(model, data, q, frame), s["J_lwa"], REL)
        assert_close(f"{at} J world", rbd.frame_jacobian(model, data, q, frame, "world"),
                     s["J_world"], REL)
        assert_close(f"{at} J local", rbd.frame_jacobian(model, data, q, frame, "local"),
                     s["J_local"], REL)
        assert_close(f"{at} J̇q̇", rbd.frame_jdot_qdot(model, data, q, v, frame),
                     s["dJv_lwa"], REL)
    q, v, a, tau = (np.array([s[key] for s in samples]) for key in ("q", "v", "a", "tau_test"))
    assert_close("batch rnea", rbd.rnea(model, data, q, v, a), [s["tau"] for s in samples], REL)
    assert_close("batch M", rbd.crba(model, data, q), [s["M"] for s in samples], REL)
    assert_close("batch aba", rbd.aba(model, data, q, v, tau), [s["ddq_aba"] for s in samples],
                 REL)
    assert_close("batch J", rbd.frame_jacobian(model, data, q, frame),
                 [s["J_lwa"] for s in samples], REL)


def test_a_batch_is_the_loop_bit_for_bit_at_any_thread_count(model, reference):
    data = model.create_data()
    frame = reference["ee_frame"]
    rng = np.random.default_rng(3)
    count = 37
    q = rng.uniform(-1.5, 1.5, (count, 8))
    q[:, 7] = rng.uniform(0.0, 0.04, count)
    v, a, tau = (rng.uniform(-1.5, 1.5, (count, 8)) for _ in range(3))
    calls = {
        "rnea": lambda m, d, i, **kw: rbd.rnea(m, d, q[i], v[i], a[i], **kw),
        "nonlinear_effects": lambda m, d, i, **kw: rbd.nonlinear_effects(m, d, q[i], v[i], **kw),
        "gravity_torque": lambda m, d, i, **kw: rbd.gravity_torque(m, d, q[i], **kw),
        "crba": lambda m, d, i, **kw: rbd.crba(m, d, q[i], **kw),
        "aba": lambda m, d, i, **kw: rbd.aba(m, d, q[i], v[i], tau[i], **kw),
        "kinetic_energy": lambda m, d, i, **kw: rbd.kinetic_energy(m, d, q[i], v[i], **kw),
        "potential_energy": lambda m, d, i, **kw: rbd.potential_energy(m, d, q[i], **kw),
        "frame_jacobian": lambda m, d, i, **kw: rbd.frame_jacobian(m, d, q[i], frame, **kw),
        "frame_jdot_qdot": lambda m, d, i, **kw: rbd.frame_jdot_qdot(m, d, q[i], v[i], frame,
                                                                     **kw),
        "frame_placement": lambda m, d, i, **kw: rbd.frame_placement(m, d, q[i], frame, **kw)[1],
    }
    for name, call in calls.items():
        loop = np.array([call(model, data, i) for i in range(count)])
        for threads in (1, 3):
            batch = call(model, data, slice(None), threads=threads)
            assert np.array_equal(batch, loop), f"{name} with {threads} threads"


def test_energies_obey_the_reduced_mass_matrix_and_gravity(model, reference):
    data = model.create_data()
    s = reference["samples"][0]
    q, v = np.array(s["q"]), np.array(s["v"])
    m = rbd.crba(model, data, q)
    assert_close("T = ½ vᵀ M v", rbd.kinetic_energy(model, data, q, v), 0.5 * v @ m @ v, 1e-12)
    h = 1e-6
    grad = [(rbd.potential_energy(model, data, q + h * e)
             - rbd.potential_energy(model, data, q - h * e)) / (2 * h) for e in np.eye(8)]
    assert_close("g = ∂V/∂q", rbd.gravity_torque(model, data, q), grad, 1e-7)
    # the reduced M is Gᵀ M_full G: the finger column of the full model summed (G's 1, 1)
    full = rbd.Model.from_urdf(FIXTURES / "urdf" / "panda.urdf", joint_order="pinocchio")
    g = np.zeros((9, 8))
    g[:8, :8] = np.eye(8)
    g[8, 7] = 1.0
    q_full = g @ q
    m_full = rbd.crba(full, full.create_data(), q_full)
    assert_close("M = Gᵀ M_full G", m, g.T @ m_full @ g, 1e-12)


def test_functions_without_a_reduced_form_raise_naming_themselves(model):
    data = model.create_data()
    q = np.zeros(8)
    fext = np.zeros((9, 6))
    for name, call in [
        ("minverse", lambda: rbd.minverse(model, data, q)),
        ("coriolis_matrix", lambda: rbd.coriolis_matrix(model, data, q, q)),
        ("center_of_mass", lambda: rbd.center_of_mass(model, data, q)),
        ("centroidal_momentum_matrix", lambda: rbd.centroidal_momentum_matrix(model, data, q)),
        ("joint_torque_regressor", lambda: rbd.joint_torque_regressor(model, data, q, q, q)),
        ("rnea(fext=)", lambda: rbd.rnea(model, data, q, q, q, fext=fext)),
        ("aba(fext=)", lambda: rbd.aba(model, data, q, q, q, fext=fext)),
        ("integrate", lambda: model.integrate(q, q)),
        ("difference", lambda: model.difference(q, q)),
        ("with_armature", lambda: model.with_armature(0.1)),
    ]:
        with pytest.raises(ValueError, match=rf"^{name.replace('(', '[(]').replace(')', '[)]')}: "
                                             "not available on a model loaded with mimic=True"):
            call()
    with pytest.raises(ValueError, match=r"q: expected shape \(8,\)"):
        rbd.rnea(model, data, np.zeros(9), q, q)


def test_a_mimic_cycle_raises_naming_the_joints():
    link = ('<link name="{}"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" '
            'iyy="1" iyz="0" izz="1"/></inertial></link>')
    text = (f'<robot name="r"><link name="base"/>{link.format("a")}{link.format("b")}'
            '<joint name="ja" type="continuous"><parent link="base"/><child link="a"/>'
            '<mimic joint="jb"/></joint><joint name="jb" type="continuous"><parent link="a"/>'
            '<child link="b"/><mimic joint="ja"/></joint></robot>')
    assert rbd.Model.from_urdf_string(text).nv == 2
    with pytest.raises(ValueError, match="mimic=True: mimic joints form a cycle: ja → jb → ja"):
        rbd.Model.from_urdf_string(text, mimic=True)
