"""The one-state fast path (python/src/one_state.rs) of rnea, nonlinear_effects,
gravity_torque, crba, aba and minverse: plain float64 1-D arrays go straight to the rbd-core
function, everything else takes the general path. Both must give the same bits, and every
input the fast path passes on must get the general path's conversion or error."""

import numpy as np
import pytest

import rbd
from conftest import ROBOTS, random_states
from test_batch import CALLS

# the functions with a one-state fast path, called as test_batch calls them
FAST = {
    name: CALLS[name]
    for name in ("rnea", "nonlinear_effects", "gravity_torque", "crba", "aba", "minverse")
}
MATRICES = {"crba", "minverse"}


def models():
    """A chain (the Panda arm), a planar chain, and a floating-base tree (nq = nv + 1, the
    free flyer's 6-DOF joint block): the fast path on each joint kind."""
    return {
        "panda_arm": rbd.Model.from_urdf(ROBOTS / "panda_arm.urdf"),
        "planar3": rbd.Model.from_urdf(ROBOTS / "planar3.urdf"),
        "solo12_floating": rbd.Model.from_urdf(ROBOTS / "solo12.urdf", floating_base=True),
    }


MODELS = models()


def states(model, count, seed):
    """Random states; a floating base's quaternion normalised (any q is accepted, but a
    unit quaternion is the physical case)."""
    q, v, a = random_states(model, count, seed=seed)
    if model.floating_base:
        q[:, 3:7] /= np.linalg.norm(q[:, 3:7], axis=1, keepdims=True)
    return q, v, a


def bits(x):
    """The exact bytes of a float64 result (np.array_equal would let -0.0 == 0.0 pass)."""
    x = np.asarray(x)
    assert x.dtype == np.float64 and x.flags.c_contiguous
    return x.tobytes()


def shape(model, name):
    return (model.nv, model.nv) if name in MATRICES else (model.nv,)


@pytest.mark.parametrize("robot", MODELS)
@pytest.mark.parametrize("name", FAST)
def test_fast_path_has_the_bits_of_the_general_path(robot, name):
    model, call = MODELS[robot], FAST[name]
    data = model.create_data()
    q, v, a = states(model, 5, seed=3)
    batch = call(model, data, q, v, a)  # the batch driver (and SIMD lanes for 4 of the 5)
    for k in range(5):
        fast = call(model, data, q[k], v[k], a[k])
        assert fast.shape == shape(model, name) and fast.flags.owndata and fast.flags.writeable
        # a batch of one row: the batch driver's scalar path
        one_row = call(model, data, q[k : k + 1], v[k : k + 1], a[k : k + 1])[0]
        # lists: converted, then the general one-state path
        lists = call(model, data, list(q[k]), list(v[k]), list(a[k]))
        # threads= given: the general path too
        threaded = call(model, data, q[k], v[k], a[k], threads=1)
        out = np.full(shape(model, name), np.nan)
        assert call(model, data, q[k], v[k], a[k], out=out) is out
        for what, other in (("batch row", batch[k]), ("batch of one", one_row), ("lists", lists),
                            ("threads=1", threaded), ("out=", out)):
            assert bits(fast) == bits(other), (robot, name, k, what)


@pytest.mark.parametrize("robot", MODELS)
def test_fast_path_identities(robot):
    """The fast results against each other: M a + N = τ (RNEA), ABA inverts RNEA, M⁻¹ M = I,
    g = N at v = 0, M symmetric (written from the engine's column-major matrix)."""
    model = MODELS[robot]
    data = model.create_data()
    q, v, a = states(model, 4, seed=8)
    for k in range(4):
        tau = rbd.rnea(model, data, q[k], v[k], a[k])
        mass = rbd.crba(model, data, q[k])
        nle = rbd.nonlinear_effects(model, data, q[k], v[k])
        scale = 1 + np.abs(tau).max()
        assert np.abs(mass @ a[k] + nle - tau).max() < 1e-12 * scale
        assert np.array_equal(mass, mass.T)
        assert np.abs(rbd.aba(model, data, q[k], v[k], tau) - a[k]).max() < 1e-9 * (1 + np.abs(a[k]).max())
        minv = rbd.minverse(model, data, q[k])
        assert np.abs(minv @ mass - np.eye(model.nv)).max() < 1e-9
        zero = np.zeros(model.nv)
        assert bits(rbd.gravity_torque(model, data, q[k])) == bits(rbd.nonlinear_effects(model, data, q[k], zero))


class Vector(np.ndarray):
    """An ndarray subclass: not the fast path (a subclass may override anything)."""


