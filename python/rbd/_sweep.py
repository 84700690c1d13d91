"""rbd.sweep: the sweep engine of ``rbd-sim sweep`` from Python, on this machine or on Ray.

Both engines write the same files as the CLI (Parquet rows in ``out/rows``, ``summary.json``,
``manifest.json``, figures) and the same rows: a chunk's rows depend only on the spec and the
chunk's number. With ``engine="ray"`` every task runs whole chunks (at least 100 runs each) in
Rust with the GIL released and writes their files itself, so ``out`` must be storage that every
Ray worker sees (one machine, or a shared file system on a cluster).
"""

from __future__ import annotations

import importlib
import json
import os
from typing import Any

# The native module's sweep entry points are private (the package's stub, __init__.pyi,
# describes its public names only, and the native module has no stub of its own), so type
# checkers see the module as Any.
_rbd: Any = importlib.import_module("rbd._rbd")

#: Fewest runs a Ray task is given: below it the task's start costs more than its runs.
RAY_TASK_RUNS = 100


def _tasks(plan: list[tuple[int, int]], runs_per_task: int) -> list[list[int]]:
    """Groups the missing chunks, in order, into tasks of at least ``runs_per_task`` runs."""
    tasks: list[list[int]] = []
    current: list[int] = []
    runs = 0
    for chunk, chunk_runs in plan:
        current.append(chunk)
        runs += chunk_runs
        if runs >= runs_per_task:
            tasks.append(current)
            current, runs = [], 0
    if current:
        tasks.append(current)
    return tasks


def sweep(spec: str | os.PathLike[str], out: str | os.PathLike[str], engine: str = "local",
          threads: int | None = None) -> dict[str, Any]:
    """Runs the sweep ``spec`` (a JSON file, docs/sweeps.md) into the folder ``out`` and returns
    ``summary.json`` as a dict. Chunks already written in ``out`` are skipped.

    ``engine="local"``: every core of this machine (or ``threads``). ``engine="ray"``: Ray tasks
    on the cluster ``ray.init()`` connected to (started here if it was not), each running at
    least 100 runs.
    """
    spec = os.path.abspath(spec)
    out = os.path.abspath(out)
    if engine == "local":
        _rbd._sweep_local(spec, out, threads)
    elif engine == "ray":
        import ray

        if not ray.is_initialized():
            ray.init()
        plan = _rbd._sweep_plan(spec, out)
        run = ray.remote(_run_chunks)
        ray.get([run.remote(spec, out, chunks) for chunks in _tasks(plan, RAY_TASK_RUNS)])
    else:
        raise ValueError(f"engine: expected 'local' or 'ray', found {engine!r}")
    return json.loads(_rbd._sweep_finish(spec, out))


def _run_chunks(spec: str, out: str, chunks: list[int]) -> int:
    """A Ray task: runs ``chunks`` and writes their files (the GIL is released meanwhile)."""
    native: Any = importlib.import_module("rbd._rbd")
    return native._sweep_chunks(spec, out, chunks)
