//! Dynamic parameter identification of a 7-DOF arm (the KUKA iiwa) from simulated
//! measurements, with the joint-torque regressor: τ = Y(q, v, a) π.
//!
//! 1. Excite the arm along a periodic Fourier-series trajectory (5 harmonics of 0.1 Hz per joint,
//!    within ±1 rad of a mid posture), sampled at 100 Hz for 10 s; "measure" q, v, a and τ with
//!    Gaussian sensor noise (τ from the true model's RNEA).
//! 2. Find the base parameters: the columns of Y that are independent for every state (QR with
//!    column pivoting of a noise-free regressor stacked over random states; rank by the pivots),
//!    and the regrouping β = π_B + K π_D of the others onto them.
//! 3. Identify β by least squares on the stacked noisy regressor's base columns.
//! 4. Validate on a separate trajectory (other Fourier coefficients, noise-free torques): the RMS
//!    torque error of the identified model, and of the URDF's parameters each scaled by an
//!    independent seeded factor uniform in [0.8, 1.2] (a URDF that is 20 % wrong).
//! 5. Check the physical consistency of a full parameter vector with the identified base
//!    parameters (the unidentifiable directions taken from the scaled URDF): positive masses,
//!    positive semi-definite inertias about the centres of mass, triangle inequalities.
//!
//! `cargo run --release --example identification [URDF [NOISE_SCALE]]` (docs/identification.md;
//! NOISE_SCALE multiplies the sensor noise, 1 by default, 0 for exact measurements).

use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use rbd::core::nalgebra::{Matrix3, SymmetricEigen};
use rbd::core::{Data, Inertia, Model, dynamic_parameters, joint_torque_regressor, rnea};
use rbd_test_support::Rng;

/// Sample rate (Hz), duration (s), base frequency (Hz) and harmonics of the excitation.
const RATE: f64 = 100.0;
const DURATION: f64 = 10.0;
const BASE_HZ: f64 = 0.1;
const HARMONICS: usize = 5;
/// Sensor noise, standard deviations: q (rad), v (rad/s), a (rad/s²), τ (N·m).
const NOISE: [f64; 4] = [1e-4, 1e-3, 2e-2, 0.5];
/// A pivot of the structural QR below this fraction of the largest is a dependent column.
const RANK_TOLERANCE: f64 = 1e-8;

/// A periodic excitation: per joint q(t) = q₀ + Σₗ (aₗ sin(lωt) − bₗ cos(lωt)) / (lω) (so that
/// v(t) = Σ aₗ cos + bₗ sin), coefficients drawn so that |q − q₀| ≤ 1 rad.
struct Fourier {
    q0: Vec<f64>,
    a: Vec<[f64; HARMONICS]>,
    b: Vec<[f64; HARMONICS]>,
}

impl Fourier {
    fn draw(model: &Model, rng: &mut Rng) -> Fourier {
        let n = model.nv();
        let q0 = model
            .joints()
            .iter()
            .map(|j| 0.5 * (j.limits.lower + j.limits.upper))
            .collect();
        let w = 2.0 * std::f64::consts::PI * BASE_HZ;
        let mut coefficients = || {
            let mut c = [0.0; HARMONICS];
            for (l, x) in c.iter_mut().enumerate() {
                *x = rng.uniform(-1.0, 1.0);
                // a harmonic's amplitude in q is |c| / (l ω): keep the sum of amplitudes ≤ ~1
                *x *= w * (l + 1) as f64 / (2.0 * HARMONICS as f64).sqrt();
            }
            c
        };
        let (a, b) = (0..n).map(|_| (coefficients(), coefficients())).unzip();
        Fourier { q0, a, b }
    }

    /// (q, v, a) at time t.
    fn state(&self, t: f64) -> [Vec<f64>; 3] {
        let w = 2.0 * std::f64::consts::PI * BASE_HZ;
        let n = self.q0.len();
        let (mut q, mut v, mut a) = (self.q0.clone(), vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            for l in 0..HARMONICS {
                let lw = w * (l + 1) as f64;
                let (s, c) = (lw * t).sin_cos();
                let (aj, bj) = (self.a[j][l], self.b[j][l]);
                q[j] += (aj * s - bj * c) / lw;
                v[j] += aj * c + bj * s;
                a[j] += lw * (-aj * s + bj * c);
            }
        }
        [q, v, a]
    }
}

/// A standard normal draw (Box–Muller).
fn gaussian(rng: &mut Rng) -> f64 {
    let u: f64 = rng.unit().max(1e-300);
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * rng.unit()).cos()
}

