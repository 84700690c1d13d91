//! `--report FILE.html` of `rbd-sim compare` and `rbd-sim sweep`: the page's replay is the
//! run (every replayed body pose is the forward kinematics of the CSV's q at that time, the
//! tip trace the CSV's tip), frames are decimated to at most 60 per second of simulated time,
//! the robot's visuals and meshes are inlined (or left out with a warning naming link and
//! file), and a sweep report's rerun command reruns exactly that row's run. (A browser opens
//! the pages in python/tests/test_report_browser.py.)

mod common;

use std::path::Path;

use common::{out_dir, rbd_sim, root};
use rbd_core::{Data, Model, forward_kinematics, frame_placement};
use serde_json::Value;

/// The JSON inside `<script type="application/json" id="scene">`.
fn scene_of(html: &str) -> Value {
    let start = html
        .find("<script type=\"application/json\" id=\"scene\">")
        .expect("the page has its scene")
        + "<script type=\"application/json\" id=\"scene\">".len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).expect("the scene is JSON")
}

/// A base64 Float32Array, decoded.
fn floats(text: &str) -> Vec<f32> {
    const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut bytes = Vec::new();
    let mut bits = 0u32;
    let mut n = 0;
    for c in text.bytes().filter(|&c| c != b'=') {
        bits = (bits << 6) | ALPHABET.iter().position(|&a| a == c).unwrap() as u32;
        n += 6;
        if n >= 8 {
            n -= 8;
            bytes.push((bits >> n) as u8);
        }
    }
    bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect()
}

/// The CSV at `path`: its header and rows of numbers.
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

fn succeeded(out: &std::process::Output) -> String {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn the_replay_is_the_recorded_run_decimated_to_60_fps() {
    let out = out_dir("report-compare");
    let page = format!("{out}/paper.html");
    let args = [
        "compare",
        "--scenario",
        "scenarios/paper.json",
        "--methods",
        "minimum-norm",
        "--methods",
        "norm-switching",
        "--out",
        &out,
        "--report",
        &page,
    ];
    succeeded(&rbd_sim(&args));
    let html = std::fs::read_to_string(&page).unwrap();
    // three.js inlined, nothing fetched
    assert!(html.contains("\"three\":\"data:text/javascript;base64,"));
    assert!(!html.contains("<script src=") && !html.contains("<link "));
    let scene = scene_of(&html);
    let model = Model::from_urdf_file(root().join("robots/planar3.urdf")).unwrap();
    let tip = model.frame_index("tip").unwrap();
    let bodies = model.nbodies();
    assert_eq!(scene["bodies"], bodies);
    // planar3 has no <visual>: capsules between the joint origins (the base's to the first
    // joint, at its origin: a sphere) and to the tip
    assert_eq!(scene["shapes"].as_array().unwrap().len(), 0);
    let segments = scene["segments"].as_array().unwrap();
    let bodies_of: Vec<u64> = segments
        .iter()
        .map(|s| s["body"].as_u64().unwrap())
        .collect();
    assert_eq!(bodies_of, [0, 1, 2, 3]);
    let mut data = Data::new(&model);
    let runs = scene["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for run in runs {
        let stem = match run["method"].as_str().unwrap() {
            "minimum-norm" => "minimum-norm",
            _ => "norm-switching_alpha=20_fallback=weighted",
        };
        let (header, rows) = csv(&Path::new(&out).join(format!("paper/{stem}.csv")));
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        let q_cols: Vec<usize> = model
            .joint_names()
            .map(|j| col(&format!("q_{j}")))
            .collect();
        let (times, poses, tips) = (
            floats(run["times"].as_str().unwrap()),
            floats(run["poses"].as_str().unwrap()),
            floats(run["tip"].as_str().unwrap()),
        );
        let frames = run["frames"].as_u64().unwrap() as usize;
        assert_eq!(
            (times.len(), poses.len(), tips.len()),
            (frames, frames * bodies * 7, frames * 3)
        );
        let last_time = rows
            .iter()
            .rev()
            .find(|r| r.iter().all(|x| x.is_finite()))
            .unwrap()[col("t")];
        assert!(frames as f64 <= last_time * 60.0 + 2.0, "{frames} frames");
        // the record keeps every few steps: a frame at each 1/60 s tick still
        assert!(frames as f64 >= last_time * 60.0 - 2.0, "{frames} frames");
        for w in times.windows(2) {
            assert!(w[1] > w[0]);
        }
        assert!((f64::from(times[frames - 1]) - last_time).abs() < 1e-6);
        for (k, &t) in times.iter().enumerate() {
            let row = rows
                .iter()
                .find(|r| (r[col("t")] as f32) == t)
                .unwrap_or_else(|| panic!("no CSV row at t = {t}"));
            let q: Vec<f64> = q_cols.iter().map(|&c| row[c]).collect();
            forward_kinematics(&model, &mut data, &q);
            for b in 0..bodies {
                let pose = &poses[(k * bodies + b) * 7..(k * bodies + b + 1) * 7];
                for (a, x) in pose[..3].iter().enumerate() {
                    let d = f64::from(*x) - data.placements[b].translation[a];
                    assert!(d.abs() < 1e-5, "t = {t} body {b} axis {a}: {d:e}");
                }
                let norm: f32 = pose[3..].iter().map(|x| x * x).sum::<f32>().sqrt();
                assert!((norm - 1.0).abs() < 1e-6);
                // the quaternion x y z w is the body's rotation
                let [x, y, z, w] = [pose[3], pose[4], pose[5], pose[6]].map(f64::from);
                let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    w, x, y, z,
                ));
                let d = (q.to_rotation_matrix().matrix() - data.placements[b].rotation).amax();
                assert!(d < 1e-6, "t = {t} body {b}: rotation off by {d:e}");
            }
            let p = frame_placement(&model, &data, tip).translation;
            for a in 0..3 {
                assert!((f64::from(tips[3 * k + a]) - p[a]).abs() < 1e-5);
                let recorded = row[col(["tip_x", "tip_y", "tip_z"][a])];
                assert!((f64::from(tips[3 * k + a]) - recorded).abs() < 1e-5);
            }
        }
    }
    // the time cursor's axes: each time panel's pixel range in its figure
    let axes = html.matches("data-axes=\"[{").count();
    assert_eq!(
        axes, 3,
        "the comparison and two run figures have time panels"
    );
}

