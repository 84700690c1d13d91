//! The redundancy-resolution strategies: one enum, one place to add the next method.
//!
//! Every strategy maps `r = ẍ_cmd − J̇q̇` (m, m/s² or rad/s²) to a joint acceleration θ̈ (n,
//! rad/s²). Names are stable kebab-case strings for the CLI; [`Strategy::from_str`] accepts
//! `name` (default parameters) or `name:key=value,key=value`, and [`Display`](std::fmt::Display)
//! writes that canonical form back.

use std::fmt;
use std::str::FromStr;

use crate::error::ParameterError;

/// Fallback particular solution of [`Strategy::NormSwitching`] when `‖θ̈‖ ≥ α`.
///
/// The paper prints Eq. 11's second branch as `J_B⁺ r` but describes it as "the
/// pseudoinverse-based particular solution", which elsewhere in the paper means `J⁺ r`. Both are
/// offered; the default follows the printed equation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NormFallback {
    /// `θ̈ = J_B⁺ r` — Eq. 11 as printed (`weighted`). Default.
    #[default]
    WeightedParticular,
    /// `θ̈ = J⁺ r` — the minimum-norm solution, as the text describes it (`pseudoinverse`).
    Pseudoinverse,
}

impl NormFallback {
    /// Stable name: `weighted` or `pseudoinverse`.
    pub fn name(&self) -> &'static str {
        match self {
            NormFallback::WeightedParticular => "weighted",
            NormFallback::Pseudoinverse => "pseudoinverse",
        }
    }
}

impl FromStr for NormFallback {
    type Err = ParameterError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "weighted" => Ok(NormFallback::WeightedParticular),
            "pseudoinverse" => Ok(NormFallback::Pseudoinverse),
            _ => Err(ParameterError::BadValue {
                strategy: "norm-switching",
                key: "fallback",
                value: s.to_string(),
                expected: "`weighted` or `pseudoinverse`",
            }),
        }
    }
}

