"""Shared paths and helpers of the pytest suite (run from anywhere; the repository is found
from this file's location)."""

import json
import os
import pathlib

import numpy as np
import pytest

import rbd

ROOT = pathlib.Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "tests" / "fixtures"
ROBOTS = ROOT / "robots"
SCENARIOS = ROOT / "scenarios"

# the Pinocchio 4.1 fixtures (tests/fixtures/README.md)
REFERENCES = [
    "planar3.json",
    "planar3_gravity.json",
    "panda_arm.json",
    "panda.json",
    "ur5.json",
    # rotor inertia and floating bases (nq = nv + 1)
    "panda_arm_armature.json",
    "solo12_floating.json",
    "solo12_floating_armature.json",
    "talos_floating.json",
]

def rbd_sim_binary():
    """The rbd-sim binary the tests compare with: `RBD_SIM`, else target/{debug,release}/rbd-sim.
    Where `RBD_SIM` or `CI` is set (CI) a missing binary fails the test; elsewhere it skips."""
    if "RBD_SIM" in os.environ:
        path = pathlib.Path(os.environ["RBD_SIM"])
        if not path.is_file():
            pytest.fail(f"RBD_SIM={path} names no file")
        return path
    for profile in ("debug", "release"):
        path = ROOT / "target" / profile / "rbd-sim"
        if path.is_file():
            return path
    if os.environ.get("CI"):
        pytest.fail("no rbd-sim binary: set RBD_SIM (CI is set, so this does not skip)")
    pytest.skip("no rbd-sim binary: build it (cargo build --bin rbd-sim) or set RBD_SIM")


# agreement promised against Pinocchio: 1e-9 relative to the size of each quantity
REL = 1e-9


def load_reference(name):
    return json.loads((FIXTURES / name).read_text())


def reference_model(reference):
    model = rbd.Model.from_urdf(
        FIXTURES / "urdf" / reference["urdf"],
        joint_order="pinocchio",
        floating_base=reference.get("floating_base", False),
    )
    model = model.with_gravity(reference["gravity"])
    if "armature" in reference:
        model = model.with_armature(reference["armature"])
    return model


def assert_close(what, got, want, rel=REL):
    """max |got − want| ≤ rel · max(1, max |want|)."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    assert got.shape == want.shape, f"{what}: shape {got.shape} vs {want.shape}"
    scale = max(1.0, float(np.max(np.abs(want), initial=0.0)))
    err = float(np.max(np.abs(got - want), initial=0.0))
    assert err <= rel * scale, f"{what}: max error {err:e} exceeds {rel:e} × {scale}"


@pytest.fixture(scope="session")
def panda():
    return rbd.Model.from_urdf(ROBOTS / "panda_arm.urdf")


@pytest.fixture(scope="session")
def planar3():
    return rbd.Model.from_urdf(ROBOTS / "planar3.urdf")


def random_states(model, count, seed=7):
    """`count` random (q, v, a) rows within ±1.5 (rad, rad/s, rad/s²), C-contiguous float64."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-1.5, 1.5, (count, model.nq))
    v = rng.uniform(-1.5, 1.5, (count, model.nv))
    a = rng.uniform(-1.5, 1.5, (count, model.nv))
    return q, v, a
