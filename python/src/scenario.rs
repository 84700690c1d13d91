//! Scenarios from Python: a path to a scenario file or a dict in the same format, with
//! top-level keys overridden by keyword arguments; and the pieces the controller and the
//! simulator share (the trajectory anchored at the tip, the recorded minors, row names).

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::PyDict;
use rbd_jacobian::{FullRowRankMinors, MinorOrdering, TaskRow};
use rbd_sim::Scenario;
use serde_json::Value;

use crate::errors::ScenarioError;

/// A Python object (dict, list, str, number; numpy arrays become lists) as JSON.
pub(crate) fn to_json(value: &Bound<'_, PyAny>) -> PyResult<Value> {
    let py = value.py();
    let json = py.import("json")?;
    let kwargs = PyDict::new(py);
    // numpy arrays and scalars serialise through .tolist()
    kwargs.set_item("default", py.eval(c"lambda o: o.tolist()", None, None)?)?;
    let text: String = json
        .call_method("dumps", (value,), Some(&kwargs))?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| ScenarioError::new_err(format!("not JSON: {e}")))
}

/// A JSON value as the Python object `json.loads` makes of it (null → None, numbers that are
/// integers → int, other numbers → float, arrays → list, objects → dict in key order).
pub(crate) fn from_value<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = pyo3::types::PyList::empty(py);
            for item in items {
                list.append(from_value(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (key, item) in map {
                dict.set_item(key, from_value(py, item)?)?;
            }
            dict.into_any()
        }
    })
}

/// A task scenario from a path or a dict, with `overrides` replacing top-level keys; and the
/// label that errors use for it (the path, or `<dict>`). Joint-space goals are refused (they
/// have their own class).
pub(crate) fn load(
    scenario: &Bound<'_, PyAny>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<(Scenario, String)> {
    let (scenario, file) = load_any(scenario, overrides)?;
    // rbd.Controller and rbd.simulate drive a task; joint-space goals have their own class
    if scenario.is_joint_space() {
        return Err(ScenarioError::new_err(format!(
            "{file}: `trajectory.type` \"joint\": joint-space goals are tracked by \
             rbd.JointController(model, q0, goals, durations, kp, kv), not by a task controller; \
             `rbd-sim run` / `compare` run such a scenario"
        )));
    }
    Ok((scenario, file))
}

/// [`load`] of any scenario, joint-space goals included.
pub(crate) fn load_any(
    scenario: &Bound<'_, PyAny>,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<(Scenario, String)> {
    let (mut value, folder, name, file) = if let Ok(path) = scenario.extract::<PathBuf>() {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| ScenarioError::new_err(format!("{file}: cannot read file: {e}")))?;
        let value: Value = serde_json::from_str(&text)
            .map_err(|e| ScenarioError::new_err(format!("{file}: invalid scenario: {e}")))?;
        let folder = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        (value, folder, name, file)
    } else if scenario.is_instance_of::<PyDict>() {
        let value = to_json(scenario)?;
        (
            value,
            PathBuf::from("."),
            "scenario".to_owned(),
            "<dict>".to_owned(),
        )
    } else {
        return Err(ScenarioError::new_err(
            "scenario: expected a path to a scenario file or a dict in the same format",
        ));
    };
    if let Some(overrides) = overrides {
        let Value::Object(map) = &mut value else {
            return Err(ScenarioError::new_err(format!(
                "{file}: a scenario is a JSON object"
            )));
        };
        for (key, v) in overrides.iter() {
            let key: String = key.extract()?;
            // q0 (rad) and q0_deg replace each other
            match key.as_str() {
                "q0" => map.remove("q0_deg"),
                "q0_deg" => map.remove("q0"),
                _ => None,
            };
            map.insert(key, to_json(&v)?);
        }
    }
    let text = value.to_string();
    let scenario = Scenario::from_json(&text, &folder, &name)
        .map_err(|message| ScenarioError::new_err(format!("{file}: {message}")))?;
    Ok((scenario, file))
}

/// A desired motion that threads can share.
pub(crate) type SharedTrajectory = rbd_sim::trajectory::SharedTrajectory;

/// The scenario's trajectory starting at `start_pose` (the tip's world pose at q₀; the
/// position rows from its translation) with the orientation path of `orientation`, as
/// `rbd_sim::Prepared` builds it.
pub(crate) fn trajectory(
    scenario: &Scenario,
    start_pose: &rbd_core::Pose,
) -> Result<SharedTrajectory, rbd_sim::scenario::KeyError> {
    let start = scenario
        .task
        .iter()
        .filter(|r| !r.is_angular())
        .map(|r| start_pose.translation[r.index()])
        .collect();
    let (trajectory, _) = rbd_sim::scenario::from_spec(&scenario.trajectory, start)?;
    rbd_sim::scenario::with_orientation(
        trajectory,
        scenario.orientation.as_ref(),
        &start_pose.rotation,
        &scenario.task,
    )
}

/// The minors `rbd-sim` records for an m-row task on n joints: the paper's cyclic order when
/// n = m + 1, else lexicographic.
pub(crate) fn minors(m: usize, n: usize) -> FullRowRankMinors {
    let ordering = if n == m + 1 {
        MinorOrdering::Cyclic
    } else {
        MinorOrdering::Lexicographic
    };
    FullRowRankMinors::new(m, n.max(m), ordering)
        .or_else(|_| FullRowRankMinors::new(m, n.max(m), MinorOrdering::Lexicographic))
        .or_else(|_| FullRowRankMinors::lexicographic(1, 1))
        .expect("a 1×1 minor always exists")
}

/// Minor names `1-2`, `2-3`, … (1-based joint columns), as the CSV columns name them.
pub(crate) fn minor_names(minors: &FullRowRankMinors) -> Vec<String> {
    (0..minors.len())
        .map(|k| {
            let cols = minors.columns(k).unwrap_or(&[]);
            cols.iter()
                .map(|c| (c + 1).to_string())
                .collect::<Vec<_>>()
                .join("-")
        })
        .collect()
}

/// A task row's name in scenario files and CSV columns.
pub(crate) fn row_name(row: TaskRow) -> &'static str {
    ["x", "y", "z", "rx", "ry", "rz"][row.index()]
}