#[test]
fn visuals_and_meshes_are_inlined_or_left_out_by_name() {
    let out = out_dir("report-visuals");
    let dir = Path::new(&out);
    // the fixture robot with one mesh behind a package:// name and one missing
    let fixture = root().join("tests/fixtures/urdf");
    let urdf = std::fs::read_to_string(fixture.join("visuals.urdf"))
        .unwrap()
        .replace("meshes/tetra.obj", "package://fixture_meshes/tetra.obj")
        .replace(
            "<cylinder radius=\"0.02\" length=\"0.2\"/>",
            "<mesh filename=\"meshes/no_such_file.stl\"/>",
        );
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    for mesh in ["tetra_ascii.stl", "tetra_binary.stl"] {
        std::fs::copy(
            fixture.join("meshes").join(mesh),
            dir.join("meshes").join(mesh),
        )
        .unwrap();
    }
    std::fs::write(dir.join("robot.urdf"), &urdf).unwrap();
    let model = Model::from_urdf_str(&urdf).unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &vec![0.0; model.nq()]);
    let start = frame_placement(&model, &data, model.frame_index("tool").unwrap()).translation;
    let scenario = serde_json::json!({
        "name": "visuals",
        "urdf": "robot.urdf",
        "tip_frame": "tool",
        "task": "position",
        "methods": ["minimum-norm"],
        "trajectory": {"type": "bang-bang-line", "end": [start.x + 0.02, start.y, start.z], "duration": 0.2},
        "gains": {"kp": 256, "kv": 32},
        "step": 0.002
    });
    std::fs::write(dir.join("visuals.json"), scenario.to_string()).unwrap();
    let page = dir.join("visuals.html").display().to_string();
    let package = format!("fixture_meshes={}", fixture.join("meshes").display());
    let scenario_file = dir.join("visuals.json").display().to_string();
    let stderr = succeeded(&rbd_sim(&[
        "compare",
        "--scenario",
        &scenario_file,
        "--out",
        &out,
        "--no-csv",
        "--report",
        &page,
        "--package-path",
        &package,
    ]));
    // the missing file, by link and name; the others are drawn
    assert!(
        stderr.contains("link 'side': mesh 'meshes/no_such_file.stl' not drawn"),
        "{stderr}"
    );
    assert_eq!(stderr.matches("not drawn").count(), 1, "{stderr}");
    let scene = scene_of(&std::fs::read_to_string(&page).unwrap());
    let shapes = scene["shapes"].as_array().unwrap();
    let kinds: Vec<&str> = shapes.iter().map(|s| s["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["box", "cylinder", "mesh", "mesh", "sphere", "mesh"]);
    let meshes = scene["meshes"].as_array().unwrap();
    let formats: Vec<&str> = meshes
        .iter()
        .map(|m| m["format"].as_str().unwrap())
        .collect();
    assert_eq!(formats, ["stl", "stl", "obj"]);
    let obj = std::fs::read(fixture.join("meshes/tetra.obj")).unwrap();
    assert_eq!(
        meshes[2]["data"].as_str().unwrap(),
        rbd_sim::report::assets::base64(&obj)
    );
    // the body of 'side' lost its only shape: a leaf without the tip, drawn as one sphere
    let side = model.frame("side").unwrap().body;
    let segments = scene["segments"].as_array().unwrap();
    assert_eq!(segments.len(), 1);
    assert_eq!(segments[0]["body"], side);
    // without the package path the OBJ is left out too, naming the package
    let stderr = succeeded(&rbd_sim(&[
        "compare",
        "--scenario",
        &scenario_file,
        "--out",
        &out,
        "--no-csv",
        "--report",
        &page,
    ]));
    assert!(
        stderr.contains("package 'fixture_meshes' is unknown"),
        "{stderr}"
    );
    // a bad package path is refused by name
    let bad = rbd_sim(&[
        "compare",
        "--scenario",
        &scenario_file,
        "--package-path",
        "nodir",
    ]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("NAME=DIR"));
}

#[test]
fn a_sweep_report_reruns_its_worst_runs_alone() {
    let out = out_dir("report-sweep");
    let spec = Path::new(&out).join("spec.json");
    let spec_json = serde_json::json!({
        "name": "report-sweep",
        "scenario": root().join("scenarios/paper.json"),
        "methods": ["minimum-norm", "stability-switching"],
        "samples": 3,
        "seed": 11,
        "q0": {"around_deg": [180, -90, 0], "spread_deg": 20}
    });
    std::fs::write(&spec, spec_json.to_string()).unwrap();
    let sweep_out = format!("{out}/sweep");
    let page = format!("{out}/sweep.html");
    let spec_file = spec.display().to_string();
    succeeded(&rbd_sim(&[
        "sweep",
        "--spec",
        &spec_file,
        "--out",
        &sweep_out,
        "--threads",
        "1",
        "--report",
        &page,
        "--worst",
        "2",
    ]));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("status.svg") || html.contains("<svg"));
    let commands: Vec<String> = html
        .split("<td class=\"command\">")
        .skip(1)
        .map(|s| s[..s.find("</td>").unwrap()].replace("&quot;", "\""))
        .collect();
    // two methods, two worst runs each
    assert_eq!(commands.len(), 4);
    let spec = rbd_sim::sweep::Spec::from_file(&spec).unwrap();
    let (table, _) = rbd_sim::sweep::summary::read_rows(&spec, Path::new(&sweep_out)).unwrap();
    let ids = rbd_sim::sweep::table::strings(&table, "run_id");
    let peaks = rbd_sim::sweep::table::floats(&table, "peak_torque");
    for command in &commands[..2] {
        let words: Vec<&str> = command.split_whitespace().collect();
        assert_eq!(words[..2], ["rbd-sim", "sweep"]);
        let run_id = words[words.iter().position(|w| *w == "--rerun").unwrap() + 1];
        succeeded(&rbd_sim(&words[1..]));
        // the rerun is that row's run: the same peak torque, to the last bit
        let folder = words[words.iter().position(|w| *w == "--out").unwrap() + 1];
        // the run's scenario folder under --out: the only subfolder
        let scenario_folder = std::fs::read_dir(folder)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.is_dir())
            .unwrap();
        let summary: Value = serde_json::from_str(
            &std::fs::read_to_string(scenario_folder.join("summary.json")).unwrap(),
        )
        .unwrap();
        let row = ids.iter().position(|id| *id == run_id).unwrap();
        assert_eq!(summary[0]["peak_torque"].as_f64(), peaks[row], "{run_id}");
        let report = words[words.iter().position(|w| *w == "--report").unwrap() + 1];
        assert!(scene_of(&std::fs::read_to_string(report).unwrap())["runs"].is_array());
    }
    let unknown = rbd_sim(&[
        "sweep", "--spec", &spec_file, "--out", &out, "--rerun", "ffff",
    ]);
    assert!(!unknown.status.success());
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("--rerun ffff: no run"));
}
