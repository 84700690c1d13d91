"""Batches: every function on (B, n) arrays equals the loop over its rows, bit for bit, with
any thread count, and `out=` writes in place."""

import numpy as np
import pytest

import rbd
from conftest import random_states

FRAME = "panda_link8"

# (name, call on (q, v, a) given the model and data); each works on one state and on a batch
CALLS = {
    "rnea": lambda m, d, q, v, a, **kw: rbd.rnea(m, d, q, v, a, **kw),
    "nonlinear_effects": lambda m, d, q, v, a, **kw: rbd.nonlinear_effects(m, d, q, v, **kw),
    "gravity_torque": lambda m, d, q, v, a, **kw: rbd.gravity_torque(m, d, q, **kw),
    "crba": lambda m, d, q, v, a, **kw: rbd.crba(m, d, q, **kw),
    "aba": lambda m, d, q, v, a, **kw: rbd.aba(m, d, q, v, a, **kw),
    "minverse": lambda m, d, q, v, a, **kw: rbd.minverse(m, d, q, **kw),
    "coriolis_matrix": lambda m, d, q, v, a, **kw: rbd.coriolis_matrix(m, d, q, v, **kw),
    "kinetic_energy": lambda m, d, q, v, a, **kw: rbd.kinetic_energy(m, d, q, v, **kw),
    "potential_energy": lambda m, d, q, v, a, **kw: rbd.potential_energy(m, d, q, **kw),
    "frame_jacobian_lwa": lambda m, d, q, v, a, **kw: rbd.frame_jacobian(m, d, q, FRAME, **kw),
    "frame_jacobian_world": lambda m, d, q, v, a, **kw: rbd.frame_jacobian(m, d, q, FRAME, "world", **kw),
    "frame_jacobian_local": lambda m, d, q, v, a, **kw: rbd.frame_jacobian(m, d, q, FRAME, "local", **kw),
    "frame_jdot_qdot_lwa": lambda m, d, q, v, a, **kw: rbd.frame_jdot_qdot(m, d, q, v, FRAME, **kw),
    "frame_jdot_qdot_world": lambda m, d, q, v, a, **kw: rbd.frame_jdot_qdot(m, d, q, v, FRAME, "world", **kw),
    "frame_jdot_qdot_local": lambda m, d, q, v, a, **kw: rbd.frame_jdot_qdot(m, d, q, v, FRAME, "local", **kw),
}

SHAPES = {
    "rnea": (7,), "nonlinear_effects": (7,), "gravity_torque": (7,), "crba": (7, 7), "aba": (7,),
    "minverse": (7, 7),
    "coriolis_matrix": (7, 7), "kinetic_energy": (), "potential_energy": (),
    "frame_jacobian_lwa": (6, 7), "frame_jacobian_world": (6, 7), "frame_jacobian_local": (6, 7),
    "frame_jdot_qdot_lwa": (6,), "frame_jdot_qdot_world": (6,), "frame_jdot_qdot_local": (6,),
}


@pytest.mark.parametrize("name", CALLS)
def test_batch_equals_loop(panda, name):
    call = CALLS[name]
    data = panda.create_data()
    q, v, a = random_states(panda, 37)
    batch = call(panda, data, q, v, a)
    assert batch.shape == (37, *SHAPES[name]) and batch.dtype == np.float64
    loop = np.array([call(panda, data, q[k], v[k], a[k]) for k in range(37)])
    assert np.array_equal(batch, loop), name


@pytest.mark.parametrize("name", CALLS)
def test_thread_counts_give_identical_bits(panda, name):
    call = CALLS[name]
    data = panda.create_data()
    q, v, a = random_states(panda, 101, seed=11)
    one = call(panda, data, q, v, a, threads=1)
    for threads in (2, 3, 8, 200):
        assert np.array_equal(one, call(panda, data, q, v, a, threads=threads)), (name, threads)
    assert np.array_equal(one, call(panda, data, q, v, a))


@pytest.mark.parametrize("name", CALLS)
def test_out_is_written_in_place(panda, name):
    call = CALLS[name]
    data = panda.create_data()
    q, v, a = random_states(panda, 9)
    out = np.full((9, *SHAPES[name]), np.nan)
    returned = call(panda, data, q, v, a, out=out)
    assert returned is out
    assert np.array_equal(out, call(panda, data, q, v, a))
    # one state into a preallocated array too
    single = np.full(SHAPES[name], np.nan)
    if SHAPES[name]:
        assert call(panda, data, q[0], v[0], a[0], out=single) is single
        assert np.array_equal(single, call(panda, data, q[0], v[0], a[0]))


def test_frame_placement_batch_equals_loop(panda):
    data = panda.create_data()
    q, _, _ = random_states(panda, 13)
    translations, rotations = rbd.frame_placement(panda, data, q, FRAME)
    assert translations.shape == (13, 3) and rotations.shape == (13, 3, 3)
    for k in range(13):
        t, r = rbd.frame_placement(panda, data, q[k], FRAME)
        assert np.array_equal(t, translations[k]) and np.array_equal(r, rotations[k])
    index = panda.frame_names.index(FRAME)
    t, r = rbd.frame_placement(panda, data, q, index, threads=1)
    assert np.array_equal(t, translations) and np.array_equal(r, rotations)


