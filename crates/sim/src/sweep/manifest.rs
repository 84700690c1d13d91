//! `manifest.json`: what produced a sweep folder (the spec, its hash, the base scenario, the
//! rbd version and the git commit of the spec's checkout when there is one). Written once, by
//! the first run into the folder; a later run with another spec is refused, so that the rows of
//! two specs never mix.

use std::path::Path;

use serde_json::{Value, json};

use crate::sweep::error::SweepError;
use crate::sweep::folder::rows_folder;
use crate::sweep::spec::Spec;

/// The manifest of `spec`.
pub fn manifest(spec: &Spec) -> Value {
    let folder = spec.scenario_file.parent().unwrap_or(Path::new("."));
    json!({
        "name": spec.name,
        "description": spec.description,
        "spec_hash": format!("{:016x}", spec.hash),
        "spec": spec.json,
        "scenario_file": spec.scenario_file.display().to_string(),
        "scenario": spec.base,
        "methods": spec.methods,
        "samples": spec.samples,
        "grid_points": spec.grid_points(),
        "runs": spec.runs(),
        "chunks": spec.chunks(),
        "units_per_chunk": spec.units_per_chunk(),
        "rbd_version": env!("CARGO_PKG_VERSION"),
        "git_commit": git_commit(folder),
    })
}

/// The commit checked out where the spec lives, if git knows one.
fn git_commit(folder: &Path) -> Option<String> {
    let out = std::process::Command::new("git")
        .arg("-C")
        .arg(folder)
        .args(["rev-parse", "HEAD"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    (out.status.success() && !text.trim().is_empty()).then(|| text.trim().to_owned())
}

/// Writes `text` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), SweepError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, text).map_err(|source| SweepError::Io {
        file: tmp.clone(),
        source,
    })?;
    std::fs::rename(&tmp, path).map_err(|source| SweepError::Io {
        file: path.to_owned(),
        source,
    })
}

/// Makes `out` ready for the rows of `spec`: creates it and `rows/`, writes the manifest if
/// there is none, refuses a folder that holds another spec's sweep.
pub fn prepare(spec: &Spec, out: &Path) -> Result<(), SweepError> {
    std::fs::create_dir_all(rows_folder(out)).map_err(|source| SweepError::CreateFolder {
        folder: out.to_owned(),
        source,
    })?;
    let path = out.join("manifest.json");
    let hash = format!("{:016x}", spec.hash);
    if path.exists() {
        let text = std::fs::read_to_string(&path).map_err(|source| SweepError::Io {
            file: path.clone(),
            source,
        })?;
        let old: Value = serde_json::from_str(&text).map_err(|source| SweepError::FileJson {
            file: path.clone(),
            source,
        })?;
        return match old.get("spec_hash").and_then(Value::as_str) {
            Some(h) if h == hash => Ok(()),
            other => Err(SweepError::OtherSpec {
                folder: out.to_owned(),
                found: other.unwrap_or("unknown").to_owned(),
                hash,
            }),
        };
    }
    let text = serde_json::to_string_pretty(&manifest(spec)).map_err(SweepError::Serialize)?;
    write_atomic(&path, &(text + "\n"))
}
