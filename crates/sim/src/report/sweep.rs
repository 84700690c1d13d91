//! The page of a sweep: its summary per method, its figures (read back from the sweep's
//! folder, where `finish` drew them) and the worst runs of each method, each with the command
//! that reruns it alone (`rbd-sim sweep … --rerun RUN_ID`, which replays it with a report).

use std::fmt::Write;
use std::path::Path;

use super::page::{document, escape};
use super::{Page, ReportError};
use crate::plot::scale::tick_label;
use crate::sweep::Spec;
use crate::sweep::summary::{read_rows, summarise};
use crate::sweep::table::{Table, floats, strings};

/// One of a method's worst runs.
#[derive(Clone, Debug, PartialEq)]
pub struct WorstRun {
    /// The method label.
    pub method: String,
    /// The row's `run_id`.
    pub run_id: String,
    /// Sample index.
    pub sample: u64,
    /// Grid point index.
    pub grid_point: u64,
    /// `diverged`, `limit-reached`, `failed` or `completed`.
    pub status: String,
    /// Largest |τᵢ|, N·m (`None` for a run not simulated).
    pub peak_torque: Option<f64>,
    /// Largest position error, m.
    pub max_position_error: Option<f64>,
    /// Why it stopped early or failed.
    pub reason: String,
}

/// Per method (in the spec's order), its `n` worst runs: those that stopped early (diverged,
/// then at a limit) or failed first, then by peak torque, largest first. Unreachable runs are
/// left out: no method was run on them.
pub fn worst_runs(spec: &Spec, table: &Table, n: usize) -> Vec<WorstRun> {
    let (method, run_id, status, reason) = (
        strings(table, "method"),
        strings(table, "run_id"),
        strings(table, "status"),
        strings(table, "reason"),
    );
    let (sample, grid_point) = (floats(table, "sample"), floats(table, "grid_point"));
    let (peak, error) = (
        floats(table, "peak_torque"),
        floats(table, "max_position_error"),
    );
    let rank = |status: &str| match status {
        "diverged" => 0,
        "limit-reached" => 1,
        "failed" => 2,
        _ => 3,
    };
    let mut out = Vec::new();
    for label in &spec.methods {
        let mut rows: Vec<usize> = (0..table.rows())
            .filter(|&i| method[i] == label && status[i] != "unreachable")
            .collect();
        rows.sort_by(|&a, &b| {
            let by_peak = peak[b]
                .unwrap_or(f64::INFINITY)
                .total_cmp(&peak[a].unwrap_or(f64::INFINITY));
            rank(status[a]).cmp(&rank(status[b])).then(by_peak)
        });
        out.extend(rows.into_iter().take(n).map(|i| WorstRun {
            method: label.clone(),
            run_id: run_id[i].to_owned(),
            sample: sample[i].unwrap_or(0.0) as u64,
            grid_point: grid_point[i].unwrap_or(0.0) as u64,
            status: status[i].to_owned(),
            peak_torque: peak[i],
            max_position_error: error[i],
            reason: reason[i].to_owned(),
        }));
    }
    out
}

/// The figures `finish` draws into a sweep's folder, those present.
const FIGURES: [(&str, &str); 4] = [
    ("status.svg", "how each method's runs ended"),
    ("peak_torque_cdf.svg", "distribution of the peak torque"),
    ("map_status.svg", "status over the sample's draws"),
    ("map_peak_torque.svg", "peak torque over the sample's draws"),
];

