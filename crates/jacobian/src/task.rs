//! A Cartesian task on one frame: a chosen subset of the six
//! [`ReferenceFrame::LocalWorldAligned`] rows `[vx, vy, vz, ωx, ωy, ωz]` (world axes, frame
//! origin). It gives the m×n task Jacobian J, the task bias acceleration J̇q̇, the task velocity
//! and position — everything `ẍ = J q̈ + J̇ q̇` (paper Eq. 1) and a resolved-acceleration
//! controller need. All buffers are sized by the constructor; the per-step methods allocate
//! nothing.
//!
//! **Position of an orientation row.** An orientation has no coordinates that can be
//! subtracted, so [`Task::position`] refuses a task with an angular row
//! ([`JacobianError::OrientationHasNoPosition`]). For such tasks use [`Task::pose_error`]: its
//! angular rows are the rotation vector `log(R_target Rᵀ)` (world axes, rad), which is zero
//! exactly when the orientation is on target and whose rate is `ω_target − ω` to first order,
//! so it can stand in for `e = x_d − x` in `K_p e` for the angular rows.
//!
//! **Partial orientation rows.** One or two angular rows have a position-level error only where
//! the frame can turn about nothing else: a component of `log(R_target Rᵀ)` is not the integral
//! of the matching ω component when the frame also turns about other axes, so a controller
//! using it would not get the error dynamics it was designed for (the error drifts after the
//! motion ends). [`Task::pose_error`] therefore accepts angular rows only as all three (full
//! orientation) or as the single row about an axis that every revolute joint moving the frame
//! shares (a planar arm's `rz`), and refuses the rest with
//! [`JacobianError::PartialOrientation`]. The Jacobian, bias and velocity of such rows are
//! well-defined and stay available.
//!
//! **Pointing rows.** [`Task::with_pointing`] appends the two rows of a [`Pointing`] objective
//! (a tool axis along a world direction, see [`crate::pointing`]) after the selected rows: their
//! position is the pointing chart `x` ([`Pointing::coordinates`]), their error `−x` (the target
//! is always the direction itself), their Jacobian, bias and velocity those of `x`.

use faer::{Mat, MatRef};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use rbd_core::spatial::Pose;
use rbd_core::{Data, Model, frame_placement};

use crate::bias_acceleration::frame_bias_acceleration;
use crate::error::JacobianError;
use crate::jacobian::{ReferenceFrame, checked_frame, frame_id, frame_jacobian};
use crate::jacobian_derivative::FrameTwist;
use crate::pointing::Pointing;
pub use crate::task_row::TaskRow;

/// A task on one frame selecting m of the six local-world-aligned rows; owns its workspace.
#[derive(Clone, Debug)]
pub struct Task {
    frame: usize,
    frame_name: String,
    rows: Vec<TaskRow>,
    full_jacobian: Mat<f64>,
    jacobian: Mat<f64>,
    bias: Vec<f64>,
    velocity: Vec<f64>,
    position: Vec<f64>,
    error: Vec<f64>,
    /// Whether [`Task::pose_error`] is defined for these rows (see the module docs).
    orientation_error_defined: bool,
    /// Two pointing rows after `rows`, if any.
    pointing: Option<Pointing>,
}

impl Task {
    /// A task on the frame (URDF link) `frame` selecting `rows`, in the given order
    /// (m = `rows.len()`, 1…6, no repeats).
    pub fn new(model: &Model, frame: &str, rows: &[TaskRow]) -> Result<Task, JacobianError> {
        let index = frame_id(model, frame)?;
        if rows.is_empty() {
            return Err(JacobianError::EmptyTask {
                frame: frame.to_owned(),
            });
        }
        for (k, row) in rows.iter().enumerate() {
            if rows[..k].contains(row) {
                return Err(JacobianError::DuplicateTaskRow {
                    frame: frame.to_owned(),
                    row: *row,
                });
            }
        }
        let (m, n) = (rows.len(), model.nv());
        let orientation_error_defined = orientation_rows_have_an_error(model, index, rows);
        Ok(Task {
            frame: index,
            frame_name: frame.to_owned(),
            rows: rows.to_vec(),
            full_jacobian: Mat::zeros(6, n),
            jacobian: Mat::zeros(m, n),
            bias: vec![0.0; m],
            velocity: vec![0.0; m],
            position: vec![0.0; m],
            error: vec![0.0; m],
            orientation_error_defined,
            pointing: None,
        })
    }

