//! Every buffer the algorithms write, sized once from a [`Model`].

use faer::Mat;
use nalgebra::{Matrix6, Vector3, Vector6};

use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Pose};

/// Work and result buffers for one [`Model`]. Create once with [`Data::new`]; the algorithms
/// then write into it and never allocate. Per-body vectors are indexed by body (entry 0 is the
/// fixed base), joint-space vectors by DOF.
#[derive(Clone, Debug)]
pub struct Data {
    /// sin of each position coordinate at the last joint-pose update, length nq (computed for
    /// every coordinate in one vectorised pass; the joints that are not rotations ignore it,
    /// and a free flyer's seven coordinates may be skipped).
    pub joint_sin: Vec<f64>,
    /// cos of each position coordinate at the last joint-pose update, length nq.
    pub joint_cos: Vec<f64>,
    /// `parent_M_body` at the current q: placement of each body in its parent's frame.
    pub joint_poses: Vec<Pose>,
    /// `world_M_body`: placement of each body in the world frame.
    pub placements: Vec<Pose>,
    /// Spatial velocity of each body, in its own frame (m/s, rad/s).
    pub velocities: Vec<Motion>,
    /// Spatial acceleration of each body in its own frame, without gravity (m/s², rad/s²).
    /// Written by [`crate::forward_kinematics_acceleration`].
    pub accelerations: Vec<Motion>,
    /// Spatial acceleration of each body with the gravity offset (base accelerating at −g),
    /// as RNEA and ABA use it.
    pub accelerations_gravity: Vec<Motion>,
    /// Net spatial force transmitted to each body through its joint, body frame (N, N·m).
    pub forces: Vec<Force>,
    /// Joint torques/forces from [`crate::rnea()`], N·m or N.
    pub tau: Vec<f64>,
    /// Nonlinear effects C(q, q̇) q̇ + g(q) from [`crate::nonlinear_effects`].
    pub nle: Vec<f64>,
    /// Gravity torques g(q) from [`crate::gravity_torque`].
    pub gravity_torque: Vec<f64>,
    /// Joint-space inertia matrix M(q) from [`crate::crba()`] (full and symmetric), kg·m².
    pub mass_matrix: Mat<f64>,
    /// Composite rigid-body inertias from [`crate::crba()`]: each subtree's inertia in its root
    /// body's frame.
    pub composite_inertias: Vec<Inertia>,
    /// Joint accelerations from [`crate::aba()`] or [`crate::forward_dynamics_cholesky`].
    pub ddq: Vec<f64>,
    /// Articulated-body inertias, 6×6 in `[linear; angular]` order, body frames.
    pub articulated_inertias: Vec<Matrix6<f64>>,
    /// Articulated bias forces, `[linear; angular]`, body frames.
    pub bias_forces: Vec<Vector6<f64>>,
    /// ABA: `U = IA S` per body.
    pub aba_u: Vec<Vector6<f64>>,
    /// ABA: `D = Sᵀ IA S` per body.
    pub aba_d: Vec<f64>,
    /// ABA: `u = τ − Sᵀ pA` per body.
    pub aba_torque: Vec<f64>,
    /// ABA: a pivot `D = Sᵀ Iᴬ S` at or below this is round-off, not inertia (the bodies below
    /// the joint have none along its motion): 64 ε times the largest diagonal entry of any
    /// body's spatial inertia (kg or kg·m²), far below any physical pivot of the model.
    pub aba_singular_pivot: f64,
    /// ABA, per body whose joint has several coordinates (a joint block, nv > 1; the entries
    /// of one-coordinate joints are unused, they keep `aba_u`, `aba_d`): `U = Iᴬ S`, 6 × nv in
    /// the first nv columns (see [`crate::joint_block`]).
    pub aba_block_u: Vec<Matrix6<f64>>,
    /// ABA, per joint block: `D⁻¹ = (Sᵀ Iᴬ S + diag(armature))⁻¹`, nv × nv in the leading
    /// block, zero elsewhere.
    pub aba_block_inverse: Vec<Matrix6<f64>>,
    /// ABA, per joint block: `u = τ − Sᵀ pᴬ`, nv entries then zeros.
    pub aba_block_torque: Vec<Vector6<f64>>,
    /// ABA: velocity-product acceleration `v × S q̇` per body.
    pub aba_bias_accelerations: Vec<Motion>,
    /// Lower Cholesky factor of M from [`crate::forward_dynamics_cholesky`].
    pub mass_cholesky: Mat<f64>,
    /// Coriolis matrix C(q, q̇) from [`crate::coriolis_matrix`], with Ṁ − 2C skew-symmetric.
    pub coriolis: Mat<f64>,
    /// Column of the motion subspace of each DOF in world coordinates, length nv (scratch of
    /// `coriolis_matrix` and `joint_torque_regressor`).
    pub world_subspaces: Vec<Motion>,
    /// Spatial velocity of each body in world coordinates (scratch of `coriolis_matrix` and
    /// `centroidal_momentum_matrix_dot`).
    pub world_velocities: Vec<Motion>,
    /// Per-DOF force scratch, length nv (of `coriolis_matrix`).
    pub scratch_forces: Vec<Force>,
    /// M(q)⁻¹ from [`crate::minverse()`] (full and symmetric), 1/(kg·m²).
    pub minv: Mat<f64>,
    /// `minverse`: each body's articulated inertia in world coordinates (6×6,
    /// `[linear; angular]`, about the world origin).
    pub minv_inertias: Vec<Matrix6<f64>>,
    /// `minverse`: each velocity coordinate's motion-subspace column in world coordinates
    /// (length nv).
    pub minv_subspaces: Vec<Vector6<f64>>,
    /// `minverse`: `U = Iᴬ S` of each velocity coordinate, world coordinates (length nv).
    pub minv_u: Vec<Vector6<f64>>,
    /// `minverse`: `D⁻¹` of each body's joint (its nvⱼ × nvⱼ top-left block).
    pub minv_pivots: Vec<Matrix6<f64>>,
    /// `minverse`: per body, 6 × nv columns (entry `body * nv + column`): the forces its
    /// subtree's unit torques exert on it (backward pass), then its accelerations (forward).
    pub minv_forces: Vec<Vector6<f64>>,
    /// `minverse`: per body, one past the last velocity coordinate of its subtree (its joint's
    /// and every descendant's; contiguous in the model's depth-first order).
    pub minv_subtree_end: Vec<usize>,
    // --- centre of mass, centroidal momentum, regressor ---
    /// Centre of mass of the moving bodies, world frame, m (from every algorithm of
    /// [`center_of_mass`](mod@crate::center_of_mass) and [`centroidal`](mod@crate::centroidal)).
    pub com: Vector3<f64>,
    /// Velocity of the centre of mass, world frame, m/s (from [`crate::center_of_mass_motion`]).
    pub com_velocity: Vector3<f64>,
    /// Acceleration of the centre of mass, world frame, gravity not included, m/s² (from
    /// [`crate::center_of_mass_motion`]).
    pub com_acceleration: Vector3<f64>,
    /// CoM Jacobian `∂c/∂v`, 3 × nv, world axes, m (per rad or per m), from
    /// [`crate::center_of_mass_jacobian`]: `com_velocity = com_jacobian · v`.
    pub com_jacobian: Mat<f64>,
    /// Mass of the subtree each body roots (the body and every body below it), kg; scratch of
    /// the centre-of-mass algorithms.
    pub subtree_masses: Vec<f64>,
    /// First mass moment `Σ m c` of the subtree each body roots, world frame, kg·m; scratch of
    /// the centre-of-mass algorithms.
    pub subtree_first_moments: Vec<Vector3<f64>>,
    /// Centroidal momentum h_g = `[linear (kg·m/s); angular about the CoM (kg·m²/s)]`, world
    /// axes (from [`crate::centroidal_momentum`], [`crate::centroidal_momentum_matrix`]).
    pub centroidal_momentum: Vector6<f64>,
    /// Centroidal momentum matrix A_g, 6 × nv (linear rows first, about the CoM, world axes;
    /// Pinocchio's `ccrba`): h_g = A_g v. From [`crate::centroidal_momentum_matrix`].
    pub centroidal_matrix: Mat<f64>,
    /// Its time derivative Ȧ_g, 6 × nv (Pinocchio's `dccrba`): ḣ_g = A_g a + Ȧ_g v. From
    /// [`crate::centroidal_momentum_matrix_dot`].
    pub centroidal_matrix_dot: Mat<f64>,
    /// Composite inertia of the subtree each body roots, world frame (about the world origin);
    /// scratch of the centroidal algorithms.
    pub world_composite_inertias: Vec<Inertia>,
    /// Time derivative of [`world_composite_inertias`](Self::world_composite_inertias) (a
    /// massless inertia: mass rate 0); scratch of [`crate::centroidal_momentum_matrix_dot`].
    pub world_composite_inertia_rates: Vec<Inertia>,
    /// Joint-torque regressor Y(q, v, a), nv × 10·(nbodies − 1), from
    /// [`crate::joint_torque_regressor`]: columns `10 (i − 1)..10 i` belong to body `i`
    /// (see [`crate::regressor`](mod@crate::regressor) for the parameters and their frame).
    pub regressor: Mat<f64>,
    // --- analytical derivatives of the dynamics (crate::rnea_derivatives, crate::aba_derivatives) ---
    /// ∂τ/∂q, nv × nv (row r = τ_r, column c = coordinate c of the tangent space), N·m per rad
    /// or per m, from [`crate::rnea_derivatives()`] (∂g/∂q from [`crate::gravity_derivatives`],
    /// the static torque's from [`crate::static_torque_derivatives`]).
    pub dtau_dq: Mat<f64>,
    /// ∂τ/∂v, nv × nv (row r = τ_r, column c = v_c), from [`crate::rnea_derivatives()`].
    pub dtau_dv: Mat<f64>,
    /// ∂q̈/∂q, nv × nv (row r = q̈_r, column c = coordinate c of the tangent space), from
    /// [`crate::aba_derivatives()`]; ∂q̈/∂τ = M⁻¹ is `minv`.
    pub ddq_dq: Mat<f64>,
    /// ∂q̈/∂v, nv × nv (row r = q̈_r, column c = v_c), from [`crate::aba_derivatives()`].
    pub ddq_dv: Mat<f64>,
    /// Derivatives: each body's spatial velocity in world coordinates (about the world
    /// origin), m/s and rad/s (Pinocchio's `ov`).
    pub derivative_velocities: Vec<Motion>,
    /// Derivatives: each body's spatial acceleration in world coordinates with the gravity
    /// offset (the base accelerating at −g; Pinocchio's `oa_gf`), m/s² and rad/s².
    pub derivative_accelerations: Vec<Motion>,
    /// Derivatives: after the backward pass, the composite inertia of each body's subtree in
    /// world coordinates (Pinocchio's `oYcrb`).
    pub derivative_inertias: Vec<Inertia>,
    /// Derivatives: after the backward pass, the subtree's `Ẏ` (world coordinates; Pinocchio's
    /// `doYcrb`, see [`crate::rnea_derivatives::InertiaRate`]).
    pub derivative_inertia_rates: Vec<crate::rnea_derivatives::InertiaRate>,
    /// Derivatives: after the backward pass, the net force the joint of each body transmits,
    /// world coordinates (N, N·m about the world origin; Pinocchio's `of`).
    pub derivative_forces: Vec<Force>,
    /// Derivatives: column c of the spatial (World) Jacobian, length nv (Pinocchio's `J`).
    pub derivative_j: Vec<Motion>,
    /// Derivatives: its time derivative `v_i × J_c`, length nv (Pinocchio's `dJ`).
    pub derivative_dj: Vec<Motion>,
    /// Derivatives: `v_λ × J_c`, the world velocities' residual derivative w.r.t. q_c, length
    /// nv (Pinocchio's `dVdq`).
    pub derivative_dvdq: Vec<Motion>,
    /// Derivatives: the world accelerations' residual derivative w.r.t. q_c, without gravity
    /// after the call (Pinocchio's `dAdq`), length nv.
    pub derivative_dadq: Vec<Motion>,
    /// Derivatives: the world accelerations' derivative w.r.t. v_c (Pinocchio's `dAdv`).
    pub derivative_dadv: Vec<Motion>,
    /// Derivatives: ∂F/∂q_c of the subtree force of column c's joint (Pinocchio's `dFdq`).
    pub derivative_dfdq: Vec<Force>,
    /// Derivatives: ∂F/∂v_c (Pinocchio's `dFdv`).
    pub derivative_dfdv: Vec<Force>,
    /// Derivatives: ∂F/∂a_c = Y J_c (Pinocchio's `dFda`).
    pub derivative_dfda: Vec<Force>,
    /// Derivatives: `Ẏᵀ J_c` of column c's subtree (Pinocchio's `dYtJ`).
    pub derivative_dytj: Vec<Force>,
}

