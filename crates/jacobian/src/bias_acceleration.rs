//! The bias acceleration J̇q̇ of a frame: the acceleration the frame has when q̈ = 0, the term
//! `ẍ = J q̈ + J̇ q̇` (paper Eq. 1) needs. O(depth of the frame) after one
//! [`rbd_core::forward_kinematics_velocity`], without forming J̇; allocates nothing.
//!
//! With every joint acceleration zero, the world-coordinate spatial acceleration of the frame's
//! body is the sum of the velocity-product terms of the joints below it (RBDA Eq. 5.8, summed
//! along the path): `ˢa = Σ_i ˢv_i ×ₘ ˢS_i q̇_i`. Its angular part is the angular acceleration
//! `ω̇`; the classical acceleration of the frame origin `p` is
//! `p̈ = ˢa_lin + ω̇ × p + ω × ṗ` (the spatial acceleration moved to `p`, plus the `ω × v`
//! correction from spatial to classical acceleration).

use rbd_core::spatial::Motion;
use rbd_core::{Data, Model, frame_placement};

use crate::error::JacobianError;
use crate::jacobian::checked_frame;
use crate::jacobian_derivative::FrameTwist;

/// J̇q̇ of the [`crate::ReferenceFrame::LocalWorldAligned`] Jacobian of frame `frame`: the
/// classical acceleration of the frame origin (`linear`, m/s²) and the angular acceleration
/// (`angular`, rad/s²) at the current q, q̇ with q̈ = 0, both in world axes.
///
/// Reads `data.placements` and `data.velocities` from the last
/// [`rbd_core::forward_kinematics_velocity`]. Equals `J̇ q̇` with J̇ from
/// [`crate::frame_jacobian_time_derivative`] in `LocalWorldAligned`, at a fraction of the cost.
/// Gravity is not included. Allocates nothing.
pub fn frame_bias_acceleration(
    model: &Model,
    data: &Data,
    frame: usize,
) -> Result<Motion, JacobianError> {
    let f = checked_frame(model, data, frame)?;
    let world_m_frame = frame_placement(model, data, frame);
    let twist = FrameTwist::new(&world_m_frame, &f.placement, &data.velocities[f.body]);
    // walk from the frame's body to the base: accumulate ˢv_i × ˢS_i q̇_i = ˢv_λ × ˢv_i
    // (ˢS_i q̇_i = ˢv_i − ˢv_λ, and the motion cross product is antisymmetric)
    // the per-body arrays cut to nb entries (checked_frame: f.body < nb), so that the walk
    // indexes without bounds checks
    let nb = model.nbodies();
    let (parents, placements) = (&model.parents()[..nb], &data.placements[..nb]);
    let velocities = &data.velocities[..nb];
    // The walk stops below the base: the base (body 0) is at rest, and its term ˢv₀ × ˢv₁ is
    // zero (one body in seven of an arm, a seventh of the walk).
    let mut spatial = Motion::ZERO;
    let mut i = f.body;
    let mut v = placements[i].act_motion(&velocities[i]);
    while i > 0 && parents[i] > 0 {
        let parent = parents[i];
        let v_parent = placements[parent].act_motion(&velocities[parent]);
        spatial += v_parent.cross_motion(&v);
        v = v_parent;
        i = parent;
    }
    let p = &world_m_frame.translation;
    let omega = &twist.world.angular;
    Ok(Motion::new(
        spatial.linear + spatial.angular.cross(p) + omega.cross(&twist.origin_velocity),
        spatial.angular,
    ))
}