    /// A task on `frame` selecting the position rows `rows` (0…3 of x, y, z, in the given
    /// order) followed by the two rows of `pointing`: m = `rows.len() + 2`. Orientation rows
    /// are refused ([`JacobianError::PointingWithOrientationRows`]): they would fight the
    /// pointing rows over the same rotation.
    pub fn with_pointing(
        model: &Model,
        frame: &str,
        rows: &[TaskRow],
        pointing: Pointing,
    ) -> Result<Task, JacobianError> {
        if let Some(row) = rows.iter().find(|r| r.is_angular()) {
            return Err(JacobianError::PointingWithOrientationRows {
                frame: frame.to_owned(),
                row: *row,
            });
        }
        // `new` checks the frame and the rows; an empty selection is fine here
        let mut task = Self::new(
            model,
            frame,
            if rows.is_empty() {
                &TaskRow::ALL[..1]
            } else {
                rows
            },
        )?;
        task.rows = rows.to_vec();
        let (m, n) = (rows.len() + 2, model.nv());
        task.jacobian = Mat::zeros(m, n);
        for buffer in [
            &mut task.bias,
            &mut task.velocity,
            &mut task.position,
            &mut task.error,
        ] {
            *buffer = vec![0.0; m];
        }
        task.pointing = Some(pointing);
        Ok(task)
    }

    /// The pointing objective of the last two rows, if the task has one.
    pub fn pointing(&self) -> Option<&Pointing> {
        self.pointing.as_ref()
    }

    /// `Ok` when [`Task::pose_error`] is defined for this task's rows: no angular row, all
    /// three, or a single one about an axis every revolute joint moving the frame shares;
    /// otherwise [`JacobianError::PartialOrientation`] (see the module docs).
    pub fn check_pose_error(&self) -> Result<(), JacobianError> {
        if self.orientation_error_defined {
            Ok(())
        } else {
            Err(JacobianError::PartialOrientation {
                frame: self.frame_name.clone(),
                rows: self
                    .rows
                    .iter()
                    .copied()
                    .filter(|r| r.is_angular())
                    .collect(),
            })
        }
    }

    /// Planar position (x, y) of the frame origin, m = 2: the paper's task for the 3-link arm.
    pub fn planar_position(model: &Model, frame: &str) -> Result<Task, JacobianError> {
        Self::new(model, frame, &[TaskRow::LinearX, TaskRow::LinearY])
    }

    /// 3D position (x, y, z) of the frame origin, m = 3.
    pub fn position_3d(model: &Model, frame: &str) -> Result<Task, JacobianError> {
        Self::new(model, frame, &TaskRow::ALL[..3])
    }

    /// Full pose (position and orientation), m = 6, rows in `[linear; angular]` order.
    pub fn full_pose(model: &Model, frame: &str) -> Result<Task, JacobianError> {
        Self::new(model, frame, &TaskRow::ALL)
    }

    /// Task dimension m (the selected rows, plus two with a pointing objective).
    pub fn dim(&self) -> usize {
        self.jacobian.nrows()
    }

    /// Number of joints n (columns of the task Jacobian).
    pub fn nv(&self) -> usize {
        self.jacobian.ncols()
    }

    /// The selected rows, in task order (without the pointing rows, which come last).
    pub fn rows(&self) -> &[TaskRow] {
        &self.rows
    }

    /// Index of the task frame in `model.frames()`.
    pub fn frame(&self) -> usize {
        self.frame
    }

    /// Name of the task frame (URDF link).
    pub fn frame_name(&self) -> &str {
        &self.frame_name
    }

