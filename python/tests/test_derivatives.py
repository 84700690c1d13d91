"""The analytical derivatives through Python: rbd.rnea_derivatives and rbd.aba_derivatives
against Pinocchio 4.1 (tests/fixtures/*_derivatives.json, with and without fext), one state and
one batch; a batch equals the loop of one-state calls bit for bit at any thread count; against
central differences of rbd.rnea on the manifold (Model.integrate); bad shapes refused by name."""

import numpy as np
import pytest

import rbd
from conftest import FIXTURES, assert_close, random_states

DERIVATIVES = ["panda_arm_derivatives.json", "ur5_derivatives.json",
               "solo12_floating_derivatives.json", "planar_base_arm_derivatives.json",
               "arm_floating_body_derivatives.json"]
# rbd's Rust test of the same files agrees to 1e-13 (tests/derivatives_reference.rs)
REL = 1e-12


def load(name):
    import json
    ref = json.loads((FIXTURES / name).read_text())
    urdf = FIXTURES / "urdf" / ref["urdf"]
    model = rbd.Model.from_urdf(str(urdf), floating_base=ref["floating_base"],
                                joint_order="pinocchio")
    model = model.with_gravity(ref["gravity"]).with_armature(ref["armature"])
    assert model.joint_names == ref["joint_names"]
    return ref, model


@pytest.mark.parametrize("name", DERIVATIVES)
def test_derivatives_match_pinocchio_one_state_and_batched(name):
    ref, model = load(name)
    data = model.create_data()
    samples = ref["samples"]
    for k, s in enumerate(samples):
        q, v, a, tau, fext = (np.array(s[key]) for key in ("q", "v", "a", "tau", "fext"))
        dq, dv = rbd.rnea_derivatives(model, data, q, v, a, fext=fext)
        assert_close(f"{name}[{k}] dtau_dq", dq, s["dtau_dq"], REL)
        assert_close(f"{name}[{k}] dtau_dv", dv, s["dtau_dv"], REL)
        dq, dv = rbd.rnea_derivatives(model, data, q, v, a)
        assert_close(f"{name}[{k}] dtau_dq free", dq, s["dtau_dq_free"], REL)
        assert_close(f"{name}[{k}] dtau_dv free", dv, s["dtau_dv_free"], REL)
        assert_close(f"{name}[{k}] M", rbd.crba(model, data, q), s["M"], REL)
        ddq_dq, ddq_dv, minv = rbd.aba_derivatives(model, data, q, v, tau, fext=fext)
        assert_close(f"{name}[{k}] ddq_dq", ddq_dq, s["ddq_dq"], REL)
        assert_close(f"{name}[{k}] ddq_dv", ddq_dv, s["ddq_dv"], REL)
        assert_close(f"{name}[{k}] minv", minv, s["Minv"], REL)
    q, v, a, tau, fext = (np.array([s[key] for s in samples])
                          for key in ("q", "v", "a", "tau", "fext"))
    dq, dv = rbd.rnea_derivatives(model, data, q, v, a, fext=fext)
    assert dq.shape == (len(samples), model.nv, model.nv)
    assert_close(f"{name} batch dtau_dq", dq, [s["dtau_dq"] for s in samples], REL)
    ddq_dq, ddq_dv, minv = rbd.aba_derivatives(model, data, q, v, tau, fext=fext)
    assert_close(f"{name} batch ddq_dv", ddq_dv, [s["ddq_dv"] for s in samples], REL)


def test_a_batch_equals_the_loop_at_every_thread_count(panda):
    data = panda.create_data()
    b, nj = 23, len(panda.joint_names)
    q, v, a = random_states(panda, b)
    fext = np.random.default_rng(5).uniform(-10, 10, (b, nj, 6))
    for f in (rbd.rnea_derivatives, rbd.aba_derivatives):
        for forces in (None, fext):
            loop = [f(panda, data, q[k], v[k], a[k],
                      fext=None if forces is None else forces[k]) for k in range(b)]
            for threads in (1, 2, 3):
                batch = f(panda, data, q, v, a, fext=forces, threads=threads)
                for i, x in enumerate(batch):
                    assert np.array_equal(x, np.array([l[i] for l in loop])), (f.__name__, threads)


