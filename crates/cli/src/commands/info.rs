//! `rbd-sim info`: a URDF described — joints, limits, frames, mass — as a table or JSON.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::model_args::{
    FloatingBaseArg, JointOrderArg, MimicArg, independent_joints, load_model_with, mimic_reduction,
    model_warnings,
};

/// Arguments of `rbd-sim info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// URDF file.
    #[arg(long, value_name = "FILE")]
    pub urdf: PathBuf,
    /// Sibling joint order (`--joint-order`).
    #[command(flatten)]
    pub joint_order: JointOrderArg,
    /// A floating base (`--floating-base`).
    #[command(flatten)]
    pub floating_base: FloatingBaseArg,
    /// Mimic joints as constraints (`--mimic`): `dof` and `nq` of the reduced model, and the
    /// key `mimic` with the independent joints and which joint follows which.
    #[command(flatten)]
    pub mimic: MimicArg,
    /// Print JSON (limits the URDF does not give are `null`: no limit).
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct InfoMimic<'a> {
    joint: &'a str,
    multiplier: f64,
    offset: f64,
}

/// A joint that follows an independent one under `--mimic`: `q = multiplier · q_source + offset`
/// (a chain of tags resolved to the joint at its end).
#[derive(Serialize)]
struct InfoFollower<'a> {
    joint: &'a str,
    source: &'a str,
    multiplier: f64,
    offset: f64,
}

/// The reduced model of `--mimic`.
#[derive(Serialize)]
struct InfoReduction<'a> {
    independent_joints: Vec<&'a str>,
    followers: Vec<InfoFollower<'a>>,
}

#[derive(Serialize)]
struct InfoJoint<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    kind: &'static str,
    child_link: &'a str,
    axis: [f64; 3],
    lower: Option<f64>,
    upper: Option<f64>,
    velocity: Option<f64>,
    effort: Option<f64>,
    mimic: Option<InfoMimic<'a>>,
}

#[derive(Serialize)]
struct InfoFrame<'a> {
    name: &'a str,
    joint: Option<&'a str>,
    translation: [f64; 3],
}

#[derive(Serialize)]
struct Info<'a> {
    robot: &'a str,
    file: String,
    dof: usize,
    nq: usize,
    total_mass: f64,
    gravity: [f64; 3],
    joints: Vec<InfoJoint<'a>>,
    frames: Vec<InfoFrame<'a>>,
    warnings: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    mimic: Option<InfoReduction<'a>>,
}

/// The reduction `info --mimic` reports: the independent joints and, per mimicking joint, its
/// source at the end of the chain with the composed multiplier and offset.
fn reduction_of(model: &rbd_core::Model) -> InfoReduction<'_> {
    let joints = model.joints();
    let independent_joints = independent_joints(model)
        .into_iter()
        .map(|j| joints[j].name.as_str())
        .collect();
    let followers = joints
        .iter()
        .filter(|j| j.mimic.is_some())
        .map(|j| {
            // the tags were checked acyclic by MimicReduction::new
            let (mut at, mut multiplier, mut offset) = (j, 1.0, 0.0);
            while let Some(m) = &at.mimic {
                offset += multiplier * m.offset;
                multiplier *= m.multiplier;
                at = &joints[model.joint_index(&m.joint).expect("checked source")];
            }
            InfoFollower {
                joint: &j.name,
                source: &at.name,
                multiplier,
                offset,
            }
        })
        .collect();
    InfoReduction {
        independent_joints,
        followers,
    }
}

