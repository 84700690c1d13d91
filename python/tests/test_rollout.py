"""`rbd.rollout`: B copies integrated T steps by RK4 (ABA, τ held over each step) equal the loop
of one-state `rbd.aba` calls inside the same RK4 written here, bit for bit (fixed base: the
RK4 of the configuration manifold is the classical one), at every SIMD level and thread
count; the feedback form applies τ + Kp (q_ref − q) + Kd (v_ref − v); Pinocchio 4.1's
`pin.aba` in the same RK4 agrees to round-off; bad arguments are refused by name."""

import numpy as np
import pytest

import rbd
from conftest import random_states

LEVELS = ["scalar", "portable", "avx2"]


def rk4_loop(model, q0, v0, tau, dt, accel):
    """The classical RK4 of `rbd_sim::Rk4::step` (operation for operation), one state."""
    steps = tau.shape[0]
    q, v = q0.copy(), v0.copy()
    qs, vs = [q.copy()], [v.copy()]
    for t in range(steps):
        h = [0.0, 0.5 * dt, 0.5 * dt, dt]
        kq, kv = [], []
        for s in range(4):
            if s == 0:
                qst, vst = q.copy(), v.copy()
            else:
                xi = h[s] * kq[s - 1]
                vst = v + h[s] * kv[s - 1]
                qst = q + xi * 1.0
            kq.append(vst.copy())
            kv.append(accel(qst, vst, tau[t]))
        w = dt / 6.0
        xi = w * (kq[0] + 2.0 * (kq[1] + kq[2]) + kq[3])
        v = v + w * (kv[0] + 2.0 * (kv[1] + kv[2]) + kv[3])
        q = q + xi * 1.0
        qs.append(q.copy())
        vs.append(v.copy())
    return np.array(qs), np.array(vs)


def available(level):
    try:
        rbd.rollout(rbd.Model.from_urdf_string(PENDULUM), np.zeros((1, 1)), np.zeros((1, 1)),
                    np.zeros((1, 1, 1)), 0.01, simd=level)
        return True
    except ValueError:
        return False


PENDULUM = """<robot name="pendulum"><link name="base"/>
<link name="bob"><inertial><origin xyz="0 0 -1"/><mass value="1"/>
<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="hinge" type="continuous"><parent link="base"/><child link="bob"/><axis xyz="0 1 0"/></joint>
</robot>"""


@pytest.mark.parametrize("b", [1, 3, 4, 5, 17])
@pytest.mark.parametrize("threads", [1, 2])
def test_rollout_equals_loop_of_aba_in_rk4(panda, b, threads):
    data = panda.create_data()
    q0, v0, _ = random_states(panda, b, seed=b)
    steps, dt = 5, 0.002
    tau = np.random.default_rng(b).uniform(-2.0, 2.0, (b, steps, panda.nv))
    want_q, want_v = [], []
    for s in range(b):
        q, v = rk4_loop(panda, q0[s], v0[s], tau[s], dt,
                        lambda q, v, t: rbd.aba(panda, data, q, v, t))
        want_q.append(q)
        want_v.append(v)
    want_q, want_v = np.array(want_q), np.array(want_v)
    for level in filter(available, LEVELS):
        q, v = rbd.rollout(panda, q0, v0, tau, dt, threads=threads, simd=level)
        assert q.shape == (b, steps + 1, panda.nq) and v.shape == (b, steps + 1, panda.nv)
        assert np.array_equal(q, want_q), level
        assert np.array_equal(v, want_v), level
    # the default level is one of them
    q, v = rbd.rollout(panda, q0, v0, tau, dt, threads=threads)
    assert np.array_equal(q, want_q) and np.array_equal(v, want_v)


def test_feedback_law_is_applied_at_the_start_of_each_step(panda):
    data = panda.create_data()
    b, steps, dt, nv = 5, 4, 0.002, panda.nv
    q0, v0, _ = random_states(panda, b, seed=3)
    rng = np.random.default_rng(4)
    tau_ff = rng.uniform(-1.0, 1.0, (b, steps, nv))
    q_ref = rng.uniform(-1.0, 1.0, (b, steps, panda.nq))
    v_ref = rng.uniform(-1.0, 1.0, (b, steps, nv))
    kp, kd = np.full(nv, 20.0), np.full(nv, 2.0)
    q, v, applied = rbd.rollout(panda, q0, v0, tau_ff, dt, q_ref=q_ref, v_ref=v_ref, kp=kp, kd=kd)
    assert applied.shape == (b, steps, nv)
    for s in range(b):
        for t in range(steps):
            law = tau_ff[s, t] + kp * (q_ref[s, t] - q[s, t]) + kd * (v_ref[s, t] - v[s, t])
            np.testing.assert_allclose(applied[s, t], law, rtol=1e-14, atol=1e-12)
            # the next state is the open-loop step under the applied torque
            q1, v1 = rbd.rollout(panda, q[s, t][None], v[s, t][None], applied[s, t][None, None], dt)
            assert np.array_equal(q1[0, 1], q[s, t + 1]) and np.array_equal(v1[0, 1], v[s, t + 1])
    # a full gain matrix with the same diagonal gives the same torques
    _, _, full = rbd.rollout(panda, q0, v0, tau_ff, dt, q_ref=q_ref, v_ref=v_ref,
                             kp=np.diag(kp), kd=np.diag(kd))
    assert np.array_equal(full, applied)


def test_rollout_matches_pinocchio_aba_in_the_same_rk4(panda):
    pin = pytest.importorskip("pinocchio")
    from conftest import ROBOTS
    pmodel = pin.buildModelFromUrdf(str(ROBOTS / "panda_arm.urdf"))
    pdata = pmodel.createData()
    b, steps, dt = 3, 20, 0.001
    q0, v0, _ = random_states(panda, b, seed=11)
    tau = np.random.default_rng(12).uniform(-2.0, 2.0, (b, steps, panda.nv))
    q, v = rbd.rollout(panda, q0, v0, tau, dt)
    for s in range(b):
        want_q, want_v = rk4_loop(panda, q0[s], v0[s], tau[s], dt,
                                  lambda q, v, t: pin.aba(pmodel, pdata, q, v, t).copy())
        np.testing.assert_allclose(q[s], want_q, rtol=0, atol=1e-11)
        np.testing.assert_allclose(v[s], want_v, rtol=0, atol=1e-9)


def test_bad_arguments_are_refused_by_name(panda):
    q0, v0 = np.zeros((2, 7)), np.zeros((2, 7))
    tau = np.zeros((2, 3, 7))
    with pytest.raises(ValueError, match="v0: expected shape"):
        rbd.rollout(panda, q0, np.zeros((3, 7)), tau, 0.01)
    with pytest.raises(ValueError, match="tau: expected shape"):
        rbd.rollout(panda, q0, v0, np.zeros((2, 3, 6)), 0.01)
    with pytest.raises(ValueError, match="dt: must be a positive"):
        rbd.rollout(panda, q0, v0, tau, 0.0)
    with pytest.raises(ValueError, match="q_ref: required"):
        rbd.rollout(panda, q0, v0, tau, 0.01, kp=np.ones(7))
    with pytest.raises(ValueError, match="kp: expected shape"):
        rbd.rollout(panda, q0, v0, tau, 0.01, q_ref=np.zeros((2, 3, 7)), kp=np.ones(6))
    with pytest.raises(ValueError, match="simd: expected one of"):
        rbd.rollout(panda, q0, v0, tau, 0.01, simd="sse9")
    with pytest.raises(ValueError, match="q0: expected a float64"):
        rbd.rollout(panda, q0.astype(np.float32), v0, tau, 0.01)
