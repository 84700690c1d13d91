"""Floating bases from Python: Model.from_urdf(path, floating_base=True) gives Pinocchio's
free-flyer layout (q = [p, quaternion x y z w, joints], nq = nv + 1); integrate and difference
on the manifold against Pinocchio 4.1 (pin.integrate); the pickle keeps the base. The dynamics
against Pinocchio run in test_pinocchio_fixtures.py on the same files."""

import pickle

import numpy as np
import pytest

import rbd
from conftest import ROBOTS, assert_close, load_reference, reference_model


@pytest.mark.parametrize("name", ["solo12_floating.json", "talos_floating.json"])
def test_integrate_and_difference_match_pinocchio(name):
    ref = load_reference(name)
    model = reference_model(ref)
    assert model.floating_base and model.nq == model.nv + 1
    assert model.joint_names[0] == "root_joint"
    for k, sample in enumerate(ref["samples"]):
        q, v = np.array(sample["q"]), np.array(sample["v"])
        q_next = model.integrate(q, v, 0.01)
        assert_close(f"{name}[{k}] integrate", q_next, sample["q_next"])
        assert_close(f"{name}[{k}] difference", model.difference(q, q_next), 0.01 * v)


def test_floating_base_layout_and_pickle():
    fixed = rbd.Model.from_urdf(ROBOTS / "solo12.urdf")
    model = rbd.Model.from_urdf(ROBOTS / "solo12.urdf", floating_base=True)
    assert (fixed.nq, fixed.nv, fixed.floating_base) == (12, 12, False)
    assert (model.nq, model.nv) == (19, 18)
    q = model.neutral()
    assert list(q[:7]) == [0, 0, 0, 0, 0, 0, 1]
    lower, upper = model.position_limits
    assert lower.shape == upper.shape == (19,)
    assert np.all(np.isinf(lower[:7])) and np.all(lower[7:] == -10.0)
    # free fall: no torque, the base falls at g, the legs stay put
    data = model.create_data()
    ddq = rbd.aba(model, data, q, np.zeros(18), np.zeros(18))
    assert_close("free fall", ddq, [0, 0, -9.81] + [0] * 15)
    copy = pickle.loads(pickle.dumps(model.with_armature(0.01)))
    assert copy.floating_base and copy.nq == 19 and np.all(copy.armature == 0.01)
    with pytest.raises(ValueError, match=r"\(19,\)"):
        rbd.rnea(model, data, np.zeros(18), np.zeros(18), np.zeros(18))
    with pytest.raises(ValueError, match="root_joint"):
        model.integrate(np.zeros(19), np.zeros(18))
