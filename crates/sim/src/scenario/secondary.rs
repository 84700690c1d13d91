//! The `secondary` key: the null-space objectives (joint limits, posture, manipulability) and
//! their damping, read into an `rbd_control` [`SecondarySpec`].

use rbd_control::secondary::{JointLimitObjective, PostureObjective, RestPosture, SecondarySpec};
use serde_json::Value;

use super::KeyError;
use super::file::json_kind;

/// `secondary`: `{"joint_limits", "posture", "manipulability", "damping"}`, each optional but
/// at least one objective; every error names the key.
pub(super) fn parse_secondary(value: &Value) -> Result<SecondarySpec, KeyError> {
    let Value::Object(map) = value else {
        return Err(KeyError::expected(
            "secondary",
            "an object {\"joint_limits\": …, \"posture\": …, \"manipulability\": …, \
             \"damping\": …}",
            json_kind(value),
        ));
    };
    const KEYS: [&str; 4] = ["joint_limits", "posture", "manipulability", "damping"];
    if let Some(key) = map.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(KeyError::UnknownKey {
            key: "secondary".into(),
            found: key.clone(),
            expected: "`joint_limits`, `posture`, `manipulability` or `damping`".into(),
        });
    }
    let number = |v: &Value, key: &str, what: &str| -> Result<f64, KeyError> {
        match v.as_f64() {
            Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
            _ => Err(KeyError::expected(
                key,
                format!("{what} (a finite number ≥ 0)"),
                v,
            )),
        }
    };
    // an objective given as a number (its gain) or as an object of the listed keys
    let fields = |v: &'_ Value,
                  key: &str,
                  allowed: &[&str]|
     -> Result<Option<serde_json::Map<String, Value>>, KeyError> {
        match v {
            Value::Number(_) => Ok(None),
            Value::Object(m) => {
                if let Some(k) = m.keys().find(|k| !allowed.contains(&k.as_str())) {
                    return Err(KeyError::UnknownKey {
                        key: key.to_owned(),
                        found: k.clone(),
                        expected: allowed
                            .iter()
                            .map(|a| format!("`{a}`"))
                            .collect::<Vec<_>>()
                            .join(", "),
                    });
                }
                Ok(Some(m.clone()))
            }
            _ => Err(KeyError::expected(key, "a gain or an object", json_kind(v))),
        }
    };
    let gain_of = |v: &Value, key: &str, m: &Option<serde_json::Map<String, Value>>| match m {
        None => number(v, key, "a gain"),
        Some(m) => match m.get("gain") {
            Some(g) => number(g, &format!("{key}.gain"), "a gain"),
            None => Err(KeyError::rule(key, "missing `gain`")),
        },
    };
    let joint_limits = match map.get("joint_limits") {
        None => None,
        Some(v) => {
            let key = "secondary.joint_limits";
            let m = fields(v, key, &["gain", "margin"])?;
            let gain = gain_of(v, key, &m)?;
            let margin = match m.as_ref().and_then(|m| m.get("margin")) {
                None => rbd_resolve::objectives::DEFAULT_LIMIT_MARGIN,
                Some(x) => match x.as_f64() {
                    Some(x) if x > 0.0 && x <= 0.5 => x,
                    _ => {
                        return Err(KeyError::expected(
                            format!("{key}.margin"),
                            "a fraction of the range in (0, 0.5]",
                            x,
                        ));
                    }
                },
            };
            Some(JointLimitObjective { gain, margin })
        }
    };
    let posture = match map.get("posture") {
        None => None,
        Some(v) => {
            let key = "secondary.posture";
            let m = fields(v, key, &["gain", "rest", "q", "q_deg"])?;
            let gain = gain_of(v, key, &m)?;
            let list = |k: &str| -> Result<Option<Vec<f64>>, KeyError> {
                match m.as_ref().and_then(|m| m.get(k)) {
                    None => Ok(None),
                    Some(x) => {
                        let values: Vec<f64> = serde_json::from_value(x.clone()).map_err(|_| {
                            KeyError::rule(
                                format!("{key}.{k}"),
                                "expected a list of numbers, one per joint",
                            )
                        })?;
                        if values.iter().any(|x| !x.is_finite()) {
                            return Err(KeyError::rule(
                                format!("{key}.{k}"),
                                "every value must be finite",
                            ));
                        }
                        Ok(Some(values))
                    }
                }
            };
            let named = match m.as_ref().and_then(|m| m.get("rest")) {
                None => None,
                Some(Value::String(s)) if s == "q0" => Some(RestPosture::Start),
                Some(Value::String(s)) if s == "mid-range" => Some(RestPosture::MidRange),
                Some(x) => {
                    return Err(KeyError::expected(
                        format!("{key}.rest"),
                        "\"q0\" or \"mid-range\" (or give `q` / `q_deg`)",
                        x,
                    ));
                }
            };
            let rest = match (named, list("q")?, list("q_deg")?) {
                (None, None, None) => RestPosture::Start,
                (Some(r), None, None) => r,
                (None, Some(q), None) => RestPosture::Given(q),
                (None, None, Some(q)) => {
                    RestPosture::Given(q.iter().map(|d| d.to_radians()).collect())
                }
                _ => {
                    return Err(KeyError::rule(
                        key,
                        "give one of `rest`, `q` (rad) or `q_deg`, not several",
                    ));
                }
            };
            Some(PostureObjective { gain, rest })
        }
    };
    let manipulability = map
        .get("manipulability")
        .map(|v| number(v, "secondary.manipulability", "a gain"))
        .transpose()?;
    if joint_limits.is_none() && posture.is_none() && manipulability.is_none() {
        return Err(KeyError::rule(
            "secondary",
            "no objective; give `joint_limits`, `posture` or `manipulability`",
        ));
    }
    let damping = match map.get("damping") {
        None => SecondarySpec::default_damping(joint_limits.as_ref(), posture.as_ref()),
        Some(v) => number(v, "secondary.damping", "a damping in 1/s")?,
    };
    Ok(SecondarySpec {
        joint_limits,
        posture,
        manipulability,
        damping,
    })
}
