"""The paper's stability-switching controller driving a MuJoCo plant, against rbd's own RK4
plant, on the planar three-rod arm (scenarios/paper.json) and the 7-DOF KUKA iiwa
(scenarios/iiwa-position.json). Writes out/python/mujoco.png.

    pip install ./python mujoco matplotlib
    python examples/python/mujoco_plant.py

MuJoCo loads the scenario's URDF (visual and collision geometry dropped). Its model is made
to be the same plant as rbd's: constraints (joint limits, contacts) and passive forces
(joint damping, friction loss, armature) off, the same gravity, RK4 at the scenario's step,
and the controller's torque applied as `qfrc_applied` and held over each step (as rbd-sim
holds it). MuJoCo refuses a body whose principal moment of inertia is zero, as the planar
rods' is about their own axis: the compiler's `boundinertia` raises it to 1e-9 kg·m², a
moment that planar motion (about z) never excites.
"""

import pathlib
import sys
import xml.etree.ElementTree as ET

import numpy as np

import rbd

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = {
    "planar3 (paper)": ROOT / "scenarios" / "paper.json",
    "KUKA iiwa, 3D position": ROOT / "scenarios" / "iiwa-position.json",
}
METHOD = "stability-switching"
BOUND_INERTIA = 1e-9  # kg·m², the least principal moment MuJoCo is allowed to see


def mujoco_model(urdf_path, model, step):
    """A MuJoCo model of the URDF that is the same plant as rbd's `model`."""
    import mujoco

    root = ET.parse(urdf_path).getroot()
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", {"boundinertia": repr(BOUND_INERTIA), "fusestatic": "false"})
    mj = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    names = [mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(mj.njnt)]
    if names != model.joint_names:
        raise ValueError(f"{urdf_path}: MuJoCo's joints {names} are not rbd's {model.joint_names}")
    mj.opt.timestep = step
    mj.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    off = mujoco.mjtDisableBit
    mj.opt.disableflags |= off.mjDSBL_CONSTRAINT | off.mjDSBL_SPRING | off.mjDSBL_DAMPER
    mj.opt.gravity[:] = model.gravity
    mj.dof_damping[:] = 0.0
    mj.dof_frictionloss[:] = 0.0
    mj.dof_armature[:] = 0.0
    return mj


def run_mujoco(scenario, method=METHOD):
    """The controller in MuJoCo's step loop: time (s) and torques (steps, nv), N·m."""
    import mujoco

    controller = rbd.Controller.from_scenario(scenario, method)
    urdf_path = scenario_urdf(scenario)
    mj = mujoco_model(urdf_path, controller.model, controller.step)
    data = mujoco.MjData(mj)
    data.qpos[:] = controller.q0
    data.qvel[:] = controller.v0
    dt = controller.step
    steps = round(controller.duration / dt)
    times, torques = [], []
    for k in range(steps + 1):
        t = k * dt
        tau = controller.torque(t, data.qpos, data.qvel)
        times.append(t)
        torques.append(tau)
        if k == steps:
            break
        data.qfrc_applied[:] = tau  # held over the step, as rbd-sim holds it
        mujoco.mj_step(mj, data)
    return np.array(times), np.array(torques)


def scenario_urdf(scenario):
    import json

    spec = json.loads(pathlib.Path(scenario).read_text())
    return (pathlib.Path(scenario).parent / spec["urdf"]).resolve()


def run_rbd(scenario, method=METHOD):
    """rbd's own plant (rbd.simulate): time (s) and torques (steps, nv), N·m."""
    run = rbd.simulate(scenario, method)
    model = rbd.Controller.from_scenario(scenario, method).model
    tau = np.stack([run.columns[f"tau_{j}"] for j in model.joint_names], axis=1)
    return run.columns["t"], tau


def compare_plants(scenario, method=METHOD):
    """Peak |τ| in both plants and the largest difference of the torque histories, N·m."""
    t_mj, tau_mj = run_mujoco(scenario, method)
    t_rbd, tau_rbd = run_rbd(scenario, method)
    assert np.allclose(t_mj, t_rbd, rtol=0.0, atol=1e-12)  # the CSV prints t rounded
    return {
        "peak_mujoco": float(np.max(np.abs(tau_mj))),
        "peak_rbd": float(np.max(np.abs(tau_rbd))),
        "max_difference": float(np.max(np.abs(tau_mj - tau_rbd))),
        "t": t_rbd,
        "tau_mujoco": tau_mj,
        "tau_rbd": tau_rbd,
    }


def main(out=ROOT / "out" / "python" / "mujoco.png"):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(SCENARIOS), 1, figsize=(8, 3.2 * len(SCENARIOS)), constrained_layout=True)
    for ax, (title, scenario) in zip(axes, SCENARIOS.items()):
        r = compare_plants(scenario)
        ax.plot(r["t"], np.max(np.abs(r["tau_rbd"]), axis=1), label="rbd RK4 plant", lw=2.5, alpha=0.6)
        ax.plot(r["t"], np.max(np.abs(r["tau_mujoco"]), axis=1), "--", label="MuJoCo plant (RK4)", lw=1.2)
        ax.set_title(f"{title}: {METHOD}")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("max |τᵢ| [N·m]")
        ax.legend()
        print(
            f"{title}: peak |τ| MuJoCo {r['peak_mujoco']:.6g} N·m, rbd {r['peak_rbd']:.6g} N·m "
            f"(relative difference {abs(r['peak_mujoco'] - r['peak_rbd']) / r['peak_rbd']:.2e}); "
            f"largest torque difference over the run {r['max_difference']:.3g} N·m"
        )
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"figure: {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])
