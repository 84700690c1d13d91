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


def test_pickle_keeps_the_joint_order():
    copy = pickle.loads(pickle.dumps(rbd.Model.from_urdf_string(SIBLINGS, joint_order="pinocchio")))
    assert copy.joint_order == "pinocchio"
    assert copy.joint_names == ["a_joint", "b_joint"]


# a base with two child joints whose file order is not their alphabetical order
SIBLINGS = """<robot name="siblings">
  <link name="base"/>
  <joint name="b_joint" type="revolute"><parent link="base"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="a_joint" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="a"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>"""


def test_joint_order_option(tmp_path):
    file_order = rbd.Model.from_urdf_string(SIBLINGS)
    assert file_order.joint_order == "file" and file_order.joint_names == ["b_joint", "a_joint"]
    path = tmp_path / "siblings.urdf"
    path.write_text(SIBLINGS)
    pinocchio = rbd.Model.from_urdf(path, joint_order="pinocchio")
    assert pinocchio.joint_names == ["a_joint", "b_joint"]
    # the same robot, its vectors permuted
    q = np.array([0.3, -0.4])
    g_file = rbd.crba(file_order, file_order.create_data(), q)
    g_pin = rbd.crba(pinocchio, pinocchio.create_data(), q[::-1].copy())
    assert np.array_equal(g_file, g_pin[::-1, ::-1])


def test_armature_adds_to_the_diagonal_and_travels_in_the_pickle(panda):
    armature = 0.05 + 0.1 * np.arange(panda.nv)
    model = panda.with_armature(armature)
    assert np.array_equal(model.armature, armature) and not np.any(panda.armature)
    q, v, a = random_states(panda, 3)
    added = rbd.crba(model, model.create_data(), q) - rbd.crba(panda, panda.create_data(), q)
    assert np.allclose(added, np.broadcast_to(np.diag(armature), added.shape), atol=1e-12)
    tau = rbd.rnea(model, model.create_data(), q, v, a)
    assert np.allclose(tau - rbd.rnea(panda, panda.create_data(), q, v, a), armature * a, atol=1e-11)
    assert np.allclose(rbd.aba(model, model.create_data(), q, v, tau), a, atol=1e-9)
    copy = pickle.loads(pickle.dumps(model))
    assert np.array_equal(copy.armature, armature)
    assert np.array_equal(model.with_gravity([0.0, 0.0, 0.0]).armature, armature)
    assert np.array_equal(panda.with_armature(0.2).armature, np.full(panda.nv, 0.2))


def test_bad_armature_names_the_joint(panda):
    import pytest

    bad = np.zeros(panda.nv)
    bad[3] = -1.0
    with pytest.raises(ValueError, match=panda.joint_names[3]):
        panda.with_armature(bad)
    with pytest.raises(ValueError, match="armature"):
        panda.with_armature([0.1])