def test_inputs_the_fast_path_passes_on_keep_their_conversion_or_error(panda):
    data = panda.create_data()
    q, v, a = (x[0] for x in random_states(panda, 1, seed=2))
    tau = bits(rbd.rnea(panda, data, q, v, a))
    # converted or read in place by the general path: the same bits
    assert bits(rbd.rnea(panda, data, q.view(Vector), v, a)) == tau
    assert bits(rbd.rnea(panda, data, q, list(v), a)) == tau
    wide = np.zeros((2, 7))
    wide[0] = q
    assert bits(rbd.rnea(panda, data, wide[0], v, a)) == tau  # a C-contiguous row
    # refused with the general path's messages
    with pytest.raises(ValueError, match=r"q: expected a float64 array of shape \(7,\) for one state or \(B, 7\) for a batch, found dtype float32"):
        rbd.rnea(panda, data, q.astype(np.float32), v, a)
    with pytest.raises(ValueError, match=r"a: expected shape \(7,\) for one state or \(B, 7\) for a batch, found \(6,\)"):
        rbd.rnea(panda, data, q, v, a[:6])
    with pytest.raises(ValueError, match="v: the array is not C-contiguous"):
        rbd.rnea(panda, data, q, np.repeat(v, 2)[::2], a)
    with pytest.raises(ValueError, match=r"tau: expected shape \(7,\) for one state or \(B, 7\) for a batch, found \(1, 7, 1\)"):
        rbd.aba(panda, data, q, v, a.reshape(1, 7, 1))
    with pytest.raises(ValueError, match=r"v: is one state \(1-D\), but q is a batch of 1 \(2-D\)"):
        rbd.nonlinear_effects(panda, data, np.stack([q]), v)
    with pytest.raises(ValueError, match=r"data was not created for model 'panda'"):
        rbd.crba(panda, rbd.Model.from_urdf(ROBOTS / "planar3.urdf").create_data(), q)
    with pytest.raises(ValueError, match="threads: must be at least 1"):
        rbd.rnea(panda, data, q, v, a, threads=0)


def unaligned(values):
    """A float64 view at byte offset 1 of a byte buffer: C-contiguous but not aligned."""
    raw = np.zeros(8 * len(values) + 1, dtype=np.uint8)
    view = raw[1:].view(np.float64)
    view[:] = values
    assert view.flags.c_contiguous and not view.flags.aligned
    return view


def test_unaligned_arrays_are_refused_by_name(panda):
    data = panda.create_data()
    q, v, a = (x[0] for x in random_states(panda, 1, seed=4))
    with pytest.raises(ValueError, match=r"v: the array's data is not aligned for float64 .*np.require\(v, requirements='CA'\)"):
        rbd.rnea(panda, data, q, unaligned(v), a)
    with pytest.raises(ValueError, match="q: the array's data is not aligned"):
        rbd.rnea(panda, data, unaligned(q), v, a)
    out = unaligned(np.zeros(7))
    with pytest.raises(ValueError, match="out: the array's data is not aligned"):
        rbd.rnea(panda, data, q, v, a, out=out)
    assert not out.any(), "a refused out= is left untouched"
    # the remedy the message names works, with the same bits
    fixed = np.require(unaligned(v), requirements="CA")
    assert bits(rbd.rnea(panda, data, q, fixed, a)) == bits(rbd.rnea(panda, data, q, v, a))


def test_a_singular_state_raises_the_general_paths_error():
    """ABA and M⁻¹ fail on the fast path with the message of the general one."""
    text = (ROBOTS / "planar3.urdf").read_text()
    start = text.index("<inertial>", text.index('name="link3"'))
    end = text.index("</inertial>", start) + len("</inertial>")
    model = rbd.Model.from_urdf_string(text[:start] + text[end:])
    data = model.create_data()
    z, one = np.zeros(3), np.ones(3)
    messages = []
    for q, v, tau in ((z, z, one), (list(z), list(z), list(one))):
        with pytest.raises(rbd.DynamicsError, match="joint 'joint3'.*no inertia") as fast:
            rbd.aba(model, data, q, v, tau)
        with pytest.raises(rbd.DynamicsError, match="joint 'joint3'") as inverse:
            rbd.minverse(model, data, q)
        messages.append((str(fast.value), str(inverse.value)))
    assert messages[0] == messages[1]
    # the Data is still usable after a failure
    tau = rbd.rnea(model, data, z, z, one)
    assert bits(tau) == bits(rbd.rnea(model, data, [0.0] * 3, [0.0] * 3, [1.0] * 3))
