//! The `plant` key: the simulated arm when it is not the controller's model — its URDF, its
//! joint friction (`plant.friction`) and sensor noise.

use std::path::PathBuf;

use serde_json::Value;

use super::KeyError;
use super::gain::Gain;

/// Where the plant's joint friction comes from (`plant.friction`).
#[derive(Clone, Debug, PartialEq)]
pub enum FrictionSpec {
    /// No friction (default; also `"none"`).
    None,
    /// The URDF's `<dynamics damping friction>` of each joint (`"urdf"`).
    Urdf,
    /// Given values (`{"viscous": …, "coulomb": …, "smoothing": …}`); a coefficient not given
    /// is the URDF's.
    Given {
        /// Viscous b, N·m·s/rad: one number for every joint or one per joint.
        viscous: Option<Gain>,
        /// Coulomb f_c, N·m: one number for every joint or one per joint.
        coulomb: Option<Gain>,
        /// Coulomb smoothing speed v_s, rad/s.
        smoothing: f64,
    },
}

/// The simulated arm, when it is not the controller's model (`plant`).
#[derive(Clone, Debug, PartialEq)]
pub struct PlantSpec {
    /// The plant's URDF, resolved against the scenario's folder; `None`: the controller's.
    pub urdf: Option<PathBuf>,
    /// Joint friction.
    pub friction: FrictionSpec,
    /// Sensor noise on the q and q̇ the controller reads; `None`: exact measurements.
    pub sensor_noise: Option<crate::noise::NoiseLevel>,
}

impl Default for PlantSpec {
    fn default() -> Self {
        Self {
            urdf: None,
            friction: FrictionSpec::None,
            sensor_noise: None,
        }
    }
}

/// `plant.friction`: `"none"`, `"urdf"` or `{"viscous": …, "coulomb": …, "smoothing": …}`.
pub(super) fn parse_friction(value: Option<&Value>) -> Result<FrictionSpec, KeyError> {
    let gain =
        |map: &serde_json::Map<String, Value>, key: &str| -> Result<Option<Gain>, KeyError> {
            let Some(v) = map.get(key) else {
                return Ok(None);
            };
            let g: Gain = serde_json::from_value(v.clone()).map_err(|_| {
                KeyError::rule(
                    format!("plant.friction.{key}"),
                    "expected a number or one number per joint",
                )
            })?;
            let values: &[f64] = match &g {
                Gain::Scalar(x) => std::slice::from_ref(x),
                Gain::PerRow(v) => v,
            };
            if values.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
                return Err(KeyError::rule(
                    format!("plant.friction.{key}"),
                    "coefficients must be finite and ≥ 0",
                ));
            }
            Ok(Some(g))
        };
    match value {
        None => Ok(FrictionSpec::None),
        Some(Value::String(s)) if s == "none" => Ok(FrictionSpec::None),
        Some(Value::String(s)) if s == "urdf" => Ok(FrictionSpec::Urdf),
        Some(Value::Object(map)) => {
            if let Some(key) = map
                .keys()
                .find(|k| !["viscous", "coulomb", "smoothing"].contains(&k.as_str()))
            {
                return Err(KeyError::UnknownKey {
                    key: "plant.friction".into(),
                    found: key.clone(),
                    expected: "`viscous`, `coulomb` or `smoothing`".into(),
                });
            }
            let smoothing = match map.get("smoothing") {
                None => crate::plant::DEFAULT_COULOMB_SMOOTHING,
                Some(v) => match v.as_f64() {
                    Some(x) if x.is_finite() && x > 0.0 => x,
                    _ => {
                        return Err(KeyError::rule(
                            "plant.friction.smoothing",
                            "expected a speed > 0 (rad/s)",
                        ));
                    }
                },
            };
            Ok(FrictionSpec::Given {
                viscous: gain(map, "viscous")?,
                coulomb: gain(map, "coulomb")?,
                smoothing,
            })
        }
        Some(_) => Err(KeyError::rule(
            "plant.friction",
            "expected \"none\", \"urdf\" or an object {\"viscous\": …, \"coulomb\": …, \
             \"smoothing\": …}",
        )),
    }
}
