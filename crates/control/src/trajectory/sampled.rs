//! A trajectory given as samples (a CSV file): t, then position, velocity and acceleration of
//! every coordinate, interpolated between samples by the quintic Hermite polynomial that
//! matches all three at both ends of each interval. The feed-forward ẋ_d, ẍ_d is therefore the
//! exact derivative of the interpolated x_d, and the file's velocities and accelerations are
//! met at the samples.

use super::hermite::{Knot, quintic};
use super::motion::Trajectory;

/// Samples `(t, [p, v, a] per coordinate)`, times strictly increasing from 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampled {
    dim: usize,
    times: Vec<f64>,
    /// Row-major: for sample k and coordinate i, `knots[k * dim + i]`.
    knots: Vec<Knot>,
}

/// A CSV of samples that cannot be read; the message names the line (1-based, the header
/// being line 1).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SampledError {
    /// No header line.
    #[error("the file is empty (expected a header and rows t, p, v, a, …)")]
    Empty,
    /// The header has the wrong number of columns.
    #[error(
        "line 1: expected {columns} columns (t, then p, v, a for each of the {dim} position rows \
         of the task), found {found}"
    )]
    Header {
        /// Columns expected, 1 + 3 · dim.
        columns: usize,
        /// Position rows of the task.
        dim: usize,
        /// Columns found.
        found: usize,
    },
    /// A value is not a number.
    #[error("line {line}: expected {columns} numbers")]
    NotNumbers {
        /// Line number.
        line: usize,
        /// Columns expected.
        columns: usize,
    },
    /// A row has the wrong number of values.
    #[error("line {line}: expected {columns} numbers, found {found}")]
    Count {
        /// Line number.
        line: usize,
        /// Columns expected.
        columns: usize,
        /// Values found.
        found: usize,
    },
    /// A value is infinite or NaN.
    #[error("line {line}: every value must be finite")]
    NotFinite {
        /// Line number.
        line: usize,
    },
    /// The first sample is not at t = 0.
    #[error("line {line}: the first time must be 0, found {t}")]
    FirstTime {
        /// Line number.
        line: usize,
        /// The time found, s.
        t: f64,
    },
    /// Times do not increase strictly.
    #[error("line {line}: times must increase strictly ({t} after {last})")]
    Times {
        /// Line number.
        line: usize,
        /// The time found, s.
        t: f64,
        /// The previous time, s.
        last: f64,
    },
    /// Fewer than two samples.
    #[error("expected at least two rows of samples")]
    TooFew,
}

impl Sampled {
    /// Reads CSV text: a header line, then rows `t, p₁, v₁, a₁, p₂, v₂, a₂, …` with `dim`
    /// coordinates (SI units); times strictly increasing, the first 0, at least two rows. The
    /// error names the line.
    pub fn from_csv(text: &str, dim: usize) -> Result<Self, SampledError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(SampledError::Empty);
        };
        let columns = 1 + 3 * dim;
        let found = header.split(',').count();
        if found != columns {
            return Err(SampledError::Header {
                columns,
                dim,
                found,
            });
        }
        let (mut times, mut knots) = (Vec::new(), Vec::new());
        for (index, line) in lines {
            let number = index + 1;
            let values: Vec<f64> = line
                .split(',')
                .map(|v| v.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| SampledError::NotNumbers {
                    line: number,
                    columns,
                })?;
            if values.len() != columns {
                return Err(SampledError::Count {
                    line: number,
                    columns,
                    found: values.len(),
                });
            }
            if values.iter().any(|v| !v.is_finite()) {
                return Err(SampledError::NotFinite { line: number });
            }
            let t = values[0];
            match times.last() {
                None if t != 0.0 => {
                    return Err(SampledError::FirstTime { line: number, t });
                }
                Some(&last) if t <= last => {
                    return Err(SampledError::Times {
                        line: number,
                        t,
                        last,
                    });
                }
                _ => {}
            }
            times.push(t);
            knots.extend(values[1..].chunks(3).map(|c| Knot {
                p: c[0],
                v: c[1],
                a: c[2],
            }));
        }
        if times.len() < 2 {
            return Err(SampledError::TooFew);
        }
        Ok(Self { dim, times, knots })
    }

    /// The first sample's positions.
    pub fn start(&self) -> Vec<f64> {
        self.knots[..self.dim].iter().map(|k| k.p).collect()
    }
}

impl Trajectory for Sampled {
    fn dim(&self) -> usize {
        self.dim
    }

    fn duration(&self) -> f64 {
        *self.times.last().unwrap()
    }

    fn sample(&self, t: f64, position: &mut [f64], velocity: &mut [f64], acceleration: &mut [f64]) {
        let last = self.times.len() - 1;
        if t >= self.times[last] {
            // after the samples: hold the last position at rest
            for (p, knot) in position.iter_mut().zip(&self.knots[last * self.dim..]) {
                *p = knot.p;
            }
            velocity.fill(0.0);
            acceleration.fill(0.0);
            return;
        }
        let t = t.max(0.0);
        // the interval [t_k, t_{k+1}) holding t
        let k = self.times.partition_point(|&s| s <= t).saturating_sub(1);
        let h = self.times[k + 1] - self.times[k];
        for i in 0..self.dim {
            let (k0, k1) = (
                self.knots[k * self.dim + i],
                self.knots[(k + 1) * self.dim + i],
            );
            let (p, v, a) = quintic(k0, k1, h, t - self.times[k]);
            position[i] = p;
            velocity[i] = v;
            acceleration[i] = a;
        }
    }
}
