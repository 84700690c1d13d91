//! `--report FILE.html` and `--package-path NAME=DIR`, shared by `run`, `compare` and `sweep`:
//! the HTML page comes from [`rbd_sim::report`]; this module only writes it and tells what it
//! left out.

use std::path::{Path, PathBuf};

use clap::Args;
use rbd_sim::report::{PackagePaths, Page, ReportError, ReportOptions};

/// The report options of the commands that run scenarios.
#[derive(Args, Clone, Debug, Default)]
pub struct ReportArgs {
    /// Also write one self-contained HTML page: the summary, the figures and a 3-D replay of
    /// every run (docs/report.md).
    #[arg(long, value_name = "FILE.html")]
    pub report: Option<PathBuf>,
    /// Where the meshes of `package://NAME/…` live; repeat for several packages
    /// (`ROS_PACKAGE_PATH` is searched after them).
    #[arg(long = "package-path", value_name = "NAME=DIR", value_parser = PackagePaths::parse_entry)]
    pub package_paths: Vec<(String, PathBuf)>,
}

impl ReportArgs {
    /// The options the page is made with.
    pub fn options(&self) -> ReportOptions {
        ReportOptions {
            packages: PackagePaths::new(self.package_paths.clone()),
            ..ReportOptions::default()
        }
    }
}

/// Writes `page` (made for the report at `path`) and prints its warnings and its size.
pub fn write_report(page: Result<Page, ReportError>, path: &Path) -> Result<(), String> {
    let page = page.map_err(|e| format!("--report {}: {e}", path.display()))?;
    for w in &page.warnings {
        eprintln!("warning: report: {w}");
    }
    if let Some(folder) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(folder)
            .map_err(|e| format!("{}: cannot create folder: {e}", folder.display()))?;
    }
    std::fs::write(path, &page.html).map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!(
        "report: {} ({:.2} MB)",
        path.display(),
        page.html.len() as f64 / 1e6
    );
    Ok(())
}
