"""The controller from Python, in a Python step loop, reproduces `rbd-sim run` on the paper's
scenario: same torques, states and diagnostics at every step."""

import json
import subprocess

import numpy as np
import pytest

import rbd
from conftest import ROBOTS, SCENARIOS, rbd_sim_binary

PAPER = SCENARIOS / "paper.json"


def rk4_step(model, data, q, v, tau, dt):
    """One RK4 step of ABA with τ held, in the order of rbd_sim::Rk4 (stages at t, t + dt/2,
    t + dt/2, t + dt; weights 1/6, 1/3, 1/3, 1/6)."""
    k_q, k_v = [], []
    for stage, h in enumerate((0.0, 0.5 * dt, 0.5 * dt, dt)):
        if stage == 0:
            qs, vs = q, v
        else:
            qs, vs = q + h * k_q[-1], v + h * k_v[-1]
        k_q.append(vs)
        k_v.append(rbd.aba(model, data, qs, vs, tau))
    w = dt / 6.0
    q = q + w * (k_q[0] + 2.0 * (k_q[1] + k_q[2]) + k_q[3])
    v = v + w * (k_v[0] + 2.0 * (k_v[1] + k_v[2]) + k_v[3])
    return q, v


def python_loop(controller):
    model = controller.model
    data = model.create_data()
    dt = controller.step
    steps = round(controller.duration / dt)
    q, v = controller.q0, controller.v0
    rows = {"tau": [], "q": [], "v": [], "stability_index": [], "homogeneous_applied": [], "minors": [], "rank": []}
    for k in range(steps + 1):
        t = k * dt
        tau = controller.torque(t, q, v)
        d = controller.diagnostics()
        rows["tau"].append(tau)
        rows["q"].append(q)
        rows["v"].append(v)
        for key in ("stability_index", "homogeneous_applied", "minors", "rank"):
            rows[key].append(d[key])
        if k == steps:
            break
        q, v = rk4_step(model, data, q, v, tau, dt)
    return {key: np.array(value) for key, value in rows.items()}


def joint_columns(columns, prefix, model):
    return np.stack([columns[f"{prefix}_{j}"] for j in model.joint_names], axis=1)


@pytest.mark.parametrize(
    "method", ["stability-switching", "minimum-norm", "damped-null-space", "stability-qp", "tsid-qp"]
)
def test_python_loop_reproduces_the_simulator(method):
    controller = rbd.Controller.from_scenario(PAPER, method)
    assert controller.method.split(":")[0] == method
    ours = python_loop(controller)
    run = rbd.simulate(PAPER, method)
    assert run.summary["status"] == "completed"
    cols, model = run.columns, controller.model
    assert len(cols["t"]) == len(ours["tau"]) == 1401
    # same arithmetic in the same order: equal to the last bit
    assert np.array_equal(ours["tau"], joint_columns(cols, "tau", model))
    assert np.array_equal(ours["q"], joint_columns(cols, "q", model))
    assert np.array_equal(ours["v"], joint_columns(cols, "v", model))
    assert np.array_equal(ours["stability_index"], cols["stability_index"])
    assert np.array_equal(ours["homogeneous_applied"], cols["homogeneous_applied"])
    assert np.array_equal(ours["rank"], cols["rank"])
    minors = np.stack([cols[f"minor_{n}"] for n in controller.minor_names], axis=1)
    assert np.array_equal(ours["minors"], minors)
    assert np.max(np.abs(ours["tau"])) == run.summary["peak_torque"]


def test_controller_from_arguments_equals_from_scenario(planar3):
    spec = json.loads(PAPER.read_text())
    mine = rbd.Controller(
        planar3,
        spec["tip_frame"],
        spec["task"],
        "stability-switching",
        spec["gains"]["kp"],
        spec["gains"]["kv"],
        spec["trajectory"],
        q0=np.radians(spec["q0_deg"]),
    )
    theirs = rbd.Controller.from_scenario(PAPER, "stability-switching")
    q, v = theirs.q0, np.array([0.1, -0.2, 0.3])
    for t in (0.0, 0.5, 1.7, 2.6):
        assert np.array_equal(mine.torque(t, q, v), theirs.torque(t, q, v))
    x, xd, xdd = mine.desired(0.7)
    assert x.shape == xd.shape == xdd.shape == (2,)
    assert np.array_equal(xdd, [2.0, -1.0])


def test_diagnostics_describe_the_last_call(planar3):
    controller = rbd.Controller.from_scenario(PAPER)
    controller.torque(0.0, controller.q0, controller.v0)
    d = controller.diagnostics()
    assert set(d) == {
        "stability_index", "homogeneous_applied", "acceleration_norm", "rank", "inner_rank",
        "minors", "manipulability", "error", "acceleration",
    }
    # the paper's minors at θ₀ (Eqs. 24–26): δ₁ = −2, δ₂ = 0, δ₃ = 1
    assert np.allclose(d["minors"], [-2.0, 0.0, 1.0], atol=1e-12)
    assert controller.minor_names == ["1-2", "2-3", "3-1"]
    assert d["rank"] == 2
    assert abs(d["manipulability"] - np.sqrt(5.0)) < 1e-12
    assert np.linalg.norm(d["acceleration"]) == pytest.approx(d["acceleration_norm"], rel=1e-14)


def cli():
    """The rbd-sim binary CI built (conftest.rbd_sim_binary: fails in CI when missing)."""
    return rbd_sim_binary()


