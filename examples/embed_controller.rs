//! The paper's controller inside a loop of one's own: the three-rod planar arm tracks the
//! paper's bang-bang path with the stability-switching method, integrated here by
//! semi-implicit Euler on rbd's forward dynamics (a real robot would read its encoders and
//! send τ instead). rbd-sim is not needed: this is rbd-control and rbd-core alone.
//!
//! `cargo run --release --example embed_controller`

use rbd::control::{BangBangLine, ResolvedAcceleration};
use rbd::core::{Data, Model, aba, forward_kinematics, frame_placement};
use rbd::jacobian::Task;
use rbd::resolve::Strategy;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = Model::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/planar3.urdf"))?;
    let mut data = Data::new(&model);
    let task = Task::planar_position(&model, "tip")?;
    let mut q: Vec<f64> = [180.0_f64, -90.0, 0.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let mut v = vec![0.0; model.nv()];

    // the desired path starts where the tip is: ẍ_d = (2, −1) m/s² for 1.4 s, then its negative
    forward_kinematics(&model, &mut data, &q);
    let start = frame_placement(&model, &data, task.frame());
    let path = BangBangLine::from_acceleration(
        vec![start.translation.x, start.translation.y],
        vec![2.0, -1.0],
        2.8,
    );
    let (kp, kv) = (vec![256.0; 2], vec![32.0; 2]);
    let strategy = Strategy::StabilitySwitching;
    let mut controller = ResolvedAcceleration::new(&model, task, strategy, kp, kv, start);

    let (dt, mut peak) = (0.001, 0.0_f64);
    let mut tau = vec![0.0; model.nv()];
    for k in 0..=2800 {
        let t = k as f64 * dt;
        tau.copy_from_slice(controller.torque(&model, &mut data, &path, t, &q, &v)?);
        peak = tau.iter().fold(peak, |p, x| p.max(x.abs()));
        let qdd = aba(&model, &mut data, &q, &v, &tau)?;
        for j in 0..model.nv() {
            v[j] += dt * qdd[j];
            q[j] += dt * v[j];
        }
    }
    let error = controller.error();
    println!(
        "{strategy}: peak |τ| {peak:.1} N·m, final tip error {:.2e} m",
        error[0].hypot(error[1])
    );
    Ok(())
}