impl Data {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Data {
        let nb = model.nbodies();
        let nv = model.nv();
        let nq = model.nq();
        Data {
            joint_sin: vec![0.0; nq],
            joint_cos: vec![0.0; nq],
            joint_poses: vec![Pose::IDENTITY; nb],
            placements: vec![Pose::IDENTITY; nb],
            velocities: vec![Motion::ZERO; nb],
            accelerations: vec![Motion::ZERO; nb],
            accelerations_gravity: vec![Motion::ZERO; nb],
            forces: vec![Force::ZERO; nb],
            tau: vec![0.0; nv],
            nle: vec![0.0; nv],
            gravity_torque: vec![0.0; nv],
            mass_matrix: Mat::zeros(nv, nv),
            composite_inertias: vec![Inertia::ZERO; nb],
            ddq: vec![0.0; nv],
            articulated_inertias: vec![Matrix6::zeros(); nb],
            bias_forces: vec![Vector6::zeros(); nb],
            aba_u: vec![Vector6::zeros(); nb],
            aba_d: vec![0.0; nb],
            aba_torque: vec![0.0; nb],
            aba_singular_pivot: singular_pivot(model),
            aba_block_u: vec![Matrix6::zeros(); nb],
            aba_block_inverse: vec![Matrix6::zeros(); nb],
            aba_block_torque: vec![Vector6::zeros(); nb],
            aba_bias_accelerations: vec![Motion::ZERO; nb],
            mass_cholesky: Mat::zeros(nv, nv),
            coriolis: Mat::zeros(nv, nv),
            world_subspaces: vec![Motion::ZERO; nv],
            world_velocities: vec![Motion::ZERO; nb],
            scratch_forces: vec![Force::ZERO; nv],
            minv: Mat::zeros(nv, nv),
            minv_inertias: vec![Matrix6::zeros(); nb],
            minv_subspaces: vec![Vector6::zeros(); nv],
            minv_u: vec![Vector6::zeros(); nv],
            minv_pivots: vec![Matrix6::zeros(); nb],
            minv_forces: vec![Vector6::zeros(); nb * nv],
            minv_subtree_end: subtree_ends(model),
            com: Vector3::zeros(),
            com_velocity: Vector3::zeros(),
            com_acceleration: Vector3::zeros(),
            com_jacobian: Mat::zeros(3, nv),
            subtree_masses: vec![0.0; nb],
            subtree_first_moments: vec![Vector3::zeros(); nb],
            centroidal_momentum: Vector6::zeros(),
            centroidal_matrix: Mat::zeros(6, nv),
            centroidal_matrix_dot: Mat::zeros(6, nv),
            world_composite_inertias: vec![Inertia::ZERO; nb],
            world_composite_inertia_rates: vec![Inertia::ZERO; nb],
            regressor: Mat::zeros(
                nv,
                crate::regressor::PARAMETERS_PER_BODY * nb.saturating_sub(1),
            ),
            dtau_dq: Mat::zeros(nv, nv),
            dtau_dv: Mat::zeros(nv, nv),
            ddq_dq: Mat::zeros(nv, nv),
            ddq_dv: Mat::zeros(nv, nv),
            derivative_velocities: vec![Motion::ZERO; nb],
            derivative_accelerations: vec![Motion::ZERO; nb],
            derivative_inertias: vec![Inertia::ZERO; nb],
            derivative_inertia_rates: vec![crate::rnea_derivatives::InertiaRate::ZERO; nb],
            derivative_forces: vec![Force::ZERO; nb],
            derivative_j: vec![Motion::ZERO; nv],
            derivative_dj: vec![Motion::ZERO; nv],
            derivative_dvdq: vec![Motion::ZERO; nv],
            derivative_dadq: vec![Motion::ZERO; nv],
            derivative_dadv: vec![Motion::ZERO; nv],
            derivative_dfdq: vec![Force::ZERO; nv],
            derivative_dfdv: vec![Force::ZERO; nv],
            derivative_dfda: vec![Force::ZERO; nv],
            derivative_dytj: vec![Force::ZERO; nv],
        }
    }