def test_empty_batch(panda):
    data = panda.create_data()
    empty = np.zeros((0, 7))
    assert rbd.rnea(panda, data, empty, empty, empty).shape == (0, 7)
    assert rbd.crba(panda, data, empty).shape == (0, 7, 7)
    assert rbd.kinetic_energy(panda, data, empty, empty).shape == (0,)


def test_empty_batch_of_several_results(panda):
    # the results of a batch with several of one shape share one allocation
    data = panda.create_data()
    empty = np.zeros((0, 7))
    results = rbd.aba_derivatives(panda, data, empty, empty, empty)
    assert [r.shape for r in results] == [(0, 7, 7)] * 3


def test_float64_arrays_of_another_descriptor_are_read(panda):
    # numpy's own float64 descriptor is recognised by its address (python/src/batch.rs,
    # `as_array`); an equivalent descriptor object of its own must take the general route
    data = panda.create_data()
    q, v, a = np.random.default_rng(3).uniform(-1, 1, (3, 2, 7))
    other = np.dtype(np.float64, metadata={"unit": "rad"})
    assert other is not np.dtype(np.float64)
    for x in (q, q[0]):
        y = x.astype(other)
        assert y.dtype is not np.dtype(np.float64)
        expected = rbd.rnea(panda, data, x, x, x)
        assert np.array_equal(rbd.rnea(panda, data, y, y, y), expected)
    swapped = q[0].astype(">f8")
    with pytest.raises(ValueError, match="q: expected a float64 array .* found dtype >f8"):
        rbd.rnea(panda, data, swapped, v[0], a[0])


def test_lists_are_accepted_for_one_state(panda):
    data = panda.create_data()
    q = [0.1, -0.2, 0.3, -1.4, 0.5, 1.6, 0.7]
    assert np.array_equal(rbd.gravity_torque(panda, data, q), rbd.gravity_torque(panda, data, np.array(q)))
    assert np.array_equal(rbd.gravity_torque(panda, data, [q, q]), rbd.gravity_torque(panda, data, np.array([q, q])))


def test_energies_of_one_state_are_floats(panda):
    data = panda.create_data()
    q, v, _ = random_states(panda, 1)
    assert isinstance(rbd.kinetic_energy(panda, data, q[0], v[0]), float)
    assert isinstance(rbd.potential_energy(panda, data, q[0]), float)


def test_batch_releases_the_gil(panda):
    """While a batch runs in one Python thread, another runs Python code; and two threads
    running batches at once, each with its own Data, get the results one after the other
    gives."""
    import threading

    q, v, a = random_states(panda, 200_000, seed=2)
    started, count = threading.Event(), 0

    def work():
        started.set()
        rbd.rnea(panda, panda.create_data(), q, v, a, threads=1)

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    while worker.is_alive():
        count += 1
    worker.join()
    # holding the GIL, the call (tens of ms) would leave this thread a handful of iterations
    assert count > 1000, count

    expected = rbd.rnea(panda, panda.create_data(), q[:2000], v[:2000], a[:2000], threads=1)
    results = [None, None]

    def batch(k):
        results[k] = rbd.rnea(panda, panda.create_data(), q[:2000], v[:2000], a[:2000], threads=1)

    threads = [threading.Thread(target=batch, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(r, expected) for r in results)


def test_one_data_is_one_caller_at_a_time(panda):
    """A Data busy in a batch on another thread is refused, not shared."""
    import threading

    q, v, a = random_states(panda, 200_000, seed=4)
    data = panda.create_data()
    started = threading.Event()
    worker = threading.Thread(target=lambda: (started.set(), rbd.rnea(panda, data, q, v, a, threads=1)))
    worker.start()
    started.wait()
    refused = None
    while worker.is_alive() and refused is None:
        try:
            rbd.gravity_torque(panda, data, q[0])
        except ValueError as e:
            refused = str(e)
    worker.join()
    assert refused is not None and "data: in use by another call" in refused


@pytest.mark.parametrize("name", ["rnea", "nonlinear_effects", "gravity_torque", "aba"])
@pytest.mark.parametrize("b", [1, 3, 4, 5, 17])
@pytest.mark.parametrize("threads", [1, 2])
def test_lane_path_equals_loop_bit_for_bit(panda, name, b, threads):
    """The SIMD lane path (groups of 4 states with AVX2, the rest one by one) gives the bits of
    the one-state calls, for batch sizes that are not multiples of the lane count."""
    call = CALLS[name]
    data = panda.create_data()
    q, v, a = random_states(panda, b, seed=100 + b)
    q[0] = 0.0  # signed zeros and exact zeros in the first group
    v[0] = -0.0
    batch = call(panda, data, q, v, a, threads=threads)
    loop = np.array([call(panda, data, q[k], v[k], a[k]) for k in range(b)])
    assert batch.tobytes() == loop.tobytes(), (name, b, threads)