/// The page of the sweep `spec` (read from `spec_file`, as the user wrote it) whose rows and
/// figures are in `out`: the summary per method, the figures, and the `worst` worst runs of each
/// method with the command that reruns each one alone.
pub fn sweep_report(
    spec: &Spec,
    spec_file: &str,
    out: &Path,
    worst: usize,
) -> Result<Page, ReportError> {
    let (table, files) = read_rows(spec, out)?;
    let summary = summarise(spec, &table, files);
    let mut body = String::new();
    let _ = writeln!(
        body,
        "<header><h1>{} — sweep</h1><p>{} of {} runs ({} of {} chunks) · {} samples · {} \
         unreachable</p><p class=\"note\">{}</p></header>\n<section><h2>Summary</h2>\n\
         <table class=\"summary\"><thead><tr><th>method</th><th>runs</th><th>completed</th>\
         <th>diverged</th><th>limit reached</th><th>unreachable</th><th>failed</th>\
         <th>median peak |τ| [N·m]</th><th>95th percentile [N·m]</th></tr></thead><tbody>",
        escape(&summary.name),
        summary.runs,
        summary.expected_runs,
        summary.chunks_found,
        summary.chunks,
        spec.samples,
        summary.unreachable_samples,
        escape(&spec.description),
    );
    let opt = |x: Option<f64>| x.map_or_else(|| "—".to_owned(), tick_label);
    for (method, m) in &summary.by_method {
        let _ = writeln!(
            body,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td>{}</td><td>{}</td></tr>",
            escape(method),
            m.runs,
            m.completed,
            m.diverged,
            m.limit_reached,
            m.unreachable,
            m.failed,
            opt(m.peak_torque_median),
            opt(m.peak_torque_p95),
        );
    }
    body.push_str("</tbody></table></section>\n<section><h2>Figures</h2>\n");
    for (file, caption) in FIGURES {
        let path = out.join(file);
        if !path.exists() {
            continue;
        }
        let svg = std::fs::read_to_string(&path).map_err(|source| ReportError::Read {
            path: path.display().to_string(),
            source,
        })?;
        body.push_str(&super::page::figure(&svg, &[], None, caption));
    }
    let _ = writeln!(
        body,
        "</section>\n<section><h2>Worst runs</h2>\n<p class=\"note\">Per method, the {worst} \
         runs that stopped early or failed first, then the largest peak torques. Each command \
         reruns that one run alone (its CSV, figure and a report with its 3-D replay).</p>\n\
         <table class=\"worst\"><thead><tr><th>method</th><th>run id</th><th>sample</th>\
         <th>grid point</th><th>status</th><th>peak |τ| [N·m]</th><th>max position error [m]\
         </th><th>reason</th><th>rerun alone</th></tr></thead><tbody>"
    );
    for w in worst_runs(spec, &table, worst) {
        let _ = writeln!(
            body,
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td class=\"{}\">{}\
             </td><td>{}</td><td>{}</td><td>{}</td><td class=\"command\">{}</td></tr>",
            escape(&w.method),
            escape(&w.run_id),
            w.sample,
            w.grid_point,
            escape(&w.status),
            escape(&w.status),
            opt(w.peak_torque),
            opt(w.max_position_error),
            escape(&w.reason.chars().take(120).collect::<String>()),
            escape(&rerun_command(spec_file, out, &w.run_id)),
        );
    }
    body.push_str(
        "</tbody></table></section>\n<script>document.addEventListener('DOMContentLoaded', \
         function () { window.reportStatus('ok: sweep report'); });</script>\n",
    );
    Ok(Page {
        html: document(&format!("{} — rbd sweep report", summary.name), "", &body),
        warnings: Vec::new(),
    })
}

/// The command that reruns run `run_id` of the sweep alone, into `out/rerun-RUN_ID/`.
pub fn rerun_command(spec_file: &str, out: &Path, run_id: &str) -> String {
    let folder = out.join(format!("rerun-{run_id}"));
    let report = folder.join("report.html");
    format!(
        "rbd-sim sweep --spec {} --rerun {run_id} --out {} --report {}",
        shell_word(spec_file),
        shell_word(&folder.display().to_string()),
        shell_word(&report.display().to_string()),
    )
}

/// `word` as one shell word: as it is when it holds only safe characters, else single-quoted.
fn shell_word(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "-_./=:+@%,".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_owned()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_quote_what_the_shell_would_split() {
        let command = rerun_command("my specs/it's.json", Path::new("out/s"), "00ab");
        assert_eq!(
            command,
            "rbd-sim sweep --spec 'my specs/it'\\''s.json' --rerun 00ab --out out/s/rerun-00ab \
             --report out/s/rerun-00ab/report.html"
        );
    }
}
