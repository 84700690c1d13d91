//! The run figures hold what docs/scenarios.md ("Figures") promises: legends beside the data,
//! symlog axes for torques that span decades and log axes for the tracking error, tick labels
//! in scientific notation, two arm views for a spatial arm and one for a planar arm, the
//! shaded band beyond each distinct joint-limit pair, markers for limit violations and early
//! stops, the minors reduced on a 7-DOF arm to those that switch aspect most, the torque QPs'
//! panel (task residual, active constraints) on their runs only; no NaN, infinite or
//! off-canvas coordinate, on runs that complete, diverge or stop at a limit.

use std::path::{Path, PathBuf};

use rbd_resolve::Strategy;
use rbd_sim::plot::{BAND_OPACITY, MAX_MINORS_DRAWN, comparison_figure, run_figure};
use rbd_sim::{Prepared, RunResult, Scenario, Status, run};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// A shipped scenario with the text `from` replaced by `to`.
fn prepared(file: &str, (from, to): (&str, &str)) -> Prepared {
    let text = std::fs::read_to_string(scenarios().join(file)).unwrap();
    assert!(text.contains(from));
    let text = text.replace(from, to);
    let scenario = Scenario::from_json(&text, &scenarios(), "test").unwrap();
    Prepared::new(scenario, file).unwrap()
}

fn method(name: &str) -> Strategy {
    rbd_sim::scenario::parse_method(&serde_json::Value::from(name)).unwrap()
}

/// The run's figure, as SVG text.
fn figure(prepared: &Prepared, result: &RunResult, name: &str) -> Svg {
    let dir = std::env::temp_dir().join(format!("rbd-figures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.svg"));
    run_figure(prepared, result, &path).unwrap();
    Svg::read(&path)
}

/// The few SVG facts the tests read.
struct Svg {
    text: String,
    width: f64,
    height: f64,
}

/// The value of attribute `name` in the element text `element`.
fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = element.find(&key)? + key.len();
    let len = element[start..].find('"')?;
    Some(&element[start..start + len])
}

