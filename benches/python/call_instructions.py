"""Instructions per Python call of rbd's and Pinocchio's one-state functions on the Panda arm,
which do not depend on what else the machine is doing (wall-clock per-call rows are in
vs_pinocchio.py). Runs N calls of one function inside `eval`, so that callgrind counts the
loop alone:

    OPENBLAS_NUM_THREADS=1 PYTHONHASHSEED=0 valgrind --tool=callgrind \\
        --toggle-collect=builtin_eval --callgrind-out-file=cg.out \\
        python benches/python/call_instructions.py rbd rnea 2000

then `totals` in cg.out / N is the instructions per loop iteration; subtract the `none` row
(the loop and the lambda call alone). LIB is `rbd` or `pin`; FUNCTION is `rnea`, `crba`,
`aba`, their `_out` forms (rbd only: into a preallocated `out=`) or `none`.
"""

import gc
import pathlib
import sys

import numpy as np

lib, name, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
URDF = str(pathlib.Path(__file__).resolve().parents[2] / "robots" / "panda_arm.urdf")
rng = np.random.default_rng(1)
q, v, a = (rng.uniform(-1, 1, 7) for _ in range(3))
o7, o77 = np.empty(7), np.empty((7, 7))
if lib == "pin":
    import pinocchio as pin

    m = pin.buildModelFromUrdf(URDF)
    d = m.createData()
    calls = {
        "rnea": lambda: pin.rnea(m, d, q, v, a),
        "crba": lambda: pin.crba(m, d, q),
        "aba": lambda: pin.aba(m, d, q, v, a),
        "none": lambda: None,
    }
else:
    import rbd

    m = rbd.Model.from_urdf(URDF)
    d = m.create_data()
    calls = {
        "rnea": lambda: rbd.rnea(m, d, q, v, a),
        "crba": lambda: rbd.crba(m, d, q),
        "aba": lambda: rbd.aba(m, d, q, v, a),
        "rnea_out": lambda: rbd.rnea(m, d, q, v, a, out=o7),
        "crba_out": lambda: rbd.crba(m, d, q, out=o77),
        "aba_out": lambda: rbd.aba(m, d, q, v, a, out=o7),
        "none": lambda: None,
    }
f = calls[name]
for _ in range(100):  # one-off initialisation (numpy's C API table, first allocations) first
    f()
gc.disable()
eval(compile("for _ in range(n):\n    f()\n", "loop", "exec"))