    /// The m×n task Jacobian (selected rows of the local-world-aligned frame Jacobian; m/s or
    /// rad/s per unit joint speed) at the placements of the last forward kinematics.
    pub fn jacobian(
        &mut self,
        model: &Model,
        data: &Data,
    ) -> Result<MatRef<'_, f64>, JacobianError> {
        frame_jacobian(
            model,
            data,
            self.frame,
            ReferenceFrame::LocalWorldAligned,
            self.full_jacobian.as_mut(),
        )?;
        for (k, row) in self.rows.iter().enumerate() {
            for c in 0..self.jacobian.ncols() {
                self.jacobian[(k, c)] = self.full_jacobian[(row.index(), c)];
            }
        }
        if let Some(pointing) = &self.pointing {
            let rotation = frame_placement(model, data, self.frame).rotation;
            let k0 = self.rows.len();
            for (i, g) in pointing.angular_rows(&rotation).iter().enumerate() {
                for c in 0..self.jacobian.ncols() {
                    self.jacobian[(k0 + i, c)] =
                        (0..3).map(|a| g[a] * self.full_jacobian[(3 + a, c)]).sum();
                }
            }
        }
        Ok(self.jacobian.as_ref())
    }

    /// Task bias acceleration J̇q̇ (length m; m/s² or rad/s²): the selected rows of
    /// [`frame_bias_acceleration`]. Needs [`rbd_core::forward_kinematics_velocity`] first.
    pub fn bias_acceleration(
        &mut self,
        model: &Model,
        data: &Data,
    ) -> Result<&[f64], JacobianError> {
        let a = frame_bias_acceleration(model, data, self.frame)?.to_array();
        for (out, row) in self.bias.iter_mut().zip(&self.rows) {
            *out = a[row.index()];
        }
        if let Some(pointing) = &self.pointing {
            let f = checked_frame(model, data, self.frame)?;
            let world_m_frame = frame_placement(model, data, self.frame);
            let twist = FrameTwist::new(&world_m_frame, &f.placement, &data.velocities[f.body]);
            let alpha0 = Vector3::new(a[3], a[4], a[5]);
            let b = pointing.bias(&world_m_frame.rotation, &twist.world.angular, &alpha0);
            self.bias[self.rows.len()..].copy_from_slice(&b);
        }
        Ok(&self.bias)
    }

    /// Task velocity ẋ = J q̇ (length m; m/s or rad/s, world axes), read from the body
    /// velocities of the last [`rbd_core::forward_kinematics_velocity`].
    pub fn velocity(&mut self, model: &Model, data: &Data) -> Result<&[f64], JacobianError> {
        let f = checked_frame(model, data, self.frame)?;
        let world_m_frame = frame_placement(model, data, self.frame);
        let twist = FrameTwist::new(&world_m_frame, &f.placement, &data.velocities[f.body]);
        let v = [
            twist.origin_velocity.x,
            twist.origin_velocity.y,
            twist.origin_velocity.z,
            twist.world.angular.x,
            twist.world.angular.y,
            twist.world.angular.z,
        ];
        for (out, row) in self.velocity.iter_mut().zip(&self.rows) {
            *out = v[row.index()];
        }
        if let Some(pointing) = &self.pointing {
            let w = pointing.velocity(&world_m_frame.rotation, &twist.world.angular);
            self.velocity[self.rows.len()..].copy_from_slice(&w);
        }
        Ok(&self.velocity)
    }

    /// Task position x(q) (length m, metres, world axes): the selected coordinates of the frame
    /// origin, then the pointing coordinates ([`Pointing::coordinates`]) if the task has
    /// pointing rows. Refused for a task with an angular row (see the
    /// [module documentation](self)).
    pub fn position(&mut self, model: &Model, data: &Data) -> Result<&[f64], JacobianError> {
        checked_frame(model, data, self.frame)?;
        if let Some(row) = self.rows.iter().find(|r| r.is_angular()) {
            return Err(JacobianError::OrientationHasNoPosition {
                frame: self.frame_name.clone(),
                row: *row,
            });
        }
        let pose = frame_placement(model, data, self.frame);
        for (out, row) in self.position.iter_mut().zip(&self.rows) {
            *out = pose.translation[row.index()];
        }
        if let Some(pointing) = &self.pointing {
            let x = pointing.coordinates(&pose.rotation);
            self.position[self.rows.len()..].copy_from_slice(&x);
        }
        Ok(&self.position)
    }

    /// Task error towards the world pose `target` (length m): linear rows `p_target − p` (m),
    /// angular rows the components of [`orientation_error`]`(R_target, R)` (rad, world axes).
    /// Pointing rows: `−x` ([`Pointing::coordinates`]; `target` plays no part).
    /// Refused for partial orientation rows the frame can leave ([`Task::check_pose_error`]).
    pub fn pose_error(
        &mut self,
        model: &Model,
        data: &Data,
        target: &Pose,
    ) -> Result<&[f64], JacobianError> {
        checked_frame(model, data, self.frame)?;
        self.check_pose_error()?;
        let pose = frame_placement(model, data, self.frame);
        let dp = target.translation - pose.translation;
        let needs_rotation = self.rows.iter().any(|r| r.is_angular());
        let dr = if needs_rotation {
            orientation_error(&target.rotation, &pose.rotation)
        } else {
            Vector3::zeros()
        };
        let e = [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z];
        for (out, row) in self.error.iter_mut().zip(&self.rows) {
            *out = e[row.index()];
        }
        if let Some(pointing) = &self.pointing {
            let x = pointing.coordinates(&pose.rotation);
            self.error[self.rows.len()..].copy_from_slice(&[-x[0], -x[1]]);
        }
        Ok(&self.error)
    }
}

