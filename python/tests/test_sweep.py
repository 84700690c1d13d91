"""rbd.sweep: the local and the Ray engines write the rows the CLI writes (a local Ray cluster
on 127.0.0.1 with two workers), pandas reads them, and a bad spec is a ScenarioError."""

import json
import subprocess

import pytest

import rbd

from conftest import SCENARIOS, rbd_sim_binary

SPEC = {
    "scenario": str(SCENARIOS / "paper.json"),
    "methods": ["minimum-norm", "hollerbach-suh", "stability-switching"],
    "samples": 80,
    "seed": 11,
    "q0": {"around_deg": [180, -90, 0], "spread_deg": 25},
    "path": {"length": [0.2, 2.0]},
}


def rbd_sim():
    return str(rbd_sim_binary())


def rows(out):
    pd = pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    table = pd.read_parquet(out / "rows")
    # wall_time is the one column that depends on the machine
    return table.drop(columns=["wall_time"]).sort_values("run_id").reset_index(drop=True)


@pytest.fixture(scope="module")
def cli_rows(tmp_path_factory):
    # (a missing binary skips outside CI and fails where RBD_SIM or CI is set)
    binary = rbd_sim()
    folder = tmp_path_factory.mktemp("cli")
    spec = folder / "spec.json"
    spec.write_text(json.dumps(SPEC))
    subprocess.run([binary, "sweep", "--spec", str(spec), "--out", str(folder / "out")],
                   check=True, capture_output=True)
    return spec, rows(folder / "out"), json.loads((folder / "out" / "summary.json").read_text())


def test_local_engine_writes_the_cli_rows(cli_rows, tmp_path):
    spec, expected, summary = cli_rows
    got = rbd.sweep(spec, tmp_path / "out", engine="local", threads=2)
    assert got == summary
    table = rows(tmp_path / "out")
    assert len(table) == 80 * 3
    assert set(table["status"]) >= {"completed", "unreachable"}
    assert table.equals(expected)


def test_ray_engine_writes_the_cli_rows(cli_rows, tmp_path):
    ray = pytest.importorskip("ray")
    spec, expected, summary = cli_rows
    ray.init(address="local", num_cpus=2, include_dashboard=False,
             _node_ip_address="127.0.0.1", configure_logging=False)
    try:
        got = rbd.sweep(spec, tmp_path / "out", engine="ray")
    finally:
        ray.shutdown()
    assert got == summary
    assert rows(tmp_path / "out").equals(expected)
    # 240 runs in chunks of 100 or more: more than one task ran, each wrote its own files
    assert len(list((tmp_path / "out" / "rows").glob("chunk-*.parquet"))) == summary["chunks"]


def test_a_bad_spec_names_its_key(tmp_path):
    spec = tmp_path / "bad.json"
    spec.write_text(json.dumps({**SPEC, "samples": 0}))
    with pytest.raises(rbd.ScenarioError, match="samples"):
        rbd.sweep(spec, tmp_path / "out")
    with pytest.raises(ValueError, match="engine"):
        rbd.sweep(SCENARIOS / "paper.json", tmp_path / "out", engine="dask")
