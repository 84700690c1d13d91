//! The bare `rbd-sim --urdf FILE`: the paper's comparison (`scenarios/paper.json`) on a planar
//! three-joint arm.

use std::path::{Path, PathBuf};

use clap::Args;
use rbd_core::{Data, Model, forward_kinematics};
use rbd_jacobian::{ReferenceFrame, frame_jacobian};
use rbd_resolve::Strategy;
use rbd_sim::scenario::{Scenario, check_distinct};

use super::output::OutputArgs;
use super::report::ReportArgs;
use super::run::compare_scenario;

/// The paper's scenario, shipped in `scenarios/paper.json`.
pub const PAPER_SCENARIO: &str = include_str!("../../scenarios/paper.json");

/// Arguments of the bare `rbd-sim --urdf FILE`: the paper's comparison on a planar 3-DOF arm.
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// URDF of a planar three-joint arm to run the paper's scenario on.
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// Tip frame (URDF link) the task controls.
    #[arg(long, value_name = "NAME", default_value = "tip")]
    pub frame: String,
    /// A method to compare, `name` or `name:key=value,...`; repeat the flag for several
    /// (default: all eight).
    #[arg(long = "methods", value_name = "METHOD")]
    pub methods: Vec<Strategy>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: OutputArgs,
}

/// `rbd-sim --urdf FILE`: the paper's comparison on that arm, which must be a planar 3-DOF
/// arm (the paper's start posture and path are those of its three-rod arm).
pub fn paper(args: &PaperArgs) -> Result<(), String> {
    let Some(urdf) = &args.urdf else {
        return Err(
            "no --urdf given: try `rbd-sim --urdf robots/planar3.urdf`, or `rbd-sim --help`".into(),
        );
    };
    let mut scenario = Scenario::from_json(PAPER_SCENARIO, Path::new("."), "paper")
        .map_err(|e| format!("scenarios/paper.json: {e}"))?;
    let model = Model::from_urdf_file(urdf).map_err(|e| e.to_string())?;
    check_planar_three_joint(&model, &args.frame, scenario.q0.as_deref().unwrap_or(&[]))
        .map_err(|e| format!("{}: {e}", urdf.display()))?;
    scenario.urdf = urdf.clone();
    scenario.tip_frame = args.frame.clone();
    if !args.methods.is_empty() {
        check_distinct(&args.methods, "--methods").map_err(|e| e.to_string())?;
        scenario.methods = args.methods.clone();
    }
    args.output.apply(&mut scenario);
    compare_scenario(
        scenario,
        &urdf.display().to_string(),
        &args.output,
        false,
        &ReportArgs::default(),
    )
}

/// The bare command runs the paper's scenario, whose start posture (180°, −90°, 0°) and path
/// only make sense on a three-joint arm turning about parallel z axes: every column of the
/// tip's Jacobian has the angular part (0, 0, ±1) at q₀.
fn check_planar_three_joint(model: &Model, frame: &str, q0: &[f64]) -> Result<(), String> {
    let hint = "write a scenario for this arm (docs/scenarios.md) and use `rbd-sim compare \
                --scenario FILE`, e.g. scenarios/iiwa-position.json";
    if model.nv() != 3 {
        return Err(format!(
            "this arm has {} DOF; the bare `rbd-sim --urdf` runs the paper's scenario, which \
             needs a planar 3-DOF arm like robots/planar3.urdf: {hint}",
            model.nv()
        ));
    }
    let tip = model
        .frame_index(frame)
        .ok_or_else(|| format!("--frame: no link named '{frame}'"))?;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q0);
    let mut j = faer::Mat::zeros(6, 3);
    frame_jacobian(model, &data, tip, ReferenceFrame::World, j.as_mut())
        .map_err(|e| e.to_string())?;
    for (c, joint) in model.joints().iter().enumerate() {
        let about_z = j[(3, c)].abs() < 1e-9
            && j[(4, c)].abs() < 1e-9
            && (j[(5, c)].abs() - 1.0).abs() < 1e-9;
        if !about_z {
            return Err(format!(
                "joint '{}' does not turn about the world z axis; the bare `rbd-sim --urdf` \
                 runs the paper's scenario, which needs a planar 3-DOF arm: {hint}",
                joint.name
            ));
        }
    }
    Ok(())
}
