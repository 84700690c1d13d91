//! Sweeps from Python: the pieces `rbd.sweep` (python/rbd/__init__.py) puts together, for one
//! process (`engine="local"`: the Rust engine on rayon) or for Ray tasks (`engine="ray"`: each
//! task runs whole chunks with the GIL released and writes their Parquet files itself). Errors
//! are `ScenarioError`s naming the spec file and the key.

use std::path::PathBuf;

use pyo3::prelude::*;
use rbd_sim::sweep::{Shard, Spec};

use crate::errors::ScenarioError;

fn spec_of(path: &PathBuf) -> PyResult<Spec> {
    Spec::from_file(path).map_err(|e| ScenarioError::new_err(e.to_string()))
}

/// The chunks of `shard_index`/`shard_count` still missing in `out`, with the runs of each,
/// after writing `manifest.json` (refusing a folder of another spec).
#[pyfunction]
#[pyo3(name = "_sweep_plan", signature = (spec, out, shard_index = 0, shard_count = 1))]
pub fn sweep_plan(
    spec: PathBuf,
    out: PathBuf,
    shard_index: u64,
    shard_count: u64,
) -> PyResult<Vec<(u64, u64)>> {
    let s = spec_of(&spec)?;
    if shard_count == 0 || shard_index >= shard_count {
        return Err(ScenarioError::new_err(format!(
            "shard {shard_index}/{shard_count}: expected 0 ≤ index < count"
        )));
    }
    rbd_sim::sweep::manifest::prepare(&s, &out)
        .map_err(|e| ScenarioError::new_err(e.to_string()))?;
    let shard = Shard {
        index: shard_index,
        count: shard_count,
    };
    Ok(rbd_sim::sweep::run::missing_chunks(&s, &out, shard)
        .into_iter()
        .map(|k| (k, s.chunk_units(k).count() as u64 * s.method_count()))
        .collect())
}

/// Runs chunks `chunks` of the spec and writes their files into `out`, with the GIL
/// released; returns the number of runs.
#[pyfunction]
#[pyo3(name = "_sweep_chunks")]
pub fn sweep_chunks(
    py: Python<'_>,
    spec: PathBuf,
    out: PathBuf,
    chunks: Vec<u64>,
) -> PyResult<u64> {
    let s = spec_of(&spec)?;
    py.detach(|| {
        chunks
            .iter()
            .map(|&k| rbd_sim::sweep::run_chunk(&s, &out, k))
            .sum::<Result<u64, rbd_sim::sweep::SweepError>>()
    })
    .map_err(|e| ScenarioError::new_err(e.to_string()))
}

/// Runs the whole spec (or one shard) on this machine's rayon pool, GIL released.
#[pyfunction]
#[pyo3(name = "_sweep_local", signature = (spec, out, threads = None))]
pub fn sweep_local(
    py: Python<'_>,
    spec: PathBuf,
    out: PathBuf,
    threads: Option<usize>,
) -> PyResult<u64> {
    let s = spec_of(&spec)?;
    py.detach(|| rbd_sim::sweep::sweep(&s, &out, Shard::ALL, threads, false))
        .map(|p| p.runs)
        .map_err(|e| ScenarioError::new_err(e.to_string()))
}

/// Reads every chunk in `out`, writes `summary.json` and the figures; returns the summary as
/// JSON text.
#[pyfunction]
#[pyo3(name = "_sweep_finish")]
pub fn sweep_finish(py: Python<'_>, spec: PathBuf, out: PathBuf) -> PyResult<String> {
    let s = spec_of(&spec)?;
    let summary = py
        .detach(|| rbd_sim::sweep::finish(&s, &out))
        .map_err(|e| ScenarioError::new_err(e.to_string()))?;
    serde_json::to_string(&summary).map_err(|e| ScenarioError::new_err(e.to_string()))
}
