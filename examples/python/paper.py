"""The paper's comparison (Chung, Chung & Youm) from Python: every method of
scenarios/paper.json on the planar three-rod arm, run in parallel by rbd.compare, with the
largest joint torque of each over time plotted with matplotlib (out/python/paper.png) when
it is installed.

    pip install ./python                 # and `pip install matplotlib` for the figure
    python examples/python/paper.py
"""

import pathlib
import sys

import numpy as np

import rbd

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main(out=ROOT / "out" / "python" / "paper.png"):
    runs = rbd.compare(ROOT / "scenarios" / "paper.json")
    print(f"{'method':42} {'status':>10} {'peak |τ| N·m':>13} {'at s':>6} {'max err m':>10}")
    for label, run in runs.items():
        s = run.summary
        print(f"{label:42} {s['status']:>10} {s['peak_torque']:13.4e} {s['peak_torque_time']:6.3f} {s['max_position_error']:10.3e}")
    try:
        import matplotlib
    except ImportError:
        print("no figure: pip install matplotlib for out/python/paper.png")
        return
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 5), constrained_layout=True)
    for label, run in runs.items():
        c = run.columns
        taus = np.stack([c[name] for name in c if name.startswith("tau_")], axis=1)
        ax.semilogy(c["t"], np.max(np.abs(taus), axis=1), label=label, lw=2.0 if label == "stability-switching" else 1.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("max |τᵢ| [N·m]")
    ax.set_title("paper.json: planar three-rod arm, largest joint torque per method")
    ax.legend(fontsize=8)
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"figure: {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])
