//! Loads the paper's three-link planar arm and prints its joint-space inertia matrix at the
//! paper's start posture θ₀ = (180°, −90°, 0°), then the torques RNEA gives for a small motion.
//!
//! `cargo run --release --example mass_matrix [URDF]`

use rbd::core::{Data, Model, crba, rnea};

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| format!("{}/robots/planar3.urdf", env!("CARGO_MANIFEST_DIR")));
    let model = match Model::from_urdf_file(&path) {
        Ok(model) => model,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    for w in model.warnings() {
        eprintln!("warning: {w}");
    }
    let mut data = Data::new(&model);
    let deg = std::f64::consts::PI / 180.0;
    let mut q = vec![0.0; model.nv()];
    for (q, start) in q.iter_mut().zip([180.0, -90.0, 0.0]) {
        *q = start * deg;
    }

    println!(
        "{} ({} DOF): {}",
        model.name(),
        model.nv(),
        model.joint_names().collect::<Vec<_>>().join(", ")
    );
    let m = crba(&model, &mut data, &q);
    println!("M(q) [kg m^2] at q = {q:.4?}:");
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols())
            .map(|j| format!("{:10.4}", m[(i, j)]))
            .collect();
        println!("  {}", row.join(" "));
    }
    let v = vec![0.5; model.nv()];
    let a = vec![1.0; model.nv()];
    println!(
        "tau = rnea(q, v = 0.5, a = 1) [N m]: {:.4?}",
        rnea(&model, &mut data, &q, &v, &a)
    );
}