def test_the_results_of_a_batch_are_separate_arrays(panda):
    # a batch's results are views of one allocation (python/src/batch.rs,
    # `batched_into_one_array`): each must still be its own (B, nv, nv) array, writeable,
    # C-contiguous, and a write into one must leave the others as they were
    data = panda.create_data()
    q, v, a = random_states(panda, 5)
    results = rbd.aba_derivatives(panda, data, q, v, a)
    copies = [r.copy() for r in results]
    for r in results:
        assert r.shape == (5, 7, 7) and r.flags.c_contiguous and r.flags.writeable
    results[0][...] = np.nan
    for r, c in zip(results[1:], copies[1:]):
        assert np.array_equal(r, c)
    del results
    again = rbd.aba_derivatives(panda, data, q, v, a)
    for r, c in zip(again, copies):
        assert np.array_equal(r, c)


def test_rnea_derivatives_match_central_differences_on_a_floating_base():
    _, model = load("solo12_floating_derivatives.json")
    data = model.create_data()
    rng = np.random.default_rng(11)
    q = model.integrate(model.neutral(), rng.uniform(-1, 1, model.nv))
    v, a = rng.uniform(-2, 2, model.nv), rng.uniform(-2, 2, model.nv)
    dq, _ = rbd.rnea_derivatives(model, data, q, v, a)
    # h = 1e-5: truncation h² |τ'''| and round-off ε |τ| / h both ~1e-9 of τ's scale here
    h, fd = 1e-5, np.zeros((model.nv, model.nv))
    for j in range(model.nv):
        e = np.zeros(model.nv)
        e[j] = h
        fd[:, j] = (rbd.rnea(model, data, model.integrate(q, e), v, a)
                    - rbd.rnea(model, data, model.integrate(q, -e), v, a)) / (2 * h)
    assert_close("dtau_dq vs central differences", dq, fd, 1e-6)


def test_bad_shapes_are_refused_by_name(panda):
    data = panda.create_data()
    n = panda.nv
    with pytest.raises(ValueError, match="fext"):
        rbd.rnea_derivatives(panda, data, np.zeros(n), np.zeros(n), np.zeros(n),
                             fext=np.zeros((2, 6)))
    with pytest.raises(ValueError, match="tau"):
        rbd.aba_derivatives(panda, data, np.zeros(n), np.zeros(n), np.zeros(n + 1))


def euler_step_jacobians(model, data, q, v, tau, dt):
    """One semi-implicit Euler step on the manifold and its Jacobians from Python, as
    docs/derivatives.md writes it: v⁺ = v + dt q̈, q⁺ = q ⊕ v⁺ dt; A = ∂x⁺/∂x, B = ∂x⁺/∂u."""
    n = model.nv
    ddq_dq, ddq_dv, minv = rbd.aba_derivatives(model, data, q, v, tau)
    v_next = v + dt * rbd.aba(model, data, q, v, tau)
    q_next = model.integrate(q, v_next, dt)
    d_q, d_v = model.integrate_jacobians(q, v_next, dt)
    dv = np.hstack([dt * ddq_dq, np.eye(n) + dt * ddq_dv])
    a_jac = np.vstack([d_v @ dv + np.hstack([d_q, np.zeros((n, n))]), dv])
    b_jac = np.vstack([d_v @ (dt * minv), dt * minv])
    return q_next, v_next, a_jac, b_jac


def test_the_euler_step_linearised_from_python_matches_central_differences():
    """aba_derivatives chained with integrate_jacobians on a floating base (Solo-12)."""
    _, model = load("solo12_floating_derivatives.json")
    data = model.create_data()
    rng = np.random.default_rng(3)
    n, dt = model.nv, 0.01
    q = model.integrate(model.neutral(), rng.uniform(-1, 1, n))
    v, tau = rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)
    _, _, a_jac, b_jac = euler_step_jacobians(model, data, q, v, tau, dt)

    def step(q, v, tau):
        v_next = v + dt * rbd.aba(model, data, q, v, tau)
        return model.integrate(q, v_next, dt), v_next

    # h = 1e-6 on a step of 10 ms: truncation ~h² and round-off ~ε/h, both far below 1e-6
    h = 1e-6
    fd_a, fd_b = np.zeros((2 * n, 2 * n)), np.zeros((2 * n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        for col, (plus, minus) in [
            (j, (step(model.integrate(q, e), v, tau), step(model.integrate(q, -e), v, tau))),
            (n + j, (step(q, v + e, tau), step(q, v - e, tau))),
            (2 * n + j, (step(q, v, tau + e), step(q, v, tau - e))),
        ]:
            column = np.concatenate([model.difference(minus[0], plus[0]), plus[1] - minus[1]]) / (2 * h)
            if col < 2 * n:
                fd_a[:, col] = column
            else:
                fd_b[:, col - 2 * n] = column
    assert_close("A = ∂x⁺/∂x", a_jac, fd_a, 1e-6)
    assert_close("B = ∂x⁺/∂u", b_jac, fd_b, 1e-6)
