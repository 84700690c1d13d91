//! Errors of the resolution crate: bad parameters, bad inputs, failed factorisations.

/// A user-supplied parameter (strategy parameter, tolerance, damping, strategy name) is invalid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParameterError {
    /// A numeric parameter is outside its allowed range (or NaN).
    #[error("parameter `{name}` must be {expected}, found {found}")]
    OutOfRange {
        /// Parameter name as the API and the CLI spell it (`alpha`, `beta`, `gamma`, …).
        name: &'static str,
        /// The allowed range, in words (`> 0`, `in [0, 1]`, …).
        expected: &'static str,
        /// The value given.
        found: f64,
    },
    /// The strategy name is not one of the names the parser knows (`Strategy::NAMES` and
    /// `Strategy::SWITCHING_VARIANT_NAMES`, carried here so that this module needs nothing of
    /// the strategies').
    #[error(
        "unknown strategy `{found}`; expected one of {}, {}, {}",
        names.join(", "),
        variants.join(", "),
        qps.join(", ")
    )]
    UnknownStrategy {
        /// The name given.
        found: String,
        /// The paper's strategies' names.
        names: &'static [&'static str],
        /// The switching variants' names.
        variants: &'static [&'static str],
        /// The torque QPs' names.
        qps: &'static [&'static str],
    },
    /// A `key=value` pair names a parameter the strategy does not have.
    #[error("strategy `{strategy}` has no parameter `{key}` (expected {expected})")]
    UnknownParameter {
        /// The strategy's kebab-case name.
        strategy: &'static str,
        /// The key given.
        key: String,
        /// The keys the strategy accepts, in words.
        expected: &'static str,
    },
    /// A parameter value could not be parsed.
    #[error("strategy `{strategy}`: parameter `{key}`: cannot parse `{value}` ({expected})")]
    BadValue {
        /// The strategy's kebab-case name.
        strategy: &'static str,
        /// The parameter's key.
        key: &'static str,
        /// The text given.
        value: String,
        /// What was expected, in words.
        expected: &'static str,
    },
}

/// Resolving one instant failed: wrong sizes, non-finite numbers, or a failed factorisation.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ResolveError {
    /// An input has the wrong size for the workspace.
    #[error(
        "input `{input}`: expected {expected_rows}×{expected_cols}, found {found_rows}×{found_cols}"
    )]
    Shape {
        /// The input's name (`inertia`, `jacobian`, `nonlinear`, …).
        input: &'static str,
        /// Rows the workspace was sized for.
        expected_rows: usize,
        /// Columns the workspace was sized for (1 for a vector).
        expected_cols: usize,
        /// Rows found.
        found_rows: usize,
        /// Columns found (1 for a vector).
        found_cols: usize,
    },
    /// An input holds NaN or ±∞.
    #[error("input `{input}`: entry ({row}, {col}) is not finite ({value})")]
    NonFinite {
        /// The input's name.
        input: &'static str,
        /// Row of the entry (index for a vector).
        row: usize,
        /// Column of the entry (0 for a vector).
        col: usize,
        /// The value found.
        value: f64,
    },
    /// The inertia matrix M (or the weight W built from it) is not symmetric positive definite.
    #[error("matrix `{matrix}` is not positive definite (pivot {pivot} at column {column})")]
    NotPositiveDefinite {
        /// Which matrix: `inertia` (M) or `weight` (W of the damped squared-torque method).
        matrix: &'static str,
        /// Column whose Cholesky pivot was not positive.
        column: usize,
        /// The pivot found.
        pivot: f64,
    },
    /// faer's SVD did not converge.
    #[error("SVD of `{matrix}` did not converge")]
    SvdNoConvergence {
        /// Which matrix was being decomposed.
        matrix: &'static str,
    },
    /// The [`crate::InertiaOperator`] given to [`crate::OperatorResolver`] cannot do what the
    /// strategy needs (an articulated-body operator built without the solver of the
    /// damped-torque weight); resolve it with [`crate::Resolver`] and M, or give the operator
    /// that solver.
    #[error(
        "strategy `{strategy}` needs a solve the inertia operator does not provide (use the dense resolver, or an operator with the damped-torque weight)"
    )]
    NeedsInertiaMatrix {
        /// The strategy's kebab-case name.
        strategy: &'static str,
    },
    /// A torque QP ([`crate::Strategy::is_torque_qp`]) given to a resolver: it needs the
    /// state, the limits and the control period, which the controller has (rbd-control's
    /// `ResolvedAcceleration` with its torque QP).
    #[error(
        "strategy `{strategy}` is a torque QP: the controller solves it with the joint limits and the control period, not a resolver"
    )]
    NeedsController {
        /// The strategy's kebab-case name.
        strategy: &'static str,
    },
    /// A matrix that has full column rank in exact arithmetic (for an SPD inertia) lost it: a
    /// Householder pivot was exactly zero or not finite.
    #[error("matrix `{matrix}` is rank-deficient (a zero or non-finite Householder pivot)")]
    RankDeficient {
        /// Which matrix.
        matrix: &'static str,
    },
    /// A strategy parameter is invalid.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
}

/// Checks that `a` is `rows × cols` and finite.
pub(crate) fn check_matrix(
    input: &'static str,
    a: faer::MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<(), ResolveError> {
    if a.nrows() != rows || a.ncols() != cols {
        return Err(ResolveError::Shape {
            input,
            expected_rows: rows,
            expected_cols: cols,
            found_rows: a.nrows(),
            found_cols: a.ncols(),
        });
    }
    for j in 0..cols {
        for i in 0..rows {
            let value = a[(i, j)];
            if !value.is_finite() {
                return Err(ResolveError::NonFinite {
                    input,
                    row: i,
                    col: j,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Checks that `x` has length `len` and is finite.
pub(crate) fn check_vector(input: &'static str, x: &[f64], len: usize) -> Result<(), ResolveError> {
    if x.len() != len {
        return Err(ResolveError::Shape {
            input,
            expected_rows: len,
            expected_cols: 1,
            found_rows: x.len(),
            found_cols: 1,
        });
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ResolveError::NonFinite {
            input,
            row: i,
            col: 0,
            value: x[i],
        }),
        None => Ok(()),
    }
}