impl Svg {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let head = text.split('>').next().unwrap().to_owned();
        let dim = |k| attribute(&head, k).unwrap().parse::<f64>().unwrap();
        let (width, height) = (dim("width"), dim("height"));
        Self {
            text,
            width,
            height,
        }
    }

    /// The start tags of the elements `tag` (`polyline`, `rect`, …).
    fn elements<'a>(&'a self, tag: &str) -> Vec<&'a str> {
        let open = format!("<{tag} ");
        self.text
            .match_indices(&open)
            .map(|(i, _)| {
                let end = self.text[i..].find('>').unwrap();
                &self.text[i..i + end]
            })
            .collect()
    }

    /// Every polyline as its points.
    fn polylines(&self) -> Vec<Vec<(f64, f64)>> {
        self.elements("polyline")
            .iter()
            .map(|e| {
                attribute(e, "points")
                    .unwrap()
                    .split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect()
            })
            .collect()
    }

    /// Every text element as (x, y, content).
    fn texts(&self) -> Vec<(f64, f64, String)> {
        self.text
            .match_indices("<text ")
            .map(|(i, _)| {
                let rest = &self.text[i..];
                let tag_end = rest.find('>').unwrap();
                let tag = &rest[..tag_end];
                let body_end = rest.find("</text>").unwrap();
                let body = rest[tag_end + 1..body_end].trim().to_owned();
                let num = |k| attribute(tag, k).unwrap().parse::<f64>().unwrap();
                (num("x"), num("y"), body)
            })
            .collect()
    }

    fn has_text(&self, content: &str) -> bool {
        self.texts().iter().any(|(_, _, t)| t == content)
    }

    fn has_text_containing(&self, part: &str) -> bool {
        self.texts().iter().any(|(_, _, t)| t.contains(part))
    }

    /// Every number in a coordinate attribute or a points list is finite and on the canvas.
    fn assert_coordinates_on_canvas(&self) {
        assert!(!self.text.contains("NaN") && !self.text.contains("inf\""));
        for line in self.polylines() {
            for (x, y) in line {
                assert!(
                    (0.0..=self.width).contains(&x) && (0.0..=self.height).contains(&y),
                    "point ({x}, {y}) off the {}×{} canvas",
                    self.width,
                    self.height
                );
            }
        }
        for tag in ["rect", "circle", "text", "line"] {
            for e in self.elements(tag) {
                for key in [
                    "x", "y", "cx", "cy", "x1", "y1", "x2", "y2", "width", "height",
                ] {
                    if let Some(v) = attribute(e, key) {
                        let v: f64 = v.parse().unwrap();
                        assert!(v.is_finite() && v.abs() <= self.width.max(self.height));
                    }
                }
            }
        }
    }

    /// No legend label lies inside the bounding box of a data curve (a polyline of more than
    /// 20 points): the legends sit beside the plot areas.
    fn assert_legends_beside_the_data(&self, labels: &[&str]) {
        let boxes: Vec<(f64, f64, f64, f64)> = self
            .polylines()
            .into_iter()
            .filter(|l| l.len() > 20)
            .map(|l| {
                l.iter().fold(
                    (
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                    ),
                    |(x0, x1, y0, y1), &(x, y)| (x0.min(x), x1.max(x), y0.min(y), y1.max(y)),
                )
            })
            .collect();
        assert!(!boxes.is_empty());
        let texts = self.texts();
        for label in labels {
            let placed: Vec<_> = texts.iter().filter(|(_, _, t)| t == label).collect();
            assert!(!placed.is_empty(), "legend label {label} not drawn");
            for (x, y, _) in placed {
                for (x0, x1, y0, y1) in &boxes {
                    assert!(
                        !(x0 <= x && x <= x1 && y0 <= y && y <= y1),
                        "legend label {label} at ({x}, {y}) lies on a curve's box \
                         ({x0}..{x1}, {y0}..{y1})"
                    );
                }
            }
        }
    }
}

#[test]
fn planar_paper_figures_have_one_view_log_error_and_symlog_torques_when_they_spike() {
    let paper = prepared("paper.json", ("", ""));
    // Hollerbach–Suh's spikes reach 10⁵ N·m over a median of tens: symlog
    let spiky = run(&paper, Strategy::HollerbachSuh, None, None).unwrap();
    let svg = figure(&paper, &spiky, "paper-hs");
    svg.assert_coordinates_on_canvas();
    assert!(svg.has_text("arm motion, x–y view"));
    assert!(!svg.has_text_containing("x–z view"));
    assert!(svg.has_text("joint torques (symlog scale)"));
    assert!(svg.has_text("tracking error (log scale)"));
    // decades as tick labels: 10⁴ on the torque axis, 10⁻… on the error axis
    assert!(svg.has_text("10⁴") && svg.has_text("−10⁴"));
    assert!(svg.has_text_containing("10⁻"));
    assert!(
        !svg.has_text_containing("0000"),
        "a long plain number is left"
    );
    assert!(svg.has_text("desired path"));
    svg.assert_legends_beside_the_data(&["joint1", "joint2", "joint3", "θ̇h·θ̈h"]);
    let switches = spiky.summary.aspect_switches.as_ref().unwrap().len();
    assert!(switches > 1 && svg.has_text_containing("aspect switch"));

    // the pseudoinverse stays within a decade or two: linear torques, and no limit band on
    // continuous joints
    let smooth = run(&paper, Strategy::MinimumNorm, None, None).unwrap();
    let svg = figure(&paper, &smooth, "paper-mn");
    svg.assert_coordinates_on_canvas();
    assert!(svg.has_text("joint torques"));
    assert!(!svg.has_text("joint torques (symlog scale)"));
    let band = format!("opacity=\"{BAND_OPACITY}\"");
    assert_eq!(
        svg.elements("rect")
            .iter()
            .filter(|r| r.contains(&band))
            .count(),
        0
    );
    // the three minors of the planar arm, all drawn
    for d in ["δ1 (1-2)", "δ2 (2-3)", "δ3 (3-1)"] {
        assert!(svg.has_text(d), "{d}");
    }
}

