//! The `external_force` key: wrenches on named frames of the plant, constant or over a time
//! window, which the controller is told about (`known`) or not — disturbance rejection.
//!
//! ```json
//! "external_force": {
//!   "frame": "tip",            // a link of the robot
//!   "force": [0, 0, -20],      // N, world axes
//!   "torque": [0, 0, 0],       // N·m, world axes, about the point (default zero)
//!   "point": [0, 0, 0.1],      // where the force acts (default the frame origin) …
//!   "point_in": "frame",       // … in the frame's coordinates (default) or "world"
//!   "start": 0.5, "end": 1.5,  // s: acts while start ≤ t < end (default 0 and forever)
//!   "known": false             // whether the controller compensates it (default false)
//! }
//! ```
//!
//! One object, or an array of them. Frames are checked against the models when the scenario
//! is prepared; everything else here.

use serde_json::Value;

use super::KeyError;
use super::file::json_kind;

/// Where the `point` of an external force is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointFrame {
    /// In the frame's coordinates: the point moves with the body.
    Frame,
    /// In world coordinates at each instant: the body slides under a fixed point of space.
    World,
}

/// One entry of `external_force`: a wrench in world axes on a named frame over a window.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalForceSpec {
    /// The frame (URDF link) whose body takes the wrench.
    pub frame: String,
    /// Force, N, world axes.
    pub force: [f64; 3],
    /// Moment about the point of application, N·m, world axes.
    pub torque: [f64; 3],
    /// The point of application, m; `None`: the frame origin.
    pub point: Option<[f64; 3]>,
    /// The coordinates `point` is given in.
    pub point_in: PointFrame,
    /// Start of the window, s (inclusive, ≥ 0).
    pub start: f64,
    /// End of the window, s (exclusive, > start; ∞: forever).
    pub end: f64,
    /// Whether the controller knows the wrench and compensates it.
    pub known: bool,
}

const KEYS: [&str; 8] = [
    "frame", "force", "torque", "point", "point_in", "start", "end", "known",
];

/// `external_force`: one object or an array of them; each error names the key
/// (`external_force.force`, `external_force[1].end`).
pub(super) fn parse_external_forces(value: &Value) -> Result<Vec<ExternalForceSpec>, KeyError> {
    match value {
        Value::Array(items) => items
            .iter()
            .enumerate()
            .map(|(k, v)| parse_one(v, &format!("external_force[{k}]")))
            .collect(),
        other => Ok(vec![parse_one(other, "external_force")?]),
    }
}

