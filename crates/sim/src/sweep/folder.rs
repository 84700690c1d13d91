//! The layout of a sweep folder: the chunk files under `rows/`, one Parquet file per chunk.
//! `manifest.json` and `summary.json` sit beside `rows/` (see [`super::manifest`],
//! [`super::finish()`]).

use std::path::{Path, PathBuf};

/// Folder of the chunk files.
pub fn rows_folder(out: &Path) -> PathBuf {
    out.join("rows")
}

/// The file of chunk `k`.
pub fn chunk_path(out: &Path, k: u64) -> PathBuf {
    rows_folder(out).join(format!("chunk-{k:06}.parquet"))
}