@pytest.mark.parametrize("method", ["stability-switching", "norm-switching:alpha=20", "stability-qp"])
def test_simulate_equals_the_cli(tmp_path, method):
    binary = cli()
    out = subprocess.run(
        [str(binary), "run", "--scenario", str(PAPER), "--method", method, "--out", str(tmp_path), "--json"],
        check=True, capture_output=True, text=True,
    )
    summary = json.loads(out.stdout)
    run = rbd.simulate(PAPER, method)
    assert run.summary == summary
    csv_files = list((tmp_path / "paper").glob("*.csv"))
    assert len(csv_files) == 1
    header, *lines = csv_files[0].read_text().splitlines()
    assert list(run.columns) == header.split(",")
    table = np.array([[float(x) for x in line.split(",")] for line in lines])
    for k, name in enumerate(run.columns):
        assert np.array_equal(run.columns[name].astype(float), table[:, k]), name


def test_controller_takes_an_orientation_path():
    """The `orientation` argument is the scenario key: the controller built from arguments is
    the one of scenarios/iiwa-pose-slerp.json, and its path changes the torque."""
    path = SCENARIOS / "iiwa-pose-slerp.json"
    spec = json.loads(path.read_text())
    model = rbd.Model.from_urdf(str(ROBOTS / "iiwa.urdf"))
    args = (model, spec["tip_frame"], spec["task"], "minimum-norm",
            spec["gains"]["kp"], spec["gains"]["kv"], spec["trajectory"])
    q0 = np.radians(spec["q0_deg"])
    mine = rbd.Controller(*args, q0=q0, orientation=spec["orientation"])
    held = rbd.Controller(*args, q0=q0)
    theirs = rbd.Controller.from_scenario(path, "minimum-norm")
    assert theirs.duration == 2.0
    v = np.full(7, 0.1)
    for t in (0.0, 0.5, 1.0, 1.5, 2.5):
        assert np.array_equal(mine.torque(t, q0, v), theirs.torque(t, q0, v))
    # the path moves at 0.5 s: the orientation rows' error and torque differ from holding
    assert not np.allclose(mine.torque(0.5, q0, v), held.torque(0.5, q0, v), atol=1e-3)
    with pytest.raises(ValueError, match="orientation.duration"):
        rbd.Controller(*args, q0=q0, orientation={"goal_rpy_deg": [0, 180, 0]})


def test_joint_controller_reaches_its_goals():
    """rbd.JointController in a Python RK4 loop on the iiwa: through two goals, at rest on the
    last; a goal outside a joint's limits is refused naming the joint."""
    model = rbd.Model.from_urdf(str(ROBOTS / "iiwa.urdf"))
    data = model.create_data()
    q0 = np.radians([0, 30, 0, -60, 0, 60, 0])
    goals = [np.radians([40, 50, -20, -90, 30, 30, 60]).tolist(),
             np.radians([-30, 20, 10, -40, -20, 80, -45]).tolist()]
    ctrl = rbd.JointController(model, q0.tolist(), goals, [1.2, 0.8], kp=256.0, kv=32.0)
    assert ctrl.duration == 2.0
    qd, vd, ad = ctrl.desired(1.2)
    assert np.allclose(qd, goals[0], atol=1e-12) and np.allclose(vd, 0.0, atol=1e-12)
    q, v, dt = q0.copy(), np.zeros(7), 0.002
    worst = 0.0
    for k in range(1251):
        tau = ctrl.torque(k * dt, q, v)
        worst = max(worst, np.max(np.abs(ctrl.error)))
        q, v = rk4_step(model, data, q, v, tau, dt)
    assert worst < 1e-3
    assert np.max(np.abs(q - goals[1])) < 1e-5 and np.max(np.abs(v)) < 1e-4
    far = [goals[0][:3] + [np.radians(130)] + goals[0][4:]]
    with pytest.raises(ValueError, match="lbr_iiwa_joint_4"):
        rbd.JointController(model, q0.tolist(), far, [1.0], kp=1.0, kv=1.0)
    with pytest.raises(ValueError, match="expected 7 values"):
        rbd.JointController(model, q0.tolist(), [[0.0] * 6], [1.0], kp=1.0, kv=1.0)


def test_secondary_objectives_from_the_scenario_stay_in_the_null_space():
    # Controller.from_scenario takes the scenario's `secondary` key: the torque changes by
    # M (I − J⁺J) φ, which the task does not see (J M⁻¹ Δτ = 0)
    spec = json.loads((SCENARIOS / "iiwa-limits.json").read_text())
    spec["urdf"] = str(ROBOTS / "iiwa.urdf")
    spec["secondary"] = {"joint_limits": 400, "posture": {"gain": 16, "rest": "mid-range"}, "manipulability": 50}
    with_objectives = rbd.Controller.from_scenario(spec, "minimum-norm")
    del spec["secondary"]
    plain = rbd.Controller.from_scenario(spec, "minimum-norm")
    model = plain.model
    data = model.create_data()
    q = np.radians([10.0, 100.0, -20.0, -110.0, 15.0, 60.0, 5.0])
    v = np.array([0.3, -0.2, 0.4, 0.1, -0.5, 0.2, 0.3])
    delta = with_objectives.torque(0.1, q, v) - plain.torque(0.1, q, v)
    assert np.max(np.abs(delta)) > 1.0
    m = rbd.crba(model, data, q)
    j = rbd.frame_jacobian(model, data, q, "lbr_iiwa_link_7")[:3]
    task_change = j @ np.linalg.solve(m, delta)
    assert np.max(np.abs(task_change)) < 1e-9 * np.max(np.abs(np.linalg.solve(m, delta)))