/// The regressor stacked over `states` (rows: state-major, nv per state) and the torques.
fn stack(
    model: &Model,
    data: &mut Data,
    states: &[[Vec<f64>; 3]],
    tau: &[Vec<f64>],
) -> (Mat<f64>, Mat<f64>) {
    let (n, p) = (model.nv(), 10 * (model.nbodies() - 1));
    let mut w = Mat::zeros(states.len() * n, p);
    let mut t = Mat::zeros(states.len() * n, 1);
    for (s, ([q, v, a], tau)) in states.iter().zip(tau).enumerate() {
        let y = joint_torque_regressor(model, data, q, v, a);
        for r in 0..n {
            for c in 0..p {
                w[(s * n + r, c)] = y[(r, c)];
            }
            t[(s * n + r, 0)] = tau[r];
        }
    }
    (w, t)
}

/// The base columns of the regressor and the regrouping K (β = π_B + K π_D): a column-pivoted QR
/// of a noise-free regressor over random states; the first r pivots, r counted by the pivots.
fn base_columns(
    model: &Model,
    data: &mut Data,
    rng: &mut Rng,
) -> (Vec<usize>, Vec<usize>, Mat<f64>) {
    let n = model.nv();
    let states: Vec<[Vec<f64>; 3]> = (0..100)
        .map(|_| {
            let q = model
                .joints()
                .iter()
                .map(|j| rng.uniform(j.limits.lower, j.limits.upper))
                .collect();
            let mut draw = || (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect::<Vec<_>>();
            [q, draw(), draw()]
        })
        .collect();
    let zeros = vec![vec![0.0; n]; states.len()];
    let (w, _) = stack(model, data, &states, &zeros);
    let qr = w.col_piv_qr();
    let r = qr.thin_R();
    let pivots = qr.P().arrays().0.to_vec();
    let largest = r[(0, 0)].abs();
    let rank = (0..r.ncols().min(r.nrows()))
        .take_while(|&k| r[(k, k)].abs() > RANK_TOLERANCE * largest)
        .count();
    let (base, dependent) = (pivots[..rank].to_vec(), pivots[rank..].to_vec());
    // W_D = W_B K: K = R₁₁⁻¹ R₁₂ (back substitution)
    let mut k = Mat::zeros(rank, dependent.len());
    for c in 0..dependent.len() {
        for i in (0..rank).rev() {
            let mut x = r[(i, rank + c)];
            for j in i + 1..rank {
                x -= r[(i, j)] * k[(j, c)];
            }
            k[(i, c)] = x / r[(i, i)];
        }
    }
    (base, dependent, k)
}

fn columns(w: &Mat<f64>, cols: &[usize]) -> Mat<f64> {
    Mat::from_fn(w.nrows(), cols.len(), |i, j| w[(i, cols[j])])
}

fn rms(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let n = a.nrows();
    ((0..n).map(|i| (a[(i, 0)] - b[(i, 0)]).powi(2)).sum::<f64>() / n as f64).sqrt()
}

/// Why a body's ten parameters are not those of a rigid body, if they are not.
fn inconsistency(p: &[f64]) -> Option<String> {
    let mut ten = [0.0; 10];
    ten.copy_from_slice(p);
    let inertia = Inertia::from_dynamic_parameters(&ten);
    if inertia.mass <= 0.0 {
        return Some(format!("mass {:.4} kg ≤ 0", inertia.mass));
    }
    let about_com: Matrix3<f64> = inertia.inertia_about_com();
    let mut moments = SymmetricEigen::new(about_com).eigenvalues;
    moments.as_mut_slice().sort_by(f64::total_cmp);
    if moments[0] < 0.0 {
        return Some(format!(
            "inertia about the CoM not positive semi-definite (moment {:.2e})",
            moments[0]
        ));
    }
    if moments[0] + moments[1] < moments[2] {
        return Some(format!(
            "triangle inequality: {:.2e} + {:.2e} < {:.2e}",
            moments[0], moments[1], moments[2]
        ));
    }
    None
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| format!("{}/robots/iiwa.urdf", env!("CARGO_MANIFEST_DIR")));
    let model = Model::from_urdf_file(&path).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(1);
    });
    // the sensor noise, as a multiple of NOISE (0: exact measurements)
    let noise_scale: f64 = match std::env::args().nth(2).map(|s| s.parse()) {
        None => 1.0,
        Some(Ok(x)) if x >= 0.0 => x,
        Some(_) => {
            eprintln!("error: NOISE_SCALE: expected a number ≥ 0");
            std::process::exit(1);
        }
    };
    let noise = NOISE.map(|x| x * noise_scale);
    let mut data = Data::new(&model);
    let n = model.nv();
    let mut rng = Rng::new(20261224);
    let mut truth = vec![0.0; 10 * (model.nbodies() - 1)];
    dynamic_parameters(&model, &mut truth);
    println!(
        "{} ({} DOF): {} inertial parameters",
        model.name(),
        n,
        truth.len()
    );

    // 2. base parameters
    let (base, dependent, k) = base_columns(&model, &mut data, &mut rng);
    println!(
        "base parameters: {} ({} columns regrouped or unidentifiable)",
        base.len(),
        dependent.len()
    );

    // 1. the excitation, measured with noise
    let samples = (RATE * DURATION) as usize;
    let excitation = Fourier::draw(&model, &mut rng);
    let mut measured = Vec::with_capacity(samples);
    let mut torques = Vec::with_capacity(samples);
    for s in 0..samples {
        let state = excitation.state(s as f64 / RATE);
        let tau: Vec<f64> = rnea(&model, &mut data, &state[0], &state[1], &state[2])
            .iter()
            .map(|t| t + noise[3] * gaussian(&mut rng))
            .collect();
        let noisy = std::array::from_fn(|k| {
            state[k]
                .iter()
                .map(|x| x + noise[k] * gaussian(&mut rng))
                .collect()
        });
        measured.push(noisy);
        torques.push(tau);
    }

    // 3. least squares on the base columns
    let (w, tau) = stack(&model, &mut data, &measured, &torques);
    let w_base = columns(&w, &base);
    let beta = w_base.qr().solve_lstsq(&tau);
    let singular = w_base.singular_values().expect("SVD converges");
    let condition = singular[0] / singular[singular.len() - 1];
    let true_beta: Vec<f64> = (0..base.len())
        .map(|i| {
            truth[base[i]]
                + (0..dependent.len())
                    .map(|c| k[(i, c)] * truth[dependent[c]])
                    .sum::<f64>()
        })
        .collect();
    let norm = |x: &mut dyn Iterator<Item = f64>| x.map(|x| x * x).sum::<f64>().sqrt();
    let error = norm(&mut (0..base.len()).map(|i| beta[(i, 0)] - true_beta[i]));
    let relative = error / norm(&mut true_beta.iter().copied());
    println!(
        "identification: {samples} samples, condition number of the base regressor {condition:.0}"
    );
    println!("  |β̂ − β| / |β| = {relative:.2e} (the base parameters against the true model's)");

    // 4. validation on another trajectory, noise-free torques of the true model
    let validation = Fourier::draw(&model, &mut rng);
    let states: Vec<[Vec<f64>; 3]> = (0..samples)
        .map(|s| validation.state(s as f64 / RATE))
        .collect();
    let true_tau: Vec<Vec<f64>> = states
        .iter()
        .map(|[q, v, a]| rnea(&model, &mut data, q, v, a).to_vec())
        .collect();
    let (w_val, tau_val) = stack(&model, &mut data, &states, &true_tau);
    let predicted = columns(&w_val, &base) * &beta;
    let scaled: Vec<f64> = truth.iter().map(|p| p * rng.uniform(0.8, 1.2)).collect();
    let scaled_prediction = &w_val * Mat::from_fn(scaled.len(), 1, |i, _| scaled[i]);
    let spread = rms(&tau_val, &Mat::zeros(tau_val.nrows(), 1));
    println!("validation: RMS torque {spread:.3} N·m over {samples} samples");
    println!(
        "  identified model: RMS error {:.4} N·m",
        rms(&predicted, &tau_val)
    );
    println!(
        "  URDF × U[0.8, 1.2] per parameter: RMS error {:.4} N·m",
        rms(&scaled_prediction, &tau_val)
    );

    // 5. physical consistency: the identified base parameters, the rest from the scaled URDF
    let mut full = scaled.clone();
    for (i, &b) in base.iter().enumerate() {
        full[b] = beta[(i, 0)]
            - (0..dependent.len())
                .map(|c| k[(i, c)] * scaled[dependent[c]])
                .sum::<f64>();
    }
    let mut failures = 0;
    for (body, p) in full.chunks_exact(10).enumerate() {
        if let Some(why) = inconsistency(p) {
            failures += 1;
            println!(
                "  body {} ({}): not physically consistent: {why}",
                body + 1,
                model.joints()[body].child_link
            );
        }
    }
    if failures == 0 {
        println!("physical consistency: every body's parameters are those of a rigid body");
    } else {
        println!(
            "physical consistency: {failures} bodies fail (see docs/identification.md: constrain the \
             least squares to physical parameters, or regularise towards the URDF)"
        );
    }
}