/// Whether the angular rows among `rows` have a position-level error on frame `frame`: none or
/// all three, or one row about the world axis that every revolute joint moving the frame turns
/// about (at q = 0, which then holds at every q: turning about that axis keeps the others
/// parallel to it). Prismatic joints do not turn the frame; a planar joint turns it about its z
/// axis as a revolute one does; a free flyer about any axis, so no single row has an error.
fn orientation_rows_have_an_error(model: &Model, frame: usize, rows: &[TaskRow]) -> bool {
    let angular: Vec<usize> = rows
        .iter()
        .filter(|r| r.is_angular())
        .map(|r| r.index() - 3)
        .collect();
    match angular[..] {
        [] | [_, _, _] => true,
        [axis] => {
            let mut data = Data::new(model);
            rbd_core::forward_kinematics(model, &mut data, &model.neutral());
            let mut body = model.frames()[frame].body;
            while body != 0 {
                // the angular rows of the joint's motion subspace: none (no turn), z alone (a
                // turn about the body's z axis) or several (a free flyer turns about any axis)
                let kind = model.joints()[body - 1].kind;
                let mut turns = kind.subspace_rows().iter().filter(|&&r| r >= 3);
                let first = turns.next();
                if first.is_some() && (first != Some(&5) || turns.next().is_some()) {
                    return false;
                }
                if first.is_some() {
                    // the body frame's z axis is the joint axis
                    let z = data.placements[body].rotation.column(2);
                    let off_axis = (0..3)
                        .filter(|&k| k != axis)
                        .map(|k| z[k].abs())
                        .sum::<f64>();
                    if off_axis > 1e-9 {
                        return false;
                    }
                }
                body = model.parent(body);
            }
            true
        }
        _ => false,
    }
}

/// Orientation error `log(R_target Rᵀ)` as a rotation vector in world axes (rad): the axis
/// times the angle (0…π) of the rotation that carries `current` onto `target`. Both inputs are
/// rotation matrices (frame axes in world coordinates). Accurate for tiny angles and
/// well-defined at π (one of the two opposite axes is returned). Allocates nothing.
pub fn orientation_error(target: &Matrix3<f64>, current: &Matrix3<f64>) -> Vector3<f64> {
    let r = Rotation3::from_matrix_unchecked(target * current.transpose());
    let q = UnitQuaternion::from_rotation_matrix(&r);
    let (w, v) = (q.w, q.imag());
    // q and −q are the same rotation: take w ≥ 0 so that the angle is in [0, π]
    let (w, v) = if w < 0.0 { (-w, -v) } else { (w, v) };
    let s = v.norm();
    if s < 1e-300 {
        return 2.0 * v;
    }
    let angle = 2.0 * s.atan2(w);
    v * (angle / s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_error_recovers_rotation_vectors() {
        for rv in [
            Vector3::new(0.3, -0.2, 0.9),
            Vector3::new(1e-9, 2e-9, -3e-9),
            Vector3::new(0.0, 0.0, std::f64::consts::PI - 1e-7),
            Vector3::new(0.0, 0.0, 0.0),
        ] {
            let current = *Rotation3::from_euler_angles(0.4, -1.0, 2.2).matrix();
            let target = Rotation3::new(rv).matrix() * current;
            let e = orientation_error(&target, &current);
            assert!((e - rv).norm() <= 1e-15 + 1e-9 * rv.norm(), "{e} vs {rv}");
        }
        // at exactly π the axis is determined up to sign
        let current = Matrix3::identity();
        let target = *Rotation3::new(Vector3::new(0.0, std::f64::consts::PI, 0.0)).matrix();
        let e = orientation_error(&target, &current);
        assert!(
            (e.abs() - Vector3::new(0.0, std::f64::consts::PI, 0.0)).norm() < 1e-12,
            "{e}"
        );
    }

    #[test]
    fn task_rows() {
        assert_eq!(TaskRow::ALL.map(TaskRow::index), [0, 1, 2, 3, 4, 5]);
        assert!(!TaskRow::LinearZ.is_angular());
        assert!(TaskRow::AngularX.is_angular());
    }
}
