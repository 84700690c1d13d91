//! The page of a run or a comparison: title, the 3-D replay, the summary table, the figures
//! (each time panel's axis noted for the replay's time cursor), the scene's JSON and the
//! script.

use std::fmt::Write;

use super::assets::{REPORT_CSS, REPORT_JS, import_map};
use super::replay::scene;
use super::{Page, ReportError, ReportOptions};
use crate::plot::{
    TimeAxis, comparison_figure_svg, palette, run_figure_svg, scale::tick_label, time_axes_of,
};
use crate::prepared::Prepared;
use crate::recorder::Summary;
use crate::simulate::RunResult;

/// The page of one run: [`comparison_report`] of that run alone.
pub fn run_report(
    prepared: &Prepared,
    result: &RunResult,
    options: &ReportOptions,
) -> Result<Page, ReportError> {
    comparison_report(prepared, std::slice::from_ref(result), options)
}

/// The page of the runs `results` of `prepared` (one per method, in the scenario's order):
/// the replay of every run overlaid, the summary table, the comparison figure (several runs)
/// and each run's figure.
pub fn comparison_report(
    prepared: &Prepared,
    results: &[RunResult],
    options: &ReportOptions,
) -> Result<Page, ReportError> {
    let mut warnings = Vec::new();
    let colors: Vec<String> = palette(results.len())
        .iter()
        .map(|c| format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2))
        .collect();
    let scene = scene(
        prepared,
        results,
        &colors,
        &options.packages,
        options.replay,
        &mut warnings,
    )?;
    let scenario = &prepared.scenario;
    let mut body = String::new();
    let _ = writeln!(
        body,
        "<header><h1>{}</h1><p>{} · robot <b>{}</b> ({} DOF) · {} s · tip frame <code>{}</code></p>\
         <p class=\"note\">{}</p></header>",
        escape(&scenario.name),
        if results.len() == 1 {
            "one run".to_owned()
        } else {
            format!("{} methods", results.len())
        },
        escape(prepared.model.name()),
        prepared.model.nv(),
        tick_label(scenario.duration),
        escape(&scenario.tip_frame),
        escape(&scenario.description),
    );
    body.push_str(REPLAY_HTML);
    body.push_str("<section><h2>Summary</h2>\n");
    body.push_str(&summary_table(
        &results.iter().map(|r| &r.summary).collect::<Vec<_>>(),
        &colors,
    ));
    body.push_str("</section>\n<section><h2>Figures</h2>\n");
    if results.len() > 1 {
        let (svg, axes) = time_axes_of(|| comparison_figure_svg(prepared, results));
        body.push_str(&figure(
            &svg?,
            &axes,
            None,
            "largest joint torque of each method",
        ));
    }
    for (result, color) in results.iter().zip(&colors) {
        let (svg, axes) = time_axes_of(|| run_figure_svg(prepared, result));
        body.push_str(&figure(
            &svg?,
            &axes,
            Some(color),
            &format!("{}: the run's panels", result.summary.method),
        ));
    }
    body.push_str("</section>\n");
    let json = serde_json::to_string(&scene).unwrap_or_else(|_| "null".to_owned());
    let _ = writeln!(
        body,
        "<script type=\"application/json\" id=\"scene\">{}</script>\n\
         <script type=\"module\">\n{REPORT_JS}</script>",
        script_safe(&json)
    );
    let title = format!("{} — rbd report", scenario.name);
    Ok(Page {
        html: document(&title, &import_map(), &body),
        warnings,
    })
}

/// The replay's viewer and controls (report.js fills them).
const REPLAY_HTML: &str = r#"<section id="replay"><h2>Replay</h2>
<div id="viewer"></div>
<div id="controls">
<button id="play" type="button" title="play / pause (space)">pause</button>
<input id="time" type="range" min="0" max="1" step="any" value="0" aria-label="time">
<span id="clock">0.000 s</span>
<label>speed <select id="speed"><option>0.1</option><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option><option>4</option></select></label>
</div>
<div id="methods"></div>
<p class="note">Drag to orbit, wheel to zoom, right-drag to pan. The page opens at <code>#t=SECONDS&amp;paused</code> paused at that instant. Click a time panel to jump there.</p>
</section>
"#;