    /// Whether this `Data` was sized for `model`: as many bodies, position coordinates and
    /// degrees of freedom (the check Pinocchio calls `model.check(data)`). Every algorithm
    /// asserts it.
    pub fn fits(&self, model: &Model) -> bool {
        self.placements.len() == model.nbodies()
            && self.joint_sin.len() == model.nq()
            && self.tau.len() == model.nv()
            && self.mass_matrix.nrows() == model.nv()
    }
}

/// The input contract of every public algorithm: `data` was built for `model`, `q` (if given)
/// has one entry per position coordinate ([`Model::nq`]) and each other joint-space input one
/// per degree of freedom ([`Model::nv`]). A violation is a programming error
/// (user input is checked before it reaches an algorithm, e.g. by [`Model::check_vector`]), so
/// it panics, in release builds too, with a message naming the algorithm and the input; it
/// never reads or writes past a buffer and never truncates an input silently. The checks are
/// a few integer comparisons per call.
#[track_caller]
#[inline]
pub(crate) fn check_inputs(
    algorithm: &str,
    model: &Model,
    data: &Data,
    q: Option<&[f64]>,
    inputs: &[(&str, &[f64])],
) {
    if !data.fits(model) {
        data_mismatch(algorithm, model, data);
    }
    if let Some(q) = q
        && q.len() != model.nq()
    {
        length_mismatch(algorithm, model, "q", q.len(), model.nq());
    }
    for (name, x) in inputs {
        if x.len() != model.nv() {
            length_mismatch(algorithm, model, name, x.len(), model.nv());
        }
    }
}