/// `rbd-sim info`.
pub fn info(args: &InfoArgs) -> Result<(), String> {
    let urdf = &args.urdf;
    let model = load_model_with(urdf, args.joint_order, args.floating_base)?;
    // an infinite limit is "no limit"; a NaN would be a loader defect, refused here
    let limit = |x: f64| x.is_finite().then_some(x);
    let joints: Vec<InfoJoint<'_>> = model
        .joints()
        .iter()
        .map(|j| InfoJoint {
            name: &j.name,
            kind: j.kind.urdf_name(),
            child_link: &j.child_link,
            axis: [j.axis.x, j.axis.y, j.axis.z],
            lower: limit(j.limits.lower),
            upper: limit(j.limits.upper),
            velocity: limit(j.limits.velocity),
            effort: limit(j.limits.effort),
            mimic: j.mimic.as_ref().map(|m| InfoMimic {
                joint: &m.joint,
                multiplier: m.multiplier,
                offset: m.offset,
            }),
        })
        .collect();
    let frames: Vec<InfoFrame<'_>> = model
        .frames()
        .iter()
        .map(|f| InfoFrame {
            name: &f.name,
            joint: (f.body > 0).then(|| model.joints()[f.body - 1].name.as_str()),
            translation: [
                f.placement.translation.x,
                f.placement.translation.y,
                f.placement.translation.z,
            ],
        })
        .collect();
    let g = model.gravity();
    let reduced = if args.mimic.enabled {
        Some(mimic_reduction(urdf, &model)?)
    } else {
        None
    };
    let info = Info {
        robot: model.name(),
        file: urdf.display().to_string(),
        dof: reduced.as_ref().map_or(model.nv(), |r| r.nv()),
        nq: reduced.as_ref().map_or(model.nq(), |r| r.nq()),
        total_mass: model.total_mass(),
        gravity: [g.x, g.y, g.z],
        joints,
        frames,
        warnings: model_warnings(&model, args.mimic)
            .map(|w| w.to_string())
            .collect(),
        mimic: reduced.as_ref().map(|_| reduction_of(&model)),
    };
    // what info prints must be finite numbers (or `null`/`none` for an absent limit)
    let at_fault = |what: String| format!("{}: {what} is not finite", urdf.display());
    if !info.total_mass.is_finite() {
        return Err(at_fault("the total mass".into()));
    }
    for j in model.joints() {
        let l = &j.limits;
        if j.axis.iter().any(|x| !x.is_finite())
            || [l.lower, l.upper, l.velocity, l.effort]
                .iter()
                .any(|x| x.is_nan())
        {
            return Err(at_fault(format!(
                "the axis or a limit of joint '{}'",
                j.name
            )));
        }
    }
    for f in &info.frames {
        if f.translation.iter().any(|x| !x.is_finite()) {
            return Err(at_fault(format!("the position of frame '{}'", f.name)));
        }
    }
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&info).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    outln!(
        "{} ({}): {} DOF, moving mass {:.4} kg",
        info.robot,
        urdf.display(),
        info.dof,
        info.total_mass
    );
    let w = info
        .joints
        .iter()
        .map(|j| j.name.chars().count())
        .max()
        .unwrap_or(0)
        .max("joint".len());
    outln!(
        "{:<4} {:<w$} {:<11} {:>10} {:>10} {:>9} {:>9}",
        "#",
        "joint",
        "type",
        "lower",
        "upper",
        "velocity",
        "effort"
    );
    let show =
        |x: Option<f64>, digits: usize| x.map_or("none".to_owned(), |x| format!("{x:.digits$}"));
    for (k, j) in info.joints.iter().enumerate() {
        outln!(
            "{:<4} {:<w$} {:<11} {:>10} {:>10} {:>9} {:>9}",
            k,
            j.name,
            j.kind,
            show(j.lower, 4),
            show(j.upper, 4),
            show(j.velocity, 3),
            show(j.effort, 3)
        );
    }
    let frame_names: Vec<&str> = info.frames.iter().map(|f| f.name).collect();
    outln!("frames: {}", frame_names.join(", "));
    if let Some(r) = &info.mimic {
        outln!(
            "mimic: {} DOF, independent joints: {}",
            info.dof,
            r.independent_joints.join(", ")
        );
        if r.followers.is_empty() {
            outln!("mimic: no joint has a <mimic> tag (the model is unchanged)");
        }
        for f in &r.followers {
            outln!(
                "  {} follows {}: q = {} · q_{} + {}",
                f.joint,
                f.source,
                f.multiplier,
                f.source,
                f.offset
            );
        }
    }
    for w in &info.warnings {
        outln!("warning: {w}");
    }
    Ok(())
}
