//! The task a scenario controls: its rows (`task`, [`parse_task`], [`row_name`]), the two
//! pointing rows (`pointing`, [`PointingSpec`]), and the [`rbd_jacobian::Task`] built on a model.

use rbd_jacobian::TaskRow;
use serde_json::Value;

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
pub fn parse_task(value: &Value) -> Result<Vec<TaskRow>, String> {
    use TaskRow::*;
    let row = |name: &str| -> Result<TaskRow, String> {
        Ok(match name {
            "x" => LinearX,
            "y" => LinearY,
            "z" => LinearZ,
            "rx" => AngularX,
            "ry" => AngularY,
            "rz" => AngularZ,
            _ => {
                return Err(format!(
                    "`task`: unknown row `{name}` (expected x, y, z, rx, ry, rz)"
                ));
            }
        })
    };
    let rows = match value {
        Value::String(s) => match s.as_str() {
            "planar" => vec![LinearX, LinearY],
            "position" => vec![LinearX, LinearY, LinearZ],
            "pose" => TaskRow::ALL.to_vec(),
            other => {
                return Err(format!(
                    "`task`: unknown task `{other}` (expected planar, position, pose or a list of rows)"
                ));
            }
        },
        Value::Array(items) => items
            .iter()
            .map(|v| {
                v.as_str()
                    .ok_or("`task`: rows must be strings".to_owned())
                    .and_then(row)
            })
            .collect::<Result<Vec<_>, _>>()?,
        _ => return Err("`task`: expected a string or a list of rows".into()),
    };
    if rows.is_empty() {
        return Err("`task`: no rows".into());
    }
    for (k, r) in rows.iter().enumerate() {
        if rows[..k].contains(r) {
            return Err(format!("`task`: row `{}` given twice", row_name(*r)));
        }
    }
    if rows.iter().all(|r| r.is_angular()) {
        return Err("`task`: needs at least one position row (x, y or z)".into());
    }
    Ok(rows)
}