#[cold]
#[inline(never)]
#[track_caller]
fn data_mismatch(algorithm: &str, model: &Model, data: &Data) -> ! {
    panic!(
        "{algorithm}: this Data was built for a model with {} bodies and {} DOF; model '{}' has {} bodies and {} DOF (create it with Data::new(&model))",
        data.placements.len(),
        data.tau.len(),
        model.name(),
        model.nbodies(),
        model.nv()
    )
}

#[cold]
#[inline(never)]
#[track_caller]
fn length_mismatch(algorithm: &str, model: &Model, name: &str, found: usize, expected: usize) -> ! {
    panic!(
        "{algorithm}: `{name}` has {found} entries, expected {expected}; model '{}' has {} DOF and {} position coordinates (in Model::joint_names order)",
        model.name(),
        model.nv(),
        model.nq()
    )
}

/// Per body, one past the last velocity coordinate of its subtree: its own joint's coordinates,
/// then every descendant's (leaves first, so each child has its final value when it is read).
fn subtree_ends(model: &Model) -> Vec<usize> {
    let mut ends = vec![0; model.nbodies()];
    refresh_subtree_ends(model, &mut ends);
    ends
}

/// [`subtree_ends`] into `ends` (length nbodies), recomputed from `model` by the algorithms
/// that read it: a `Data` passes [`Data::fits`] for any model of the same sizes, so a table
/// of the tree's shape kept from the model it was built for would be stale for another. O(n),
/// allocation-free.
pub(crate) fn refresh_subtree_ends(model: &Model, ends: &mut [usize]) {
    ends.fill(0);
    for i in model.bodies().rev() {
        let own = model.idx_v(i) + model.joint_kind(i).nv();
        ends[i] = ends[i].max(own);
        let parent = model.parent(i);
        ends[parent] = ends[parent].max(ends[i]);
    }
}

/// A pivot `D = Sᵀ Iᴬ S` at or below this fraction of the largest diagonal entry of any body's
/// spatial inertia is round-off, not inertia: the bodies below the joint have none along its
/// motion. 64 ε, far below any physical ratio (a 1 g, 1 mm sphere beside a 1000 kg body is
/// 1e-13); a point mass on a revolute axis gives ~1e-30.
const SINGULAR_PIVOT: f64 = 64.0 * f64::EPSILON;

/// [`SINGULAR_PIVOT`] times the model's inertia scale, computed once by [`Data::new`] (so ABA's
/// test costs one comparison per body).
pub(crate) fn singular_pivot(model: &Model) -> f64 {
    let scale = model
        .bodies()
        .map(|i| {
            let inertia = &model.inertias[i];
            let rotational = inertia.rotational.diagonal().max();
            inertia.mass.max(rotational)
        })
        .fold(0.0, f64::max);
    SINGULAR_PIVOT * scale
}