#[test]
fn a_diverged_spatial_run_has_two_views_limit_bands_markers_and_few_minors() {
    let iiwa = prepared("iiwa-position.json", ("", ""));
    let result = run(&iiwa, method("damped-null-space"), None, None).unwrap();
    assert_eq!(
        result.summary.status,
        Status::Diverged,
        "the case this test needs"
    );
    assert!(result.summary.limit_violations_by_kind.position > 0);
    let svg = figure(&iiwa, &result, "iiwa-diverged");
    svg.assert_coordinates_on_canvas();
    assert!(svg.has_text("arm motion, x–y view") && svg.has_text("arm motion, x–z view"));
    assert!(svg.has_text("z [m]"));
    assert!(svg.has_text("desired path"));
    // one shaded band below and one above each distinct (lower, upper) pair of the model
    let mut pairs: Vec<(f64, f64)> = Vec::new();
    for j in iiwa.model.joints() {
        let p = (j.limits.lower, j.limits.upper);
        if !pairs.contains(&p) {
            pairs.push(p);
        }
    }
    assert_eq!(
        pairs.len(),
        3,
        "iiwa: joints 1/3/5, 2/4/6 and 7 share limits"
    );
    let band = format!("opacity=\"{BAND_OPACITY}\"");
    let bands = svg.elements("rect");
    let bands: Vec<_> = bands.iter().filter(|r| r.contains(&band)).collect();
    assert_eq!(bands.len(), 2 * pairs.len());
    // markers: q outside its limits, the first violation, the stop
    assert!(svg.has_text("q outside its limits"));
    assert!(svg.has_text("first limit violation"));
    assert!(svg.has_text("diverged"));
    assert!(svg.has_text("± effort of several joints"));
    // 427 aspect switches: ticks along the top, not lines across the curves
    assert!(svg.has_text_containing("aspect switch ×") && svg.has_text_containing("(ticks)"));
    // 35 minors, 17 structurally zero: the 6 nearest zero among the others
    let drawn = svg
        .texts()
        .iter()
        .filter(|(_, _, t)| t.starts_with('δ') && t.contains('('))
        .count();
    assert_eq!(drawn, MAX_MINORS_DRAWN);
    assert!(svg.has_text_containing(&format!("the {MAX_MINORS_DRAWN} of 35 that switch most")));
    // those are the minors with the most aspect switches in the summary
    let mut counts = [0usize; 35];
    for a in result.summary.aspect_switches.as_ref().unwrap() {
        counts[a.minor - 1] += 1;
    }
    let drawn: Vec<usize> = svg
        .texts()
        .iter()
        .filter_map(|(_, _, t)| {
            let number = t.strip_prefix('δ')?.split_once(" (")?.0;
            number.parse::<usize>().ok().map(|i| i - 1)
        })
        .collect();
    assert_eq!(drawn.len(), MAX_MINORS_DRAWN);
    let least_drawn = drawn.iter().map(|&i| counts[i]).min().unwrap();
    let most_left = (0..35)
        .filter(|i| !drawn.contains(i))
        .map(|i| counts[i])
        .max()
        .unwrap();
    assert!(
        least_drawn >= most_left && least_drawn > 0,
        "{counts:?}, drawn {drawn:?}"
    );
    let names: Vec<String> = iiwa.model.joint_names().map(str::to_owned).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    svg.assert_legends_beside_the_data(&names);
}

