//! The 3-D replay's data: the robot's shapes in its body frames, capsules where a body has
//! none, and per run the world pose of every body at the replayed frames.
//!
//! The page needs nothing else to move the robot: a frame is `nbodies` poses (position, m, and
//! unit quaternion x y z w, world frame), 7 single-precision numbers each, sent as one base64
//! `Float32Array` per run (single precision is 10⁻⁷ m at a metre, far below a pixel). Frames are
//! decimated to at most [`ReplayOptions::max_fps`] per second of simulated time and
//! [`ReplayOptions::frame_budget`] per run, the last recorded state always kept.

use std::path::Path;

use nalgebra::{Rotation3, UnitQuaternion};
use rbd_core::{Data, Model, Pose, Visual, VisualGeometry, forward_kinematics, frame_placement};
use serde::Serialize;

use super::assets::base64;
use super::meshes::{MeshFormat, PackagePaths, mesh_format};
use crate::plot::desired_path;
use crate::prepared::Prepared;
use crate::simulate::RunResult;

/// How many frames a replay keeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplayOptions {
    /// Most frames per second of simulated time (60: a display's rate at speed 1).
    pub max_fps: f64,
    /// Most frames per run (a long run is replayed at a lower rate).
    pub frame_budget: usize,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        ReplayOptions {
            max_fps: 60.0,
            frame_budget: 1800,
        }
    }
}

/// One shape to draw, in its body's frame.
#[derive(Serialize)]
struct Shape {
    link: String,
    body: usize,
    /// Position in the body frame, m.
    position: [f64; 3],
    /// Orientation in the body frame, quaternion x y z w.
    quaternion: [f64; 4],
    /// `box` (size: edges), `cylinder` (radius, length along z), `sphere` (radius), `mesh`.
    kind: &'static str,
    size: Vec<f64>,
    /// Index into the scene's meshes (mesh only).
    mesh: Option<usize>,
    scale: [f64; 3],
    rgba: Option<[f64; 4]>,
}

/// A mesh file, inlined.
#[derive(Serialize)]
struct Mesh {
    format: MeshFormat,
    /// The file's bytes, base64.
    data: String,
}

/// A capsule from `from` to `to` in the frame of `body` (a point: a sphere).
#[derive(Serialize)]
struct Segment {
    body: usize,
    from: [f64; 3],
    to: [f64; 3],
}

/// One run's frames.
#[derive(Serialize)]
struct Run {
    method: String,
    status: String,
    /// `#rrggbb`, the run's colour in the figures.
    color: String,
    frames: usize,
    /// Time of each frame, s (base64 Float32Array).
    times: String,
    /// Per frame, per body: position (3) and quaternion x y z w (4), world (base64
    /// Float32Array).
    poses: String,
    /// Tip position per frame, world, m (base64 Float32Array).
    tip: String,
}

/// Everything the replay draws (the page's JSON).
#[derive(Serialize)]
pub(super) struct Scene {
    robot: String,
    bodies: usize,
    shapes: Vec<Shape>,
    meshes: Vec<Mesh>,
    segments: Vec<Segment>,
    /// The desired tip path, world, m (axes the task leaves free at the start tip's value).
    desired: Vec<[f64; 3]>,
    duration: f64,
    runs: Vec<Run>,
}

/// The scene of `results` (runs of `prepared`, coloured `colors`), the robot drawn from the
/// visuals of the scenario's URDF (meshes resolved against its directory and `packages`).
/// Meshes left out are reported in `warnings`; a malformed `<visual>` is an error.
pub(super) fn scene(
    prepared: &Prepared,
    results: &[RunResult],
    colors: &[String],
    packages: &PackagePaths,
    options: ReplayOptions,
    warnings: &mut Vec<String>,
) -> Result<Scene, rbd_core::UrdfError> {
    let model = &prepared.model;
    let urdf = &prepared.scenario.urdf;
    let visuals = rbd_core::urdf::visuals_from_file(urdf, model)?;
    let urdf_dir = urdf.parent().unwrap_or(Path::new("."));
    let (shapes, meshes) = shapes(&visuals, urdf_dir, packages, warnings);
    let segments = segments(model, &shapes, &prepared.scenario.tip_frame);
    let start = prepared.start_pose.translation;
    let desired = desired(prepared)
        .into_iter()
        .map(|p| std::array::from_fn(|a| if p[a].is_finite() { p[a] } else { start[a] }))
        .collect();
    let runs = results
        .iter()
        .zip(colors)
        .map(|(result, color)| run(prepared, result, color.clone(), options))
        .collect();
    Ok(Scene {
        robot: model.name().to_owned(),
        bodies: model.nbodies(),
        shapes,
        meshes,
        segments,
        desired,
        duration: prepared.scenario.duration,
        runs,
    })
}

/// The desired tip path as the figures draw it.
fn desired(prepared: &Prepared) -> Vec<[f64; 3]> {
    let axes_of_rows: Vec<usize> = prepared
        .scenario
        .task
        .iter()
        .filter(|r| !r.is_angular())
        .map(|r| r.index())
        .collect();
    desired_path(prepared, &axes_of_rows)
        .into_iter()
        .map(|(_, p)| p)
        .collect()
}

