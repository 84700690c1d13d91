"""External forces through Python: rbd.rnea, rbd.nonlinear_effects and rbd.aba with fext=
against Pinocchio 4.1 (tests/fixtures/*_fext.json), one state and one batch; a batch equals
the loop of one-state calls bit for bit at any thread count; fext of the wrong shape is refused
by name."""

import numpy as np
import pytest

import rbd
from conftest import ROBOTS, assert_close, load_reference, reference_model, random_states

FEXT = ["panda_arm_fext.json", "solo12_floating_armature_fext.json"]
# Pinocchio's own checks on these files reach ~1e-13
REL = 1e-12


@pytest.mark.parametrize("name", FEXT)
def test_forces_match_pinocchio_one_state_and_batched(name):
    ref = load_reference(name)
    model = reference_model(ref)
    assert model.joint_names == ref["joint_names"]
    data = model.create_data()
    samples = ref["samples"]
    for k, s in enumerate(samples):
        q, v, a, tau, fext = (np.array(s[key]) for key in ("q", "v", "a", "tau_test", "fext"))
        assert fext.shape == (len(model.joint_names), 6)
        assert_close(f"{name}[{k}] rnea", rbd.rnea(model, data, q, v, a, fext=fext),
                     s["tau_fext"], REL)
        assert_close(f"{name}[{k}] nle", rbd.nonlinear_effects(model, data, q, v, fext=fext),
                     s["nle_fext"], REL)
        assert_close(f"{name}[{k}] aba", rbd.aba(model, data, q, v, tau, fext=fext),
                     s["ddq_fext"], REL)
    q, v, a, tau, fext = (np.array([s[key] for s in samples])
                          for key in ("q", "v", "a", "tau_test", "fext"))
    assert_close(f"{name} batch rnea", rbd.rnea(model, data, q, v, a, fext=fext),
                 [s["tau_fext"] for s in samples], REL)
    assert_close(f"{name} batch aba", rbd.aba(model, data, q, v, tau, fext=fext),
                 [s["ddq_fext"] for s in samples], REL)


def test_a_batch_equals_the_loop_at_every_thread_count(panda):
    data = panda.create_data()
    b, nj = 37, len(panda.joint_names)
    q, v, a = random_states(panda, b)
    fext = np.random.default_rng(3).uniform(-10, 10, (b, nj, 6))
    for f, args in [(rbd.rnea, (q, v, a)), (rbd.aba, (q, v, a)), (rbd.nonlinear_effects, (q, v))]:
        loop = np.array([f(panda, data, *(x[k] for x in args), fext=fext[k]) for k in range(b)])
        for threads in (1, 2, 3):
            batch = f(panda, data, *args, fext=fext, threads=threads)
            assert np.array_equal(batch, loop), (f.__name__, threads)


def test_zero_forces_change_nothing_and_forces_are_lists_too(planar3):
    data = planar3.create_data()
    q, v, a = np.array([0.3, -0.2, 0.5]), np.array([1.0, 0.5, -0.5]), np.array([0.2, 0.1, 0.0])
    zero = np.zeros((3, 6))
    assert np.array_equal(rbd.rnea(planar3, data, q, v, a, fext=zero), rbd.rnea(planar3, data, q, v, a))
    rows = [[0.0, 1.0, 0.0, 0.0, 0.0, 0.5]] * 3
    assert np.array_equal(rbd.rnea(planar3, data, q, v, a, fext=rows),
                          rbd.rnea(planar3, data, q, v, a, fext=np.array(rows)))


def test_aba_inverts_rnea_with_the_same_forces():
    model = rbd.Model.from_urdf(ROBOTS / "solo12.urdf", floating_base=True)
    data = model.create_data()
    q, v, a = random_states(model, 5, seed=11)
    q[:, 3:7] /= np.linalg.norm(q[:, 3:7], axis=1, keepdims=True)
    fext = np.random.default_rng(5).uniform(-20, 20, (5, len(model.joint_names), 6))
    tau = rbd.rnea(model, data, q, v, a, fext=fext)
    assert_close("aba ∘ rnea", rbd.aba(model, data, q, v, tau, fext=fext), a, 1e-10)


def test_forces_of_the_wrong_shape_are_refused_by_name(panda):
    data = panda.create_data()
    q = np.zeros(7)
    with pytest.raises(ValueError, match=r"fext: expected shape \(7, 6\) for one state or \(B, 7, 6\) for a batch, found \(6, 6\)"):
        rbd.rnea(panda, data, q, q, q, fext=np.zeros((6, 6)))
    with pytest.raises(ValueError, match=r"fext: expected shape .* found \(7,\)"):
        rbd.aba(panda, data, q, q, q, fext=np.zeros(7))
    with pytest.raises(ValueError, match=r"fext: is a batch of 2 \(3-D\), but q is one state \(1-D\)"):
        rbd.rnea(panda, data, q, q, q, fext=np.zeros((2, 7, 6)))


def test_controllers_compensate_the_forces_they_are_given():
    from conftest import SCENARIOS
    controller = rbd.Controller.from_scenario(SCENARIOS / "iiwa-position.json", "minimum-norm")
    model = controller.model
    data = model.create_data()
    q, v = controller.q0, np.full(model.nv, 0.1)
    fext = np.random.default_rng(9).uniform(-20, 20, (len(model.joint_names), 6))
    plain = controller.torque(0.2, q, v)
    compensated = controller.torque(0.2, q, v, fext=fext)
    # minimum norm: θ̈ does not depend on N, so the forces change τ by −Σ Jᵀ f exactly
    a = np.zeros(model.nv)
    shift = rbd.rnea(model, data, q, v, a, fext=fext) - rbd.rnea(model, data, q, v, a)
    assert_close("Controller with fext", compensated, plain + shift, 1e-12)
    # a call without fext knows of none again
    assert np.array_equal(controller.torque(0.2, q, v), plain)
    with pytest.raises(ValueError, match=r"fext: expected shape \(7, 6\): a controller takes one state"):
        controller.torque(0.2, q, v, fext=np.zeros((2, 7, 6)))


def test_the_joint_controller_compensates_them_too(panda):
    q0 = np.array([0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0])
    law = rbd.JointController(panda, q0, [q0 + 0.2], [1.0], 100.0, 20.0)
    data = panda.create_data()
    fext = np.random.default_rng(4).uniform(-10, 10, (7, 6))
    q, v = q0 + 0.05, np.full(7, 0.1)
    plain = law.torque(0.3, q, v)
    compensated = law.torque(0.3, q, v, fext=fext)
    a = np.zeros(7)
    shift = rbd.rnea(panda, data, q, v, a, fext=fext) - rbd.rnea(panda, data, q, v, a)
    assert_close("JointController with fext", compensated, plain + shift, 1e-12)