fn parse_one(value: &Value, key: &str) -> Result<ExternalForceSpec, KeyError> {
    let Value::Object(map) = value else {
        return Err(KeyError::expected(
            key,
            "an object {\"frame\": …, \"force\": [fx, fy, fz], …} or an array of them",
            json_kind(value),
        ));
    };
    if let Some(k) = map.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(KeyError::UnknownKey {
            key: key.to_owned(),
            found: k.clone(),
            expected: KEYS.map(|k| format!("`{k}`")).join(", "),
        });
    }
    let at = |name: &str| format!("{key}.{name}");
    let vector = |name: &str| -> Result<Option<[f64; 3]>, KeyError> {
        let Some(v) = map.get(name) else {
            return Ok(None);
        };
        let numbers: Option<Vec<f64>> = v
            .as_array()
            .map(|a| a.iter().filter_map(Value::as_f64).collect());
        match numbers {
            Some(n) if n.len() == 3 && v.as_array().map(Vec::len) == Some(3) => {
                if n.iter().any(|x| !x.is_finite()) {
                    return Err(KeyError::invalid(at(name), "values must be finite", v));
                }
                Ok(Some([n[0], n[1], n[2]]))
            }
            _ => Err(KeyError::expected(at(name), "three numbers [x, y, z]", v)),
        }
    };
    let frame = match map.get("frame") {
        Some(Value::String(s)) => s.clone(),
        Some(other) => return Err(KeyError::expected(at("frame"), "a link name", other)),
        None => {
            return Err(KeyError::rule(
                at("frame"),
                "required (the link the force acts on)",
            ));
        }
    };
    let Some(force) = vector("force")? else {
        return Err(KeyError::rule(at("force"), "required (N, world axes)"));
    };
    let torque = vector("torque")?.unwrap_or([0.0; 3]);
    let point = vector("point")?;
    let point_in = match map.get("point_in") {
        None => PointFrame::Frame,
        Some(Value::String(s)) if s == "frame" => PointFrame::Frame,
        Some(Value::String(s)) if s == "world" => PointFrame::World,
        Some(other) => {
            return Err(KeyError::expected(
                at("point_in"),
                "\"frame\" or \"world\"",
                other,
            ));
        }
    };
    let time = |name: &str, default: f64| -> Result<f64, KeyError> {
        match map.get(name) {
            None => Ok(default),
            Some(v) => match v.as_f64() {
                Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
                _ => Err(KeyError::expected(at(name), "a time ≥ 0 (s)", v)),
            },
        }
    };
    let (start, end) = (time("start", 0.0)?, time("end", f64::INFINITY)?);
    if end <= start {
        return Err(KeyError::invalid(at("end"), "must be after `start`", end));
    }
    let known = match map.get("known") {
        None => false,
        Some(Value::Bool(b)) => *b,
        Some(other) => return Err(KeyError::expected(at("known"), "true or false", other)),
    };
    Ok(ExternalForceSpec {
        frame,
        force,
        torque,
        point,
        point_in,
        start,
        end,
        known,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn error(value: Value) -> String {
        parse_external_forces(&value).unwrap_err().to_string()
    }

    #[test]
    fn defaults_and_every_key() {
        let one = parse_external_forces(&json!({"frame": "tip", "force": [1, 2, 3]})).unwrap();
        assert_eq!(
            one,
            vec![ExternalForceSpec {
                frame: "tip".into(),
                force: [1.0, 2.0, 3.0],
                torque: [0.0; 3],
                point: None,
                point_in: PointFrame::Frame,
                start: 0.0,
                end: f64::INFINITY,
                known: false,
            }]
        );
        let two = parse_external_forces(&json!([
            {"frame": "a", "force": [0, 0, 1]},
            {"frame": "b", "force": [0, 0, 1], "torque": [1, 0, 0], "point": [0.1, 0, 0],
             "point_in": "world", "start": 0.5, "end": 1.0, "known": true}
        ]))
        .unwrap();
        assert_eq!(two.len(), 2);
        assert_eq!(
            (two[1].point_in, two[1].start, two[1].end),
            (PointFrame::World, 0.5, 1.0)
        );
        assert!(two[1].known && two[1].point == Some([0.1, 0.0, 0.0]));
    }

    #[test]
    fn errors_name_the_key() {
        assert_eq!(
            error(json!({"force": [1, 2, 3]})),
            "`external_force.frame`: required (the link the force acts on)"
        );
        assert_eq!(
            error(json!({"frame": "tip", "force": [1, 2]})),
            "`external_force.force`: expected three numbers [x, y, z], found [1,2]"
        );
        assert_eq!(
            error(
                json!([{"frame": "tip", "force": [1, 2, 3]}, {"frame": "tip", "force": [0, 0, 0], "start": 2, "end": 1}])
            ),
            "`external_force[1].end`: must be after `start`, found 1"
        );
        assert_eq!(
            error(json!({"frame": "tip", "force": [1, 2, 3], "when": 1})),
            "`external_force`: unknown key `when`, expected `frame`, `force`, `torque`, `point`, `point_in`, `start`, `end`, `known`"
        );
        assert_eq!(
            error(json!({"frame": "tip", "force": [1, 2, 3], "known": "yes"})),
            "`external_force.known`: expected true or false, found \"yes\""
        );
        assert_eq!(
            error(json!({"frame": "tip", "force": [1, 2, 3], "point_in": "base"})),
            "`external_force.point_in`: expected \"frame\" or \"world\", found \"base\""
        );
        assert_eq!(
            error(json!(3)),
            "`external_force`: expected an object {\"frame\": …, \"force\": [fx, fy, fz], …} or an array of them, found a number"
        );
    }
}
