//! Values a scenario gives as one number for all or one per row or DOF: the task gains
//! ([`Gain`]) and per-DOF quantities such as the armature ([`PerDof`]).

use serde::Deserialize;

/// A gain given as one number for every task row or as one per row.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Gain {
    /// Same gain on every row.
    Scalar(f64),
    /// One gain per task row.
    PerRow(Vec<f64>),
}

impl Gain {
    /// The gain of task row `k`.
    pub fn row(&self, k: usize) -> f64 {
        match self {
            Gain::Scalar(g) => *g,
            Gain::PerRow(v) => v[k],
        }
    }
}

/// A per-DOF quantity given as one number for every DOF or as one per DOF.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PerDof {
    /// Same value on every DOF.
    Scalar(f64),
    /// One value per DOF, in joint order.
    PerDof(Vec<f64>),
}

impl PerDof {
    /// The values for a model of `nv` DOF; an error naming `key` when a list has another
    /// length.
    pub fn values(&self, nv: usize, key: &str) -> Result<Vec<f64>, super::KeyError> {
        match self {
            PerDof::Scalar(x) => Ok(vec![*x; nv]),
            PerDof::PerDof(v) if v.len() == nv => Ok(v.clone()),
            PerDof::PerDof(v) => Err(super::KeyError::PerDofLength {
                key: key.to_owned(),
                expected: nv,
                found: v.len(),
            }),
        }
    }
}