/// A whole HTML document: `head` (besides the title, style and error capture) and `body`.
pub(super) fn document(title: &str, head: &str, body: &str) -> String {
    format!(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>\n{REPORT_CSS}</style>\n{STATUS_SCRIPT}{head}</head>\n\
         <body>\n{body}<pre id=\"status\">loading</pre>\n</body>\n</html>\n",
        escape(title)
    )
}

/// Runs first: records uncaught errors, rejected promises and `console.error` calls in
/// `#status` (`ok …` once the page is drawn, `error: …` otherwise), which a headless browser's
/// `--dump-dom` shows a test.
const STATUS_SCRIPT: &str = r#"<script>
window.reportErrors = [];
window.reportStatus = function (text) {
  var e = document.getElementById('status');
  var status = window.reportErrors.length ? 'error: ' + window.reportErrors.join(' | ') : text;
  if (e) e.textContent = status; else window.reportPending = status;
};
window.addEventListener('error', function (e) { window.reportErrors.push(String(e.message)); window.reportStatus(''); });
window.addEventListener('unhandledrejection', function (e) { window.reportErrors.push('unhandled rejection: ' + e.reason); window.reportStatus(''); });
(function () {
  var original = console.error;
  console.error = function () {
    window.reportErrors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
    window.reportStatus('');
    return original.apply(console, arguments);
  };
})();
</script>
"#;

/// A figure inline, its time axes in `data-axes` (pixels of the SVG) for the time cursor.
pub(super) fn figure(svg: &str, axes: &[TimeAxis], color: Option<&str>, caption: &str) -> String {
    // the SVG inline, without an XML declaration
    let svg = match svg.find("<svg") {
        Some(at) => &svg[at..],
        None => svg,
    };
    let axes = serde_json::to_string(axes).unwrap_or_else(|_| "[]".to_owned());
    let swatch = color.map_or_else(String::new, |c| {
        format!("<span class=\"swatch\" style=\"background:{c}\"></span>")
    });
    format!(
        "<figure class=\"plot\" data-axes=\"{}\">{svg}<figcaption>{swatch}{}</figcaption></figure>\n",
        escape(&axes),
        escape(caption)
    )
}

/// The summary table, one row per run, each method with its colour.
fn summary_table(summaries: &[&Summary], colors: &[String]) -> String {
    let mut t = String::from(
        "<table class=\"summary\"><thead><tr><th>method</th><th>status</th>\
         <th>peak |τ| [N·m]</th><th>at t [s]</th><th>joint</th><th>RMS τ [N·m]</th>\
         <th>max position error [m]</th><th>final position error [m]</th>\
         <th>max orientation error [rad]</th><th>steps outside limits</th><th>notes</th></tr>\
         </thead><tbody>\n",
    );
    let opt = |x: Option<f64>| x.map_or_else(|| "—".to_owned(), tick_label);
    for (s, color) in summaries.iter().zip(colors) {
        let _ = writeln!(
            t,
            "<tr><td><span class=\"swatch\" style=\"background:{color}\"></span>{}</td>\
             <td class=\"{}\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&s.method),
            s.status.as_str(),
            s.status.as_str(),
            tick_label(s.peak_torque),
            tick_label(s.peak_torque_time),
            escape(&s.peak_torque_joint),
            tick_label(s.rms_torque),
            opt(s.max_position_error),
            opt(s.final_position_error),
            opt(s.max_orientation_error),
            s.limit_violations,
            escape(&s.notes.join("; ")),
        );
    }
    t.push_str("</tbody></table>\n");
    t
}

/// `text` with `&`, `<`, `>` and `"` escaped, for HTML text and attribute values.
pub(super) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// JSON that a `<script>` element can hold: `</` (which could close it) written `<\/` and `<!--`
/// written `<\u0021--`, the same strings to a JSON reader.
pub(super) fn script_safe(json: &str) -> String {
    json.replace("</", "<\\/").replace("<!--", "<\\u0021--")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_text_and_script_content() {
        assert_eq!(escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
        let json = r#"{"name":"</script><!--"}"#;
        let safe = script_safe(json);
        assert!(!safe.contains("</") && !safe.contains("<!--"));
        let back: serde_json::Value = serde_json::from_str(&safe).unwrap();
        assert_eq!(back["name"], "</script><!--");
    }
}
