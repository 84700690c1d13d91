"""Batch rollouts, rbd against MuJoCo, side by side in one run: B copies of the same robot
integrated T steps of dt by RK4 under random torques held over each step, one thread each,
contacts, springs, damping, friction loss and armature off in MuJoCo.

    python benches/python/rollout_vs_mujoco.py [--robot panda_arm] [--batch 1024] [--steps 100]
        [--dt 0.001] [--rounds 5] [--cpu 1]

rbd: `rbd.rollout(model, q0, v0, tau, dt, threads=1)` (RK4, ABA in SIMD lanes);
MuJoCo: `mujoco.rollout.rollout` with the torques as `qfrc_applied` (control_spec
mjSTATE_QFRC_APPLIED), `mjINT_RK4`, one `MjData` (one thread). Each round times both, in turn;
the medians of the rounds are printed as steps per second per thread, with the machine's load,
the versions and how far the final states of the two engines are apart (the same plant: the
MuJoCo model is read from the same URDF).
"""

import argparse
import os
import pathlib
import statistics
import sys
import time

import numpy as np

import rbd

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "python"))
from mujoco_plant import mujoco_model as plant_model  # noqa: E402 (the example's plant)


def mujoco_model(urdf_path, model, dt):
    """The URDF in MuJoCo as the same plant as rbd's `model` (examples/python/mujoco_plant.py's),
    contacts off too (the dropped collision geometry leaves none; this says so)."""
    import mujoco

    mj = plant_model(urdf_path, model, dt)
    mj.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return mj


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="panda_arm")
    parser.add_argument("--batch", type=int, default=1024)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--dt", type=float, default=1e-3)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--cpu", type=int, default=None, help="pin the process to this core")
    args = parser.parse_args()
    if args.cpu is not None:
        os.sched_setaffinity(0, {args.cpu})

    import mujoco
    from mujoco import rollout as mj_rollout

    urdf = ROOT / "robots" / f"{args.robot}.urdf"
    model = rbd.Model.from_urdf(urdf)
    mj = mujoco_model(urdf, model, args.dt)
    b, t, nq, nv = args.batch, args.steps, model.nq, model.nv
    rng = np.random.default_rng(2026)
    q0 = rng.uniform(-1.0, 1.0, (b, nq))
    v0 = rng.uniform(-1.0, 1.0, (b, nv))
    tau = rng.uniform(-2.0, 2.0, (b, t, nv))

    data = mujoco.MjData(mj)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    initial = np.empty((b, mujoco.mj_stateSize(mj, spec)))
    for k in range(b):
        mujoco.mj_resetData(mj, data)
        data.qpos[:] = q0[k]
        data.qvel[:] = v0[k]
        mujoco.mj_getState(mj, data, initial[k], spec)
    control_spec = mujoco.mjtState.mjSTATE_QFRC_APPLIED.value
    out_state = np.empty((b, t, initial.shape[1]))

    def run_mujoco():
        mj_rollout.rollout(mj, data, initial, tau, control_spec=control_spec, state=out_state)

    def run_rbd():
        return rbd.rollout(model, q0, v0, tau, args.dt, threads=1)

    run_mujoco()
    q, v = run_rbd()
    times = {"rbd": [], "mujoco": []}
    for _ in range(args.rounds):
        for name, call in (("rbd", run_rbd), ("mujoco", run_mujoco)):
            start = time.perf_counter()
            call()
            times[name].append(time.perf_counter() - start)

    # the same plant: the final positions of both engines (MuJoCo's state: time, then qpos)
    mj_q = out_state[:, -1, 1 : 1 + nq]
    gap = np.max(np.abs(mj_q - q[:, -1]))
    load = os.getloadavg()
    print(f"robot {args.robot}, B = {b}, T = {t}, dt = {args.dt} s, {args.rounds} rounds, one thread each")
    print(f"rbd {rbd.__version__} (lanes: default level), MuJoCo {mujoco.__version__}, numpy {np.__version__}")
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores"
          + (f", pinned to core {args.cpu}" if args.cpu is not None else ""))
    rates = {}
    for name, samples in times.items():
        median = statistics.median(samples)
        rates[name] = b * t / median
        print(f"{name:7s} median {median * 1e3:9.2f} ms per rollout batch, {rates[name] / 1e6:7.3f} M steps/s"
              f" ({median / (b * t) * 1e9:7.1f} ns per step), rounds {[round(s * 1e3, 2) for s in samples]}")
    print(f"rbd / MuJoCo steps per second: {rates['rbd'] / rates['mujoco']:.2f}×")
    print(f"largest |q_rbd − q_mujoco| after {t} steps: {gap:.2e} rad")


if __name__ == "__main__":
    main()
