//! The `methods` key: redundancy-resolution methods as names or objects ([`parse_method`]),
//! each given once ([`check_distinct`]).

use rbd_resolve::Strategy;
use serde_json::Value;

use super::{DuplicateMethod, MethodError};

/// Refuses a list in which the same method with the same parameters appears twice: its runs
/// would be identical and write the same files. `what` names the list in the message.
pub fn check_distinct(methods: &[Strategy], what: &str) -> Result<(), DuplicateMethod> {
    for (k, m) in methods.iter().enumerate() {
        if let Some(first) = methods[..k].iter().position(|x| x == m) {
            return Err(DuplicateMethod {
                list: what.to_owned(),
                method: *m,
                first,
                second: k,
            });
        }
    }
    Ok(())
}

/// A method as `"name"`, `"name:key=value,…"` or `{"name": …, key: value}`.
pub fn parse_method(value: &Value) -> Result<Strategy, MethodError> {
    match value {
        Value::String(s) => Ok(s.parse::<Strategy>()?),
        Value::Object(map) => {
            let name = map
                .get("name")
                .and_then(Value::as_str)
                .ok_or(MethodError::NoName)?;
            let params: Vec<String> = map
                .iter()
                .filter(|(k, _)| k.as_str() != "name")
                .map(|(k, v)| match v {
                    Value::String(s) => Ok(format!("{k}={s}")),
                    Value::Number(n) => Ok(format!("{k}={n}")),
                    _ => Err(MethodError::Parameter { key: k.clone() }),
                })
                .collect::<Result<_, _>>()?;
            let text = if params.is_empty() {
                name.to_owned()
            } else {
                format!("{name}:{}", params.join(","))
            };
            Ok(text.parse::<Strategy>()?)
        }
        _ => Err(MethodError::Kind),
    }
}