/// A redundancy-resolution method; see the crate docs for each equation.
///
/// Parameters are public fields; [`validate`](Self::validate) (called by every resolve) checks
/// them, so an out-of-range value is an error, never a panic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Strategy {
    /// `minimum-norm`, Eq. 18: `θ̈ = J⁺ r`.
    MinimumNorm,
    /// `hollerbach-suh`, Eq. 7: `θ̈ = J⁺ r − [M(I − J⁺J)]⁺ τ̃`, `τ̃ = M J⁺ r + N` (Eq. 4).
    HollerbachSuh,
    /// `inertia-weighted`, Eq. 9–10 (Kazerounian–Nedungadi):
    /// `θ̈ = J_B⁺ r − (I − J_B⁺J) M⁻¹N`, `J_B⁺ = B⁻¹Jᵀ(JB⁻¹Jᵀ)⁻¹`, `B = MᵀM`.
    InertiaWeighted,
    /// `norm-switching`, Eq. 11: the Eq. 9 solution if its norm `‖θ̈‖₂ < α`, else `fallback`.
    NormSwitching {
        /// Threshold α > 0 on the Euclidean norm of the full Eq. 9 θ̈, rad/s².
        /// Default [`Strategy::DEFAULT_ALPHA`].
        alpha: f64,
        /// Particular solution used when `‖θ̈‖ ≥ α`.
        fallback: NormFallback,
    },
    /// `damped-torque`, Eq. 12–14 (Ma–Hirose–Nenchev damped squared-torque):
    /// `θ̈ = J_W⁺ r − β(I − J_W⁺J) M⁻¹N`, `W = (1 − β)I + βMᵀM`.
    DampedTorque {
        /// β in [0, 1]. Default [`Strategy::DEFAULT_BETA`].
        beta: f64,
    },
    /// `damped-null-space`, Eq. 15: `θ̈ = J⁺ r − γ[M(I − J⁺J)]⁺ τ̃`.
    DampedNullSpace {
        /// γ in [0, 1] (the paper's range). Default [`Strategy::DEFAULT_GAMMA`].
        gamma: f64,
    },
    /// `unweighted-null-space`, Eq. 17: `θ̈ = J⁺ r − (I − J⁺J) M⁻¹N`, always applied.
    UnweightedNullSpace,
    /// `stability-switching`, Eq. 16, 19–21 (the paper's method): `θ̈_m + θ̈_h` when
    /// `θ̇_h·θ̈_h ≤ 0`, else `θ̈_m`.
    StabilitySwitching,
    /// `hysteresis-switching`: Eq. 20 with a band on the normalised index
    /// `c = θ̇_h·θ̈_h / (‖θ̇_h‖‖θ̈_h‖)` and a minimum dwell before the term comes back on
    /// ([`crate::switching::Hysteresis`]); `band = 0, dwell = 0` is `stability-switching`.
    HysteresisSwitching {
        /// Band b in [0, 1] on the normalised index: on → off at `c > b`, off → on at `c ≤ −b`.
        /// Default [`Strategy::DEFAULT_BAND`].
        band: f64,
        /// Resolver calls (control periods), after the one that switched the term off, during
        /// which it stays off. Default [`Strategy::DEFAULT_DWELL`].
        dwell: u64,
    },
    /// `blended-switching`: `θ̈ = θ̈_m + w θ̈_h` with the continuous weight
    /// `w = clamp(−θ̇_h·θ̈_h / (horizon ‖θ̈_h‖²), 0, 1)` ([`crate::switching::predictive_weight`]).
    BlendedSwitching {
        /// Prediction horizon, s (> 0): w is the largest weight whose index predicted that far
        /// ahead is ≤ 0. Default [`Strategy::DEFAULT_HORIZON`].
        horizon: f64,
    },
    /// `stability-qp`: per control step, minimise `½‖θ̈ + M⁻¹N‖²` subject to `Jθ̈ = r`, the
    /// stability condition `θ̇_hᵀθ̈ ≤ 0` and the joint limits. A torque QP: it needs the state,
    /// the limits and the control period, so the controller solves it (rbd-control's
    /// `torque_qp`); a [`crate::Resolver`] refuses it ([`crate::ResolveError::NeedsController`]).
    StabilityQp,
    /// `tsid-qp`: per control step, minimise
    /// `½[w_t‖Jθ̈ − r‖² + w_p‖θ̈ − θ̈_post‖² + w_τ‖τ‖²]` subject to the joint limits, with
    /// `θ̈_post = k_p(q₀ − q) − k_d q̇`. A torque QP, solved by the controller as
    /// [`Strategy::StabilityQp`].
    TsidQp {
        /// Task weight w_t ≥ 0 (`wt`). Default 1.
        task: f64,
        /// Posture weight w_p ≥ 0 (`wp`). Default 1e-2.
        posture: f64,
        /// Torque weight w_τ ≥ 0 (`wtau`); w_p or w_τ must be > 0 (a positive definite
        /// Hessian). Default 1e-4.
        torque: f64,
        /// Posture stiffness k_p ≥ 0, 1/s² (`kp`). Default 10.
        kp: f64,
        /// Posture damping k_d ≥ 0, 1/s (`kd`); `None`: 2√k_p (critical damping).
        kd: Option<f64>,
    },
}

impl Default for Strategy {
    /// The paper's method, [`Strategy::StabilitySwitching`].
    fn default() -> Self {
        Strategy::StabilitySwitching
    }
}

/// Checks `value` is in [0, 1]; the error names the parameter.
pub(crate) fn check_unit_interval(name: &'static str, value: f64) -> Result<(), ParameterError> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(ParameterError::OutOfRange {
            name,
            expected: "in [0, 1]",
            found: value,
        })
    }
}

impl Strategy {
    /// Every strategy name, in the order of the paper's presentation.
    pub const NAMES: [&'static str; 8] = [
        "minimum-norm",
        "hollerbach-suh",
        "inertia-weighted",
        "norm-switching",
        "damped-torque",
        "damped-null-space",
        "unweighted-null-space",
        "stability-switching",
    ];

