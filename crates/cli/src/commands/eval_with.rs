//! `rbd-sim eval --with LIST`: the quantities `eval` adds on request (the centre of mass, the
//! centroidal momentum, the joint-torque regressor, M⁻¹), each a group of keys. Without
//! `--with` nothing here runs and `eval`'s output is unchanged. A new group is one more
//! [`Extra`] variant: its name, its keys, its branch in [`evaluate_extras`].

use rbd_core::{
    Data, DynamicsError, Model, center_of_mass_jacobian, center_of_mass_motion,
    centroidal_momentum_matrix_dot, joint_torque_regressor, minverse,
};
use serde::Serialize;

/// A group of quantities `--with` names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extra {
    /// `minv`: the inverse joint-space inertia M⁻¹ (`rbd_core::minverse`, the O(n²)
    /// recursion).
    Minv,
    /// `com`: centre of mass, its velocity, acceleration and Jacobian.
    Com,
    /// `centroidal`: centroidal momentum h_g, A_g and Ȧ_g.
    Centroidal,
    /// `regressor`: the joint-torque regressor Y(q, v, a).
    Regressor,
}

impl Extra {
    /// Every group, in the order of the output.
    pub const ALL: [Extra; 4] = [Extra::Minv, Extra::Com, Extra::Centroidal, Extra::Regressor];

    /// The name `--with` takes.
    pub fn name(self) -> &'static str {
        match self {
            Extra::Minv => "minv",
            Extra::Com => "com",
            Extra::Centroidal => "centroidal",
            Extra::Regressor => "regressor",
        }
    }

    /// The keys the group adds to the output.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            Extra::Minv => &["minv"],
            Extra::Com => &["com", "com_velocity", "com_acceleration", "com_jacobian"],
            Extra::Centroidal => &[
                "centroidal_momentum",
                "centroidal_momentum_matrix",
                "centroidal_momentum_matrix_dot",
            ],
            Extra::Regressor => &["regressor"],
        }
    }
}

/// Parses `--with`'s comma-separated list (names in any order, repeats allowed; an empty
/// list is refused). An unknown name is an error listing the valid ones.
pub fn parse_with(text: &str) -> Result<Vec<Extra>, String> {
    let mut extras = Vec::new();
    for name in text.split(',').map(str::trim) {
        let extra = Extra::ALL
            .into_iter()
            .find(|e| e.name() == name)
            .ok_or_else(|| {
                let valid: Vec<&str> = Extra::ALL.iter().map(|e| e.name()).collect();
                format!(
                    "--with: unknown quantity `{name}`; expected a comma-separated list of {}",
                    valid.join(", ")
                )
            })?;
        if !extras.contains(&extra) {
            extras.push(extra);
        }
    }
    Ok(extras)
}

/// The quantities `--with` asked for at one state (SI units, world frame, joint order); each
/// absent unless asked for. Every matrix is a list of rows.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Extras {
    /// M(q)⁻¹, nv × nv, full and symmetric, armature included (`minv`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub minv: Option<Vec<Vec<f64>>>,
    /// Centre of mass of the moving bodies, world frame, m (`com`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub com: Option<[f64; 3]>,
    /// Its velocity, m/s (`com`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub com_velocity: Option<[f64; 3]>,
    /// Its acceleration at `a`, gravity not included, m/s² (`com`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub com_acceleration: Option<[f64; 3]>,
    /// CoM Jacobian, 3 × nv, world axes (`com`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub com_jacobian: Option<Vec<Vec<f64>>>,
    /// Centroidal momentum h_g `[linear; angular about the CoM]`, world axes (`centroidal`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub centroidal_momentum: Option<[f64; 6]>,
    /// A_g, 6 × nv, linear rows first (`centroidal`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub centroidal_momentum_matrix: Option<Vec<Vec<f64>>>,
    /// Ȧ_g, 6 × nv: ḣ_g = A_g a + Ȧ_g v (`centroidal`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub centroidal_momentum_matrix_dot: Option<Vec<Vec<f64>>>,
    /// Joint-torque regressor Y(q, v, a), nv × 10·(moving bodies), parameters in rbd's body
    /// frames (`regressor`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regressor: Option<Vec<Vec<f64>>>,
}

fn rows_of(m: faer::MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Evaluates the groups `with` at (`q`, `v`, `a`), inputs checked by the caller. Fails where
/// M⁻¹ does not exist (a joint moving no inertia), naming the joint.
pub fn evaluate_extras(
    model: &Model,
    data: &mut Data,
    with: &[Extra],
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<Extras, DynamicsError> {
    let mut out = Extras::default();
    for extra in with {
        match extra {
            Extra::Minv => out.minv = Some(rows_of(minverse(model, data, q)?.as_ref())),
            Extra::Com => {
                let (c, vc, ac) = center_of_mass_motion(model, data, q, v, a);
                out.com = Some(c.into());
                out.com_velocity = Some(vc.into());
                out.com_acceleration = Some(ac.into());
                out.com_jacobian = Some(rows_of(center_of_mass_jacobian(model, data, q).as_ref()));
            }
            Extra::Centroidal => {
                let dot = rows_of(centroidal_momentum_matrix_dot(model, data, q, v).as_ref());
                out.centroidal_momentum = Some(data.centroidal_momentum.into());
                out.centroidal_momentum_matrix = Some(rows_of(data.centroidal_matrix.as_ref()));
                out.centroidal_momentum_matrix_dot = Some(dot);
            }
            Extra::Regressor => {
                out.regressor = Some(rows_of(
                    joint_torque_regressor(model, data, q, v, a).as_ref(),
                ));
            }
        }
    }
    Ok(out)
}

impl Extras {
    /// The vectors present, by key, in output order.
    pub fn vectors(&self) -> Vec<(&'static str, &[f64])> {
        [
            ("com", self.com.as_ref().map(|x| &x[..])),
            ("com_velocity", self.com_velocity.as_ref().map(|x| &x[..])),
            (
                "com_acceleration",
                self.com_acceleration.as_ref().map(|x| &x[..]),
            ),
            (
                "centroidal_momentum",
                self.centroidal_momentum.as_ref().map(|x| &x[..]),
            ),
        ]
        .into_iter()
        .filter_map(|(k, x)| Some((k, x?)))
        .collect()
    }

    /// The matrices present (as rows), by key, in output order.
    pub fn matrices(&self) -> Vec<(&'static str, &[Vec<f64>])> {
        [
            ("minv", self.minv.as_deref()),
            ("com_jacobian", self.com_jacobian.as_deref()),
            (
                "centroidal_momentum_matrix",
                self.centroidal_momentum_matrix.as_deref(),
            ),
            (
                "centroidal_momentum_matrix_dot",
                self.centroidal_momentum_matrix_dot.as_deref(),
            ),
            ("regressor", self.regressor.as_deref()),
        ]
        .into_iter()
        .filter_map(|(k, x)| Some((k, x?)))
        .collect()
    }

    /// The first non-finite number, named by key and index, with its value.
    pub fn first_non_finite(&self) -> Option<(String, f64)> {
        let vectors = self.vectors().into_iter().find_map(|(key, x)| {
            let i = x.iter().position(|x| !x.is_finite())?;
            Some((format!("{key}[{i}]"), x[i]))
        });
        vectors.or_else(|| {
            self.matrices().into_iter().find_map(|(key, rows)| {
                rows.iter().enumerate().find_map(|(i, r)| {
                    let j = r.iter().position(|x| !x.is_finite())?;
                    Some((format!("{key}[{i}][{j}]"), r[j]))
                })
            })
        })
    }
}
