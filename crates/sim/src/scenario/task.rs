//! The task a scenario controls: its rows (`task`, [`parse_task`], [`row_name`]), the two
//! pointing rows (`pointing`, [`PointingSpec`]), and the [`rbd_jacobian::Task`] built on a model.

use rbd_jacobian::TaskRow;
use serde_json::Value;

use super::TaskError;

/// A pointing objective (`pointing`): the tool axis kept along a world direction, two task
/// rows after the position rows ([`rbd_jacobian::Pointing`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointingSpec {
    /// Tool axis, tip frame (any non-zero length).
    pub axis: [f64; 3],
    /// Desired direction, world frame (any non-zero length).
    pub direction: [f64; 3],
}

/// Names of the two pointing rows in CSV headers and tables.
pub const POINTING_ROW_NAMES: [&str; 2] = ["point_1", "point_2"];

/// The scenario-file name of a task row: `x`, `y`, `z`, `rx`, `ry` or `rz`.
pub fn row_name(row: TaskRow) -> &'static str {
    ["x", "y", "z", "rx", "ry", "rz"][row.index()]
}

/// Task rows from `"planar"`, `"position"`, `"pose"` or a list of `x y z rx ry rz`.
pub fn parse_task(value: &Value) -> Result<Vec<TaskRow>, TaskError> {
    use TaskRow::*;
    let row = |name: &str| -> Result<TaskRow, TaskError> {
        Ok(match name {
            "x" => LinearX,
            "y" => LinearY,
            "z" => LinearZ,
            "rx" => AngularX,
            "ry" => AngularY,
            "rz" => AngularZ,
            _ => {
                return Err(TaskError::UnknownRow {
                    name: name.to_owned(),
                });
            }
        })
    };
    let rows = match value {
        Value::String(s) => match s.as_str() {
            "planar" => vec![LinearX, LinearY],
            "position" => vec![LinearX, LinearY, LinearZ],
            "pose" => TaskRow::ALL.to_vec(),
            other => {
                return Err(TaskError::UnknownTask {
                    name: other.to_owned(),
                });
            }
        },
        Value::Array(items) => items
            .iter()
            .map(|v| {
                v.as_str()
                    .ok_or(TaskError::Rule {
                        rule: "rows must be strings",
                    })
                    .and_then(row)
            })
            .collect::<Result<Vec<_>, _>>()?,
        _ => {
            return Err(TaskError::Rule {
                rule: "expected a string or a list of rows",
            });
        }
    };
    if rows.is_empty() {
        return Err(TaskError::Rule { rule: "no rows" });
    }
    for (k, r) in rows.iter().enumerate() {
        if rows[..k].contains(r) {
            return Err(TaskError::RowTwice { row: row_name(*r) });
        }
    }
    if rows.iter().all(|r| r.is_angular()) {
        return Err(TaskError::Rule {
            rule: "needs at least one position row (x, y or z)",
        });
    }
    Ok(rows)
}
