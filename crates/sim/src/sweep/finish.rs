//! The end of a sweep: the rows of every chunk file read back, `summary.json` written and the
//! figures drawn. It sits above [`summary`] and `plot`, which
//! both read the rows and neither of which calls the other.

use std::path::Path;

use crate::sweep::error::SweepError;
use crate::sweep::spec::Spec;
use crate::sweep::summary::{self, SweepSummary};

/// Reads the rows in `out`, writes `summary.json` and the figures, returns the summary.
pub fn finish(spec: &Spec, out: &Path) -> Result<SweepSummary, SweepError> {
    let (table, files) = summary::read_rows(spec, out)?;
    let summary = summary::summarise(spec, &table, files);
    let text = serde_json::to_string_pretty(&summary).map_err(SweepError::Serialize)?;
    crate::sweep::manifest::write_atomic(&out.join("summary.json"), &(text + "\n"))?;
    crate::sweep::plot::figures(spec, &table, &summary, out)?;
    Ok(summary)
}