    /// The variants of Eq. 20 that switch without chatter (docs/methods.md), beyond the
    /// paper's methods of [`Strategy::NAMES`].
    pub const SWITCHING_VARIANT_NAMES: [&'static str; 2] =
        ["hysteresis-switching", "blended-switching"];

    /// The torque QPs (docs/methods.md), solved by the controller with the joint limits as
    /// constraints.
    pub const QP_NAMES: [&'static str; 2] = ["stability-qp", "tsid-qp"];

    /// Default weights and gains of [`Strategy::TsidQp`]: w_t = 1, w_p = 1e-2, w_τ = 1e-4,
    /// k_p = 10 /s² (k_d = 2√k_p): the task dominates, the posture settles the null space in
    /// about a second, and the torque term regularises without pulling the task off.
    pub const DEFAULT_TSID: Strategy = Strategy::TsidQp {
        task: 1.0,
        posture: 1e-2,
        torque: 1e-4,
        kp: 10.0,
        kd: None,
    };

    /// Whether this is a torque QP ([`Strategy::StabilityQp`], [`Strategy::TsidQp`]): solved by
    /// the controller, which has the state, the limits and the control period.
    pub fn is_torque_qp(&self) -> bool {
        matches!(self, Strategy::StabilityQp | Strategy::TsidQp { .. })
    }

    /// Default band of [`Strategy::HysteresisSwitching`]: 0 (never applied with a positive
    /// index, Eq. 20's guarantee kept exactly).
    pub const DEFAULT_BAND: f64 = 0.0;
    /// Default dwell of [`Strategy::HysteresisSwitching`]: 25 calls (50 ms at the paper's 2 ms).
    pub const DEFAULT_DWELL: u64 = 25;
    /// Default horizon of [`Strategy::BlendedSwitching`]: 0.02 s (ten of the paper's steps).
    pub const DEFAULT_HORIZON: f64 = 0.02;

    /// Default α of [`Strategy::NormSwitching`]: 20 rad/s². The paper gives no value (it notes
    /// the threshold "is often critical"); 20 rad/s² is about ten times the accelerations of
    /// the paper's reference motion and well below the blow-ups it reports.
    pub const DEFAULT_ALPHA: f64 = 20.0;
    /// Default β of [`Strategy::DampedTorque`]: 0.5 (no value in the paper).
    pub const DEFAULT_BETA: f64 = 0.5;
    /// Default γ of [`Strategy::DampedNullSpace`]: 0.5 (no value in the paper).
    pub const DEFAULT_GAMMA: f64 = 0.5;

    /// Every strategy with its default parameters, in the order of [`Strategy::NAMES`].
    pub fn all_default() -> [Strategy; 8] {
        [
            Strategy::MinimumNorm,
            Strategy::HollerbachSuh,
            Strategy::InertiaWeighted,
            Strategy::NormSwitching {
                alpha: Self::DEFAULT_ALPHA,
                fallback: NormFallback::WeightedParticular,
            },
            Strategy::DampedTorque {
                beta: Self::DEFAULT_BETA,
            },
            Strategy::DampedNullSpace {
                gamma: Self::DEFAULT_GAMMA,
            },
            Strategy::UnweightedNullSpace,
            Strategy::StabilitySwitching,
        ]
    }

    /// [`Strategy::NormSwitching`], checking α > 0 (∞ allowed: never fall back).
    pub fn norm_switching(alpha: f64, fallback: NormFallback) -> Result<Self, ParameterError> {
        let s = Strategy::NormSwitching { alpha, fallback };
        s.validate()?;
        Ok(s)
    }

    /// [`Strategy::DampedTorque`], checking β in [0, 1].
    pub fn damped_torque(beta: f64) -> Result<Self, ParameterError> {
        let s = Strategy::DampedTorque { beta };
        s.validate()?;
        Ok(s)
    }

    /// [`Strategy::DampedNullSpace`], checking γ in [0, 1].
    pub fn damped_null_space(gamma: f64) -> Result<Self, ParameterError> {
        let s = Strategy::DampedNullSpace { gamma };
        s.validate()?;
        Ok(s)
    }

    /// Stable kebab-case name (one of [`Strategy::NAMES`]).
    pub fn name(&self) -> &'static str {
        match self {
            Strategy::MinimumNorm => "minimum-norm",
            Strategy::HollerbachSuh => "hollerbach-suh",
            Strategy::InertiaWeighted => "inertia-weighted",
            Strategy::NormSwitching { .. } => "norm-switching",
            Strategy::DampedTorque { .. } => "damped-torque",
            Strategy::DampedNullSpace { .. } => "damped-null-space",
            Strategy::UnweightedNullSpace => "unweighted-null-space",
            Strategy::StabilitySwitching => "stability-switching",
            Strategy::HysteresisSwitching { .. } => "hysteresis-switching",
            Strategy::BlendedSwitching { .. } => "blended-switching",
            Strategy::StabilityQp => "stability-qp",
            Strategy::TsidQp { .. } => "tsid-qp",
        }
    }

    /// Checks the parameters: α > 0 (not NaN), β in [0, 1], γ in [0, 1].
    pub fn validate(&self) -> Result<(), ParameterError> {
        match *self {
            Strategy::NormSwitching { alpha, .. } if alpha.is_nan() || alpha <= 0.0 => {
                Err(ParameterError::OutOfRange {
                    name: "alpha",
                    expected: "> 0",
                    found: alpha,
                })
            }
            Strategy::DampedTorque { beta } => check_unit_interval("beta", beta),
            Strategy::DampedNullSpace { gamma } => check_unit_interval("gamma", gamma),
            Strategy::HysteresisSwitching { band, .. } => check_unit_interval("band", band),
            Strategy::BlendedSwitching { horizon } if !(horizon.is_finite() && horizon > 0.0) => {
                Err(ParameterError::OutOfRange {
                    name: "horizon",
                    expected: "a finite number of seconds > 0",
                    found: horizon,
                })
            }
            Strategy::TsidQp {
                task,
                posture,
                torque,
                kp,
                kd,
            } => {
                for (name, value) in [
                    ("wt", task),
                    ("wp", posture),
                    ("wtau", torque),
                    ("kp", kp),
                    ("kd", kd.unwrap_or(0.0)),
                ] {
                    if !(value.is_finite() && value >= 0.0) {
                        return Err(ParameterError::OutOfRange {
                            name,
                            expected: "finite and >= 0",
                            found: value,
                        });
                    }
                }
                if posture == 0.0 && torque == 0.0 {
                    return Err(ParameterError::OutOfRange {
                        name: "wp",
                        expected: "> 0 when wtau = 0 (the Hessian must be positive definite)",
                        found: posture,
                    });
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// The strategy named `name` (one of [`Strategy::NAMES`] or
    /// [`Strategy::SWITCHING_VARIANT_NAMES`] or [`Strategy::QP_NAMES`]) with default
    /// parameters, if the name is known.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "stability-qp" => Some(Strategy::StabilityQp),
            "tsid-qp" => Some(Self::DEFAULT_TSID),
            "hysteresis-switching" => Some(Strategy::HysteresisSwitching {
                band: Self::DEFAULT_BAND,
                dwell: Self::DEFAULT_DWELL,
            }),
            "blended-switching" => Some(Strategy::BlendedSwitching {
                horizon: Self::DEFAULT_HORIZON,
            }),
            _ => {
                let i = Self::NAMES.iter().position(|n| *n == name)?;
                Some(Self::all_default()[i])
            }
        }
    }
}

impl fmt::Display for Strategy {
    /// `name`, or `name:key=value,…` for strategies with parameters (parsable by `from_str`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Strategy::NormSwitching { alpha, fallback } => {
                write!(
                    f,
                    "{}:alpha={alpha},fallback={}",
                    self.name(),
                    fallback.name()
                )
            }
            Strategy::DampedTorque { beta } => write!(f, "{}:beta={beta}", self.name()),
            Strategy::DampedNullSpace { gamma } => write!(f, "{}:gamma={gamma}", self.name()),
            Strategy::HysteresisSwitching { band, dwell } => {
                write!(f, "{}:band={band},dwell={dwell}", self.name())
            }
            Strategy::BlendedSwitching { horizon } => {
                write!(f, "{}:horizon={horizon}", self.name())
            }
            Strategy::TsidQp {
                task,
                posture,
                torque,
                kp,
                kd,
            } => {
                write!(
                    f,
                    "{}:wt={task},wp={posture},wtau={torque},kp={kp}",
                    self.name()
                )?;
                match kd {
                    Some(kd) => write!(f, ",kd={kd}"),
                    None => Ok(()),
                }
            }
            _ => f.write_str(self.name()),
        }
    }
}

