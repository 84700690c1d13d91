"""The Python examples run, and MuJoCo's plant reproduces rbd's peaks.

The band: with the same plant (constraints and passive forces off, RK4 at the scenario's
step, torque held over each step) MuJoCo and rbd differ only by round-off and by the planar
rods' bounded 1e-9 kg·m² moment about their own axis, which planar motion does not excite.
Measured: peak |τ| relative difference 2e-10 (planar, stability-switching), 0 (iiwa);
asserted: 1e-6 relative on the peak and on the whole torque history."""

import importlib.util
import os

import pytest

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"
BAND = 1e-6


def example(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def require(package):
    """CI installs the examples' packages: there a missing one fails; elsewhere it skips."""
    if os.environ.get("CI"):
        return importlib.import_module(package)
    return pytest.importorskip(package)


@pytest.mark.parametrize("scenario", ["planar3 (paper)", "KUKA iiwa, 3D position"])
def test_mujoco_plant_reproduces_rbd_peaks(scenario):
    require("mujoco")
    plant = example("mujoco_plant")
    r = plant.compare_plants(plant.SCENARIOS[scenario])
    assert r["tau_mujoco"].shape == r["tau_rbd"].shape
    assert abs(r["peak_mujoco"] - r["peak_rbd"]) <= BAND * r["peak_rbd"], r
    assert r["max_difference"] <= BAND * r["peak_rbd"], r["max_difference"]


def test_mujoco_example_writes_its_figure(tmp_path):
    require("mujoco")
    require("matplotlib")
    out = tmp_path / "mujoco.png"
    example("mujoco_plant").main(out)
    assert out.stat().st_size > 10_000


def test_paper_example_writes_its_figure(tmp_path, capsys):
    require("matplotlib")
    out = tmp_path / "paper.png"
    example("paper").main(out)
    assert out.stat().st_size > 10_000
    table = capsys.readouterr().out
    assert "stability-switching" in table and "minimum-norm" in table