#[test]
fn a_run_stopped_at_a_limit_and_the_comparison_draw_without_panicking() {
    let iiwa = prepared(
        "iiwa-position.json",
        (r#""joint_limits": "report""#, r#""joint_limits": "stop""#),
    );
    let stopped = run(&iiwa, method("unweighted-null-space"), None, None).unwrap();
    assert_eq!(stopped.summary.status, Status::LimitReached);
    let svg = figure(&iiwa, &stopped, "iiwa-stopped");
    svg.assert_coordinates_on_canvas();
    assert!(svg.has_text("stopped at a limit"));

    let completed = run(&iiwa, Strategy::MinimumNorm, None, None).unwrap();
    let dir = std::env::temp_dir().join(format!("rbd-figures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("torques.svg");
    comparison_figure(&iiwa, &[completed, stopped], &path).unwrap();
    let svg = Svg::read(&path);
    svg.assert_coordinates_on_canvas();
    assert!(svg.has_text("run stopped early"));
    assert!(svg.has_text_containing("10"));
    svg.assert_legends_beside_the_data(&["minimum-norm", "unweighted-null-space"]);
}

#[test]
fn torque_qp_runs_have_a_residual_and_active_constraint_panel_and_other_runs_do_not() {
    let iiwa = prepared("iiwa-limits.json", ("", ""));
    let plain = run(&iiwa, Strategy::MinimumNorm, None, None).unwrap();
    assert!(
        plain.record.qp.is_empty(),
        "a non-QP run records no QP samples"
    );
    let plain_svg = figure(&iiwa, &plain, "iiwa-limits-mn");
    assert!(!plain_svg.has_text_containing("task residual"));
    assert!(!plain_svg.has_text("active constraints"));

    for name in ["stability-qp", "tsid-qp"] {
        let result = run(&iiwa, method(name), None, None).unwrap();
        let record = &result.record;
        // one QP sample per kept step, and they are the steps the summary counts
        assert_eq!(record.qp.len(), record.len(), "{name}");
        let qp = result.summary.torque_qp.expect("a QP run's summary");
        assert_eq!(record.stride, 1, "{name}: every step kept");
        assert_eq!(qp.steps, record.len(), "{name}");
        let stability = record.qp.iter().filter(|s| s.stability_active).count();
        assert_eq!(stability, qp.stability_active, "{name}");
        let torque = record.qp.iter().filter(|s| s.torque_rows > 0).count();
        assert_eq!(torque, qp.torque_active, "{name}");
        let bounds = record.qp.iter().filter(|s| s.acceleration_rows > 0).count();
        assert_eq!(bounds, qp.acceleration_active, "{name}");
        let largest = record.qp.iter().fold(0.0f64, |m, s| m.max(s.task_residual));
        assert_eq!(largest, qp.max_task_residual, "{name}");

        let svg = figure(&iiwa, &result, name);
        svg.assert_coordinates_on_canvas();
        assert!(
            svg.has_text("torque QP: task residual ‖Jθ̈ − r‖ (log scale)"),
            "{name}"
        );
        assert!(svg.has_text("active constraints"), "{name}");
        svg.assert_legends_beside_the_data(&[
            "‖Jθ̈ − r‖",
            "torque limits",
            "acceleration bounds",
            "stability row",
        ]);
        // a spatial arm's figure had a free cell: the panel takes it, the size is unchanged
        assert_eq!(
            (svg.width, svg.height),
            (plain_svg.width, plain_svg.height),
            "{name}"
        );
    }
    // stability-qp holds its stability row at every step but the first on this scenario
    // (docs/methods.md): the panel's third count is not empty
    let result = run(&iiwa, method("stability-qp"), None, None).unwrap();
    assert!(result.record.qp.iter().skip(1).all(|s| s.stability_active));

    // a planar arm's figure gains a row of panels
    let paper = prepared("paper.json", ("", ""));
    let qp = run(&paper, method("stability-qp"), None, None).unwrap();
    let plain = run(&paper, Strategy::MinimumNorm, None, None).unwrap();
    let (qp_svg, plain_svg) = (
        figure(&paper, &qp, "paper-qp"),
        figure(&paper, &plain, "paper-mn-qp-test"),
    );
    qp_svg.assert_coordinates_on_canvas();
    assert!(qp_svg.has_text("active constraints"));
    assert!(qp_svg.height > plain_svg.height);
}
