"""One state with `out=`: written in place, equal to the call without it, and every bad
`out=` refused with a message naming it and the expected shape, whether or not a batch is
running on another thread (while one runs, one-state calls take numpy's borrows of their
arrays, so an array the batch writes is refused instead of read while it changes)."""

import sys
import threading

import numpy as np
import pytest

import rbd
from conftest import random_states
from test_batch import CALLS, SHAPES

VECTOR_CALLS = [name for name in CALLS if SHAPES[name]]


@pytest.mark.parametrize("name", VECTOR_CALLS)
def test_one_state_out_is_written_in_place(panda, name):
    call = CALLS[name]
    data = panda.create_data()
    q, v, a = random_states(panda, 3, seed=5)
    for k in range(3):
        out = np.full(SHAPES[name], np.nan)
        assert call(panda, data, q[k], v[k], a[k], out=out) is out
        assert np.array_equal(out, call(panda, data, q[k], v[k], a[k])), (name, k)
    # a row of a larger array is C-contiguous: written in place too
    rows = np.full((3, *SHAPES[name]), np.nan)
    for k in range(3):
        assert call(panda, data, q[k], v[k], a[k], out=rows[k]) is not None
    assert np.array_equal(rows, call(panda, data, q, v, a)), name


def test_one_state_bad_out_arrays(panda):
    data = panda.create_data()
    q, v, a = (np.full(7, x) for x in (0.3, -0.2, 0.1))
    with pytest.raises(ValueError, match=r"out: expected shape \(7,\), found \(6,\)"):
        rbd.rnea(panda, data, q, v, a, out=np.zeros(6))
    with pytest.raises(ValueError, match=r"out: expected shape \(7, 7\), found \(49,\)"):
        rbd.crba(panda, data, q, out=np.zeros(49))
    with pytest.raises(ValueError, match=r"out: expected a float64 array of shape \(7,\), found dtype float32"):
        rbd.rnea(panda, data, q, v, a, out=np.zeros(7, dtype=np.float32))
    with pytest.raises(ValueError, match=r"out: expected a float64 array of shape \(7,\), found dtype int64"):
        rbd.aba(panda, data, q, v, a, out=np.zeros(7, dtype=np.int64))
    with pytest.raises(ValueError, match=r"out: expected a float64 array of shape \(7,\), found list"):
        rbd.rnea(panda, data, q, v, a, out=[0.0] * 7)
    with pytest.raises(ValueError, match="out: the array must be C-contiguous"):
        rbd.rnea(panda, data, q, v, a, out=np.zeros(14)[::2])
    with pytest.raises(ValueError, match="out: the array must be C-contiguous"):
        rbd.crba(panda, data, q, out=np.zeros((7, 7), order="F"))
    readonly = np.zeros(7)
    readonly.flags.writeable = False
    with pytest.raises(ValueError, match=r"out: cannot write into the array \(it is read-only\)"):
        rbd.rnea(panda, data, q, v, a, out=readonly)
    assert not readonly.any(), "a refused out= is left untouched"
    for alias in (q, v, a):
        with pytest.raises(ValueError, match="out: cannot write .*it overlaps an input"):
            rbd.rnea(panda, data, q, v, a, out=alias)
    both = np.zeros(14)
    with pytest.raises(ValueError, match="overlaps an input"):
        rbd.rnea(panda, data, both[:7], v, a, out=both[3:10])
    # the inputs are unchanged by the refusals
    assert np.array_equal(q, np.full(7, 0.3)) and np.array_equal(a, np.full(7, 0.1))


def test_one_state_calls_beside_a_running_batch(panda):
    """While a batch runs with the GIL released, a one-state call that reads the batch's `out=`
    (or writes into its input) is refused by name, and the others return the right values."""
    data, batch_data = panda.create_data(), panda.create_data()
    qb, vb, ab = random_states(panda, 100_000, seed=3)
    out = np.zeros((100_000, 7, 7))
    q, v, a = (np.full(7, x) for x in (0.3, -0.2, 0.1))
    expected = rbd.rnea(panda, data, q, v, a)
    refused = {"reads the batch's out": 0, "writes the batch's input": 0}
    started = threading.Event()

    def batch():
        started.set()
        rbd.crba(panda, batch_data, qb, out=out, threads=1)

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-4)
    try:
        worker = threading.Thread(target=batch)
        worker.start()
        started.wait()
        while worker.is_alive():
            try:
                rbd.crba(panda, data, out[0, 0], out=np.zeros((7, 7)))
            except ValueError as e:
                assert "q: cannot read the array" in str(e), e
                refused["reads the batch's out"] += 1
            try:
                rbd.rnea(panda, data, q, v, a, out=qb[7])
            except ValueError as e:
                assert "out: cannot write into the array" in str(e), e
                refused["writes the batch's input"] += 1
            assert np.array_equal(rbd.rnea(panda, data, q, v, a), expected)
            assert np.array_equal(rbd.rnea(panda, data, q, v, a, out=np.empty(7)), expected)
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    assert all(refused.values()), refused
    # after the batch, no borrow is left: the same calls go through
    rbd.crba(panda, data, out[0, 0], out=np.zeros((7, 7)))