fn parse_number(strategy: &'static str, key: &'static str, v: &str) -> Result<f64, ParameterError> {
    v.trim()
        .parse::<f64>()
        .map_err(|_| ParameterError::BadValue {
            strategy,
            key,
            value: v.to_string(),
            expected: "a number",
        })
}

impl FromStr for Strategy {
    type Err = ParameterError;

    /// Parses `name` or `name:key=value[,key=value]`: keys `alpha`, `fallback`
    /// (`weighted`|`pseudoinverse`) for `norm-switching`, `beta` for `damped-torque`, `gamma`
    /// for `damped-null-space`, `band` and `dwell` for `hysteresis-switching`, `horizon` for
    /// `blended-switching`, `wt`, `wp`, `wtau`, `kp`, `kd` for `tsid-qp`. Missing keys keep their defaults; values are validated.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (name, params) = match s.split_once(':') {
            Some((n, p)) => (n.trim(), Some(p)),
            None => (s.trim(), None),
        };
        let mut strategy =
            Strategy::from_name(name).ok_or_else(|| ParameterError::UnknownStrategy {
                found: name.to_string(),
                names: &Strategy::NAMES,
                variants: &Strategy::SWITCHING_VARIANT_NAMES,
                qps: &Strategy::QP_NAMES,
            })?;
        let sname = strategy.name();
        for pair in params
            .into_iter()
            .flat_map(|p| p.split(','))
            .filter(|p| !p.trim().is_empty())
        {
            let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
            let key = key.trim();
            match (&mut strategy, key) {
                (Strategy::NormSwitching { alpha, .. }, "alpha") => {
                    *alpha = parse_number(sname, "alpha", value)?
                }
                (Strategy::NormSwitching { fallback, .. }, "fallback") => {
                    *fallback = value.trim().parse()?
                }
                (Strategy::DampedTorque { beta }, "beta") => {
                    *beta = parse_number(sname, "beta", value)?
                }
                (Strategy::DampedNullSpace { gamma }, "gamma") => {
                    *gamma = parse_number(sname, "gamma", value)?
                }
                (Strategy::HysteresisSwitching { band, .. }, "band") => {
                    *band = parse_number(sname, "band", value)?
                }
                (Strategy::HysteresisSwitching { dwell, .. }, "dwell") => {
                    *dwell = value
                        .trim()
                        .parse::<u64>()
                        .map_err(|_| ParameterError::BadValue {
                            strategy: sname,
                            key: "dwell",
                            value: value.to_string(),
                            expected: "a whole number of calls ≥ 0",
                        })?
                }
                (Strategy::BlendedSwitching { horizon }, "horizon") => {
                    *horizon = parse_number(sname, "horizon", value)?
                }
                (Strategy::TsidQp { task, .. }, "wt") => *task = parse_number(sname, "wt", value)?,
                (Strategy::TsidQp { posture, .. }, "wp") => {
                    *posture = parse_number(sname, "wp", value)?
                }
                (Strategy::TsidQp { torque, .. }, "wtau") => {
                    *torque = parse_number(sname, "wtau", value)?
                }
                (Strategy::TsidQp { kp, .. }, "kp") => *kp = parse_number(sname, "kp", value)?,
                (Strategy::TsidQp { kd, .. }, "kd") => {
                    *kd = Some(parse_number(sname, "kd", value)?)
                }
                _ => {
                    let expected = match strategy {
                        Strategy::NormSwitching { .. } => "`alpha`, `fallback`",
                        Strategy::DampedTorque { .. } => "`beta`",
                        Strategy::DampedNullSpace { .. } => "`gamma`",
                        Strategy::HysteresisSwitching { .. } => "`band`, `dwell`",
                        Strategy::BlendedSwitching { .. } => "`horizon`",
                        Strategy::TsidQp { .. } => "`wt`, `wp`, `wtau`, `kp`, `kd`",
                        _ => "no parameters",
                    };
                    return Err(ParameterError::UnknownParameter {
                        strategy: sname,
                        key: key.to_string(),
                        expected,
                    });
                }
            }
        }
        strategy.validate()?;
        Ok(strategy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_with_defaults() {
        for (s, name) in Strategy::all_default().iter().zip(Strategy::NAMES) {
            assert_eq!(s.name(), name);
            assert_eq!(name.parse::<Strategy>().unwrap(), *s);
            assert_eq!(s.to_string().parse::<Strategy>().unwrap(), *s);
        }
    }

    #[test]
    fn torque_qps_round_trip_and_validate() {
        for name in Strategy::QP_NAMES {
            let s = Strategy::from_name(name).unwrap();
            assert!(s.is_torque_qp());
            assert_eq!(s.name(), name);
            assert_eq!(s.to_string().parse::<Strategy>().unwrap(), s);
        }
        let s: Strategy = "tsid-qp:wt=2,wp=0.1,wtau=0,kp=4,kd=1".parse().unwrap();
        assert_eq!(
            s,
            Strategy::TsidQp {
                task: 2.0,
                posture: 0.1,
                torque: 0.0,
                kp: 4.0,
                kd: Some(1.0)
            }
        );
        assert_eq!(s.to_string().parse::<Strategy>().unwrap(), s);
        let e = "tsid-qp:wp=0,wtau=0".parse::<Strategy>().unwrap_err();
        assert!(
            matches!(e, ParameterError::OutOfRange { name: "wp", .. }),
            "{e}"
        );
        let e = "tsid-qp:kp=-1".parse::<Strategy>().unwrap_err();
        assert!(
            matches!(e, ParameterError::OutOfRange { name: "kp", .. }),
            "{e}"
        );
        let e = "stability-qp:x=1".parse::<Strategy>().unwrap_err();
        assert!(matches!(e, ParameterError::UnknownParameter { .. }), "{e}");
        assert!(!Strategy::StabilitySwitching.is_torque_qp());
    }

    #[test]
    fn switching_variants_round_trip_and_validate() {
        for name in Strategy::SWITCHING_VARIANT_NAMES {
            let s = Strategy::from_name(name).unwrap();
            assert_eq!(s.name(), name);
            assert_eq!(s.to_string().parse::<Strategy>().unwrap(), s);
        }
        assert_eq!(
            "hysteresis-switching:band=0.1,dwell=7"
                .parse::<Strategy>()
                .unwrap(),
            Strategy::HysteresisSwitching {
                band: 0.1,
                dwell: 7
            }
        );
        let e = "hysteresis-switching:band=2"
            .parse::<Strategy>()
            .unwrap_err();
        assert!(
            matches!(e, ParameterError::OutOfRange { name: "band", .. }),
            "{e}"
        );
        let e = "hysteresis-switching:dwell=-1"
            .parse::<Strategy>()
            .unwrap_err();
        assert!(
            matches!(e, ParameterError::BadValue { key: "dwell", .. }),
            "{e}"
        );
        let e = "blended-switching:horizon=0"
            .parse::<Strategy>()
            .unwrap_err();
        assert!(
            matches!(
                e,
                ParameterError::OutOfRange {
                    name: "horizon",
                    ..
                }
            ),
            "{e}"
        );
        let e = "blended-switching:band=1".parse::<Strategy>().unwrap_err();
        assert!(matches!(e, ParameterError::UnknownParameter { .. }), "{e}");
        let e = "no-such".parse::<Strategy>().unwrap_err();
        assert!(e.to_string().contains("blended-switching"), "{e}");
    }

    #[test]
    fn parameters_parse_and_validate() {
        let s: Strategy = "norm-switching:alpha=3.5,fallback=pseudoinverse"
            .parse()
            .unwrap();
        assert_eq!(
            s,
            Strategy::NormSwitching {
                alpha: 3.5,
                fallback: NormFallback::Pseudoinverse
            }
        );
        assert_eq!(
            "damped-torque:beta=1".parse::<Strategy>().unwrap(),
            Strategy::DampedTorque { beta: 1.0 }
        );
        let e = "damped-torque:beta=1.5".parse::<Strategy>().unwrap_err();
        assert!(
            matches!(e, ParameterError::OutOfRange { name: "beta", .. }),
            "{e}"
        );
        let e = "damped-null-space:gamma=-0.1"
            .parse::<Strategy>()
            .unwrap_err();
        assert!(
            matches!(e, ParameterError::OutOfRange { name: "gamma", .. }),
            "{e}"
        );
        let e = "norm-switching:alpha=0".parse::<Strategy>().unwrap_err();
        assert!(
            matches!(e, ParameterError::OutOfRange { name: "alpha", .. }),
            "{e}"
        );
        let e = "norm-switching:alpha=NaN".parse::<Strategy>().unwrap_err();
        assert!(
            matches!(e, ParameterError::OutOfRange { name: "alpha", .. }),
            "{e}"
        );
        let e = "norm-switching:alpha=x".parse::<Strategy>().unwrap_err();
        assert!(
            matches!(e, ParameterError::BadValue { key: "alpha", .. }),
            "{e}"
        );
        let e = "minimum-norm:beta=1".parse::<Strategy>().unwrap_err();
        assert!(matches!(e, ParameterError::UnknownParameter { .. }), "{e}");
        let e = "least-squares".parse::<Strategy>().unwrap_err();
        assert!(e.to_string().contains("stability-switching"), "{e}");
        assert!(
            Strategy::DampedNullSpace { gamma: f64::NAN }
                .validate()
                .is_err()
        );
        assert!(Strategy::damped_torque(0.0).is_ok() && Strategy::damped_torque(1.0).is_ok());
        assert!(Strategy::norm_switching(f64::INFINITY, NormFallback::default()).is_ok());
    }
}