/// The drawable shapes and the meshes they use; a mesh that cannot be drawn is left out with a
/// warning.
fn shapes(
    visuals: &[Visual],
    urdf_dir: &Path,
    packages: &PackagePaths,
    warnings: &mut Vec<String>,
) -> (Vec<Shape>, Vec<Mesh>) {
    let mut shapes = Vec::with_capacity(visuals.len());
    let mut meshes = Vec::new();
    // a file used by several links is inlined once
    let mut inlined: Vec<(std::path::PathBuf, usize)> = Vec::new();
    for v in visuals {
        let (kind, size, mut mesh, mut scale) = match &v.geometry {
            VisualGeometry::Box { size } => ("box", size.to_vec(), None, [1.0; 3]),
            VisualGeometry::Cylinder { radius, length } => {
                ("cylinder", vec![*radius, *length], None, [1.0; 3])
            }
            VisualGeometry::Sphere { radius } => ("sphere", vec![*radius], None, [1.0; 3]),
            VisualGeometry::Mesh { filename, scale } => {
                ("mesh", Vec::new(), Some(filename), *scale)
            }
        };
        let mut index = None;
        if let Some(filename) = mesh.take() {
            let found = packages.resolve(filename, urdf_dir).and_then(|path| {
                let format = mesh_format(&path)?;
                if let Some(&(_, k)) = inlined.iter().find(|(p, _)| *p == path) {
                    return Ok(k);
                }
                let bytes = std::fs::read(&path)
                    .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
                meshes.push(Mesh {
                    format,
                    data: base64(&bytes),
                });
                inlined.push((path, meshes.len() - 1));
                Ok(meshes.len() - 1)
            });
            match found {
                Ok(k) => index = Some(k),
                Err(why) => {
                    warnings.push(format!(
                        "link '{}': mesh '{filename}' not drawn ({why}); the body is drawn as \
                         capsules",
                        v.link
                    ));
                    continue;
                }
            }
        } else {
            scale = [1.0; 3];
        }
        let (position, quaternion) = position_and_quaternion(&v.placement);
        shapes.push(Shape {
            link: v.link.clone(),
            body: v.body,
            position,
            quaternion,
            kind,
            size,
            mesh: index,
            scale,
            rgba: v.rgba,
        });
    }
    (shapes, meshes)
}

/// Capsules for every body without a drawable shape: from its origin to each child body's
/// joint origin and to the tip frame if it is on this body (a sphere when it has neither).
fn segments(model: &Model, shapes: &[Shape], tip_frame: &str) -> Vec<Segment> {
    let tip = model.frame(tip_frame);
    let mut segments = Vec::new();
    for body in 0..model.nbodies() {
        if shapes.iter().any(|s| s.body == body) {
            continue;
        }
        let before = segments.len();
        for child in model.bodies().filter(|&c| c > 0 && model.parent(c) == body) {
            segments.push(Segment {
                body,
                from: [0.0; 3],
                to: model.joint_placement(child).translation.into(),
            });
        }
        if let Some(tip) = tip.filter(|f| f.body == body) {
            segments.push(Segment {
                body,
                from: [0.0; 3],
                to: tip.placement.translation.into(),
            });
        }
        if segments.len() == before {
            segments.push(Segment {
                body,
                from: [0.0; 3],
                to: [0.0; 3],
            });
        }
    }
    segments
}

/// The frames of one run.
fn run(prepared: &Prepared, result: &RunResult, color: String, options: ReplayOptions) -> Run {
    let model = &prepared.model;
    let record = &result.record;
    let tip = model.frame_index(&prepared.scenario.tip_frame);
    let mut mimic = prepared.mimic.clone();
    let mut data = Data::new(model);
    let duration = record.time.last().copied().unwrap_or(0.0).max(1e-9);
    let fps = options
        .max_fps
        .min(options.frame_budget.max(2) as f64 / duration);
    let (mut times, mut poses, mut tips) = (Vec::new(), Vec::new(), Vec::new());
    // a frame at the first kept step at or after each tick of 1/fps (ticks on a fixed grid, so
    // a record coarser than the ticks still gives the full rate on average)
    let start = record.time.first().copied().unwrap_or(0.0);
    let mut tick = 0u64;
    for k in 0..record.len() {
        let t = record.time[k];
        let last = k + 1 == record.len();
        if t < start + tick as f64 / fps - 1e-9 && !last {
            continue;
        }
        let q = record.q_at(k);
        // a diverged run stops at its last finite state
        if q.iter().any(|x| !x.is_finite()) {
            break;
        }
        while start + tick as f64 / fps <= t + 1e-9 {
            tick += 1;
        }
        let q = match mimic.as_mut() {
            Some(reduction) => reduction.load_state(q, None).0,
            None => q,
        };
        forward_kinematics(model, &mut data, q);
        times.push(t as f32);
        for body in 0..model.nbodies() {
            let (p, r) = position_and_quaternion(&data.placements[body]);
            poses.extend(p.iter().chain(&r).map(|&x| x as f32));
        }
        let p = match tip {
            Some(tip) => frame_placement(model, &data, tip).translation,
            None => data.placements[model.nbodies() - 1].translation,
        };
        tips.extend(p.iter().map(|&x| x as f32));
    }
    Run {
        method: result.summary.method.clone(),
        status: result.summary.status.as_str().to_owned(),
        color,
        frames: times.len(),
        times: floats(&times),
        poses: floats(&poses),
        tip: floats(&tips),
    }
}

/// A pose's translation and its rotation as a unit quaternion x y z w.
fn position_and_quaternion(pose: &Pose) -> ([f64; 3], [f64; 4]) {
    let rotation = Rotation3::from_matrix_unchecked(pose.rotation);
    let q = UnitQuaternion::from_rotation_matrix(&rotation);
    (pose.translation.into(), [q.i, q.j, q.k, q.w])
}

/// Little-endian single-precision floats, base64 (a JavaScript `Float32Array`'s bytes).
fn floats(values: &[f32]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
    base64(&bytes)
}
