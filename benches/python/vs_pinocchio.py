"""rbd's Python package against Pinocchio's (`pin` 4.1) from the same Python process: the
per-call time of rnea, crba, aba, frame_jacobian and the RNEA / ABA derivatives on the Panda
arm (rnea, crba and aba also into a preallocated `out=`), batched RNEA on (4096, 7) states with 1 and 2 threads (pin.rneaInParallel with a
ModelPool), and batched derivatives on (4096, 7) states on one thread against a Python loop of
Pinocchio calls (Pinocchio has no batched derivatives).

    pip install ./python pin
    python benches/python/vs_pinocchio.py            # prints a Markdown table

Each figure is the best of `REPEATS` timings of a loop of calls (per call, or per state for
the batches), so that other load on the machine inflates it as little as possible.
"""

import pathlib
import time

import numpy as np
import pinocchio as pin

import rbd

ROOT = pathlib.Path(__file__).resolve().parents[2]
URDF = ROOT / "robots" / "panda_arm.urdf"
FRAME = "panda_link8"
REPEATS = 15
BATCH = 4096


def best_per_call(call, calls):
    """Best time per call (s) over REPEATS loops of `calls` calls."""
    best = float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(calls):
            call()
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def main():
    model = rbd.Model.from_urdf(URDF)
    data = model.create_data()
    pmodel = pin.buildModelFromUrdf(str(URDF))
    pdata = pmodel.createData()
    assert list(pmodel.names)[1:] == model.joint_names
    frame = model.frame_names.index(FRAME)
    pframe = pmodel.getFrameId(FRAME)
    rng = np.random.default_rng(1)
    q, v, a = (rng.uniform(-1, 1, 7) for _ in range(3))
    tau = rbd.rnea(model, data, q, v, a)

    # same values first: the comparison is of equal work
    assert np.allclose(rbd.rnea(model, data, q, v, a), pin.rnea(pmodel, pdata, q, v, a), atol=1e-12)
    assert np.allclose(rbd.aba(model, data, q, v, tau), pin.aba(pmodel, pdata, q, v, tau), atol=1e-10)
    j_pin = pin.computeFrameJacobian(pmodel, pdata, q, pframe, pin.LOCAL_WORLD_ALIGNED)
    assert np.allclose(rbd.frame_jacobian(model, data, q, frame), j_pin, atol=1e-12)

    dq_pin, dv_pin = pin.computeRNEADerivatives(pmodel, pdata, q, v, a)[:2]
    dq_rbd, dv_rbd = rbd.rnea_derivatives(model, data, q, v, a)
    assert np.allclose(dq_rbd, dq_pin, atol=1e-10) and np.allclose(dv_rbd, dv_pin, atol=1e-10)
    ddq_dq_pin = pin.computeABADerivatives(pmodel, pdata, q, v, tau)[0]
    assert np.allclose(rbd.aba_derivatives(model, data, q, v, tau)[0], ddq_dq_pin, atol=1e-8)

    rows = []
    calls = 20000
    single = [
        ("rnea", lambda: rbd.rnea(model, data, q, v, a), lambda: pin.rnea(pmodel, pdata, q, v, a)),
        ("crba", lambda: rbd.crba(model, data, q), lambda: pin.crba(pmodel, pdata, q)),
        ("aba", lambda: rbd.aba(model, data, q, v, tau), lambda: pin.aba(pmodel, pdata, q, v, tau)),
        (
            "frame_jacobian (local-world-aligned)",
            lambda: rbd.frame_jacobian(model, data, q, frame),
            lambda: pin.computeFrameJacobian(pmodel, pdata, q, pframe, pin.LOCAL_WORLD_ALIGNED),
        ),
        (
            "rnea_derivatives",
            lambda: rbd.rnea_derivatives(model, data, q, v, a),
            lambda: pin.computeRNEADerivatives(pmodel, pdata, q, v, a),
        ),
        (
            "aba_derivatives",
            lambda: rbd.aba_derivatives(model, data, q, v, tau),
            lambda: pin.computeABADerivatives(pmodel, pdata, q, v, tau),
        ),
    ]
    for name, ours, theirs in single:
        t_rbd, t_pin = best_per_call(ours, calls), best_per_call(theirs, calls)
        rows.append((f"`{name}`, one call", t_rbd, t_pin))
    # the same calls into a preallocated `out=` (which must cost no more than a new array)
    o7, o77 = np.empty(7), np.empty((7, 7))
    with_out = [
        ("rnea", lambda: rbd.rnea(model, data, q, v, a, out=o7), lambda: pin.rnea(pmodel, pdata, q, v, a)),
        ("crba", lambda: rbd.crba(model, data, q, out=o77), lambda: pin.crba(pmodel, pdata, q)),
        ("aba", lambda: rbd.aba(model, data, q, v, tau, out=o7), lambda: pin.aba(pmodel, pdata, q, v, tau)),
    ]
    for name, ours, theirs in with_out:
        t_rbd, t_pin = best_per_call(ours, calls), best_per_call(theirs, calls)
        rows.append((f"`{name}`, one call, `out=`", t_rbd, t_pin))

    Q, V, A = (rng.uniform(-1, 1, (BATCH, 7)) for _ in range(3))
    out = np.empty((BATCH, 7))
    ref = np.empty((7, BATCH), order="F")
    # Pinocchio's batches are (n, B) column-major: the transposes are the same memory
    Qt, Vt, At = Q.T, V.T, A.T
    for threads in (1, 2):
        pool = pin.ModelPool(pmodel, threads)
        pin.rneaInParallel(threads, pool, Qt, Vt, At, ref)
        rbd.rnea(model, data, Q, V, A, threads=threads, out=out)
        assert np.allclose(out, ref.T, atol=1e-12)
        t_rbd = best_per_call(lambda: rbd.rnea(model, data, Q, V, A, threads=threads, out=out), 20) / BATCH
        t_new = best_per_call(lambda: rbd.rnea(model, data, Q, V, A, threads=threads), 20) / BATCH
        t_pin = best_per_call(lambda: pin.rneaInParallel(threads, pool, Qt, Vt, At, ref), 20) / BATCH
        rows.append((f"`rnea` on ({BATCH}, 7), threads={threads}, per state (`out=`)", t_rbd, t_pin))
        rows.append((f"`rnea` on ({BATCH}, 7), threads={threads}, per state (new array)", t_new, t_pin))

    # the derivatives of a batch on one thread, against a Python loop over Pinocchio per state
    T = rbd.rnea(model, data, Q, V, A)
    for name, ours, theirs in [
        (
            "rnea_derivatives",
            lambda: rbd.rnea_derivatives(model, data, Q, V, A, threads=1),
            lambda: [pin.computeRNEADerivatives(pmodel, pdata, Q[k], V[k], A[k]) for k in range(BATCH)],
        ),
        (
            "aba_derivatives",
            lambda: rbd.aba_derivatives(model, data, Q, V, T, threads=1),
            lambda: [pin.computeABADerivatives(pmodel, pdata, Q[k], V[k], T[k]) for k in range(BATCH)],
        ),
    ]:
        t_rbd = best_per_call(ours, 3) / BATCH
        t_pin = best_per_call(theirs, 3) / BATCH
        rows.append((f"`{name}` on ({BATCH}, 7), threads=1, per state (pin: a Python loop)", t_rbd, t_pin))

    print(f"Panda arm (7 DOF), rbd {rbd.__version__} vs pin {pin.__version__}, best of {REPEATS}\n")
    print("| call | rbd µs | pin µs | rbd / pin |")
    print("|---|---:|---:|---:|")
    for name, t_rbd, t_pin in rows:
        print(f"| {name} | {t_rbd * 1e6:.3f} | {t_pin * 1e6:.3f} | {t_rbd / t_pin:.2f} |")


if __name__ == "__main__":
    main()
