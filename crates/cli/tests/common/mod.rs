//! Helpers shared by the tests that run the `rbd-sim` binary.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The repository root (the binary runs there, so relative paths are the README's).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `rbd-sim` with `args` from the repository root.
pub fn rbd_sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rbd-sim"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("rbd-sim runs")
}

/// A fresh, empty folder under the system's temporary folder, unique to this test process.
pub fn out_dir(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rbd-sim-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir.display().to_string()
}

/// stdout as JSON, after checking the exit status.
pub fn stdout_json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "exit {:?}, stderr: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// stdout as text, after checking the exit status.
pub fn stdout_text(out: &Output) -> String {
    assert!(
        out.status.success(),
        "exit {:?}, stderr: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// The summary whose method (without parameters) is `name`.
pub fn by_method<'a>(summaries: &'a Value, name: &str) -> &'a Value {
    summaries
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["method"].as_str().unwrap().split(':').next() == Some(name))
        .unwrap_or_else(|| panic!("no summary for {name}"))
}

/// `v[key]` as a number.
pub fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {v}"))
}

/// Writes `dir/<file>.json`: the shipped scenario `base` (e.g. `paper.json`) with its robot
/// path made absolute and each `(from, to)` replacement applied (each must match). Returns
/// the path.
pub fn scenario(dir: &str, file: &str, base: &str, patches: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(root().join("scenarios").join(base)).unwrap();
    text = text.replace(
        "\"../robots/",
        &format!("\"{}/", root().join("robots").display()),
    );
    for (from, to) in patches {
        assert!(text.contains(from), "`{from}` not in {base}");
        text = text.replace(from, to);
    }
    let path = Path::new(dir).join(format!("{file}.json"));
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// Asserts that `args` exit non-zero with exactly `expected` as the one line on stderr.
pub fn fails_with(args: &[&str], expected: &str) {
    let out = rbd_sim(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "{args:?} should fail; stderr: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    assert_eq!(stderr.trim_end(), expected, "{args:?}");
    assert!(
        out.stdout.is_empty(),
        "{args:?} printed a result on failure"
    );
}
