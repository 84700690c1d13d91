"""A Model survives pickling (so Ray, Dask and multiprocessing can ship it)."""

import pickle

import numpy as np

import rbd
from conftest import FIXTURES, random_states


def test_pickle_round_trip(panda):
    copy = pickle.loads(pickle.dumps(panda))
    assert isinstance(copy, rbd.Model)
    assert copy.joint_names == panda.joint_names and copy.frame_names == panda.frame_names
    assert (copy.nq, copy.nv, copy.name) == (panda.nq, panda.nv, panda.name)
    q, v, a = random_states(panda, 16)
    assert np.array_equal(
        rbd.rnea(copy, copy.create_data(), q, v, a), rbd.rnea(panda, panda.create_data(), q, v, a)
    )
    assert np.array_equal(rbd.crba(copy, copy.create_data(), q), rbd.crba(panda, panda.create_data(), q))


def test_pickle_keeps_gravity_and_string_models():
    text = (FIXTURES / "urdf" / "planar3.urdf").read_text()
    model = rbd.Model.from_urdf_string(text).with_gravity([0.0, -9.81, 0.0])
    copy = pickle.loads(pickle.dumps(model, protocol=pickle.HIGHEST_PROTOCOL))
    assert list(copy.gravity) == [0.0, -9.81, 0.0]
    q = np.array([0.3, -0.2, 0.9])
    assert np.array_equal(
        rbd.gravity_torque(copy, copy.create_data(), q), rbd.gravity_torque(model, model.create_data(), q)
    )
    assert np.any(rbd.gravity_torque(copy, copy.create_data(), q) != 0.0)


def test_model_in_a_subprocess(panda):
    """multiprocessing ships the model to a worker process and the worker computes."""
    import multiprocessing

    q, v, a = random_states(panda, 4)
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        got = pool.apply(_rnea, (panda, q, v, a))
    assert np.array_equal(got, rbd.rnea(panda, panda.create_data(), q, v, a))


def _rnea(model, q, v, a):
    return rbd.rnea(model, model.create_data(), q, v, a)
