//! The errors of one URDF file, collected across the reader's passes up to [`MAX_ERRORS`].

use crate::error::{UrdfError, UrdfErrorKind};

use super::options::MAX_ERRORS;

/// The errors found in one file: the first [`MAX_ERRORS`], and a count of the rest.
#[derive(Default)]
pub(super) struct Errors {
    pub(super) list: Vec<UrdfErrorKind>,
    omitted: usize,
}

impl Errors {
    pub(super) fn push(&mut self, error: UrdfErrorKind) {
        if self.list.len() < MAX_ERRORS {
            self.list.push(error);
        } else {
            self.omitted += 1;
        }
    }

    /// The value of `result`, or `None` with its error kept.
    pub(super) fn ok<T>(&mut self, result: Result<T, UrdfErrorKind>) -> Option<T> {
        result.map_err(|e| self.push(e)).ok()
    }

    /// Errors found so far, listed or not.
    pub(super) fn count(&self) -> usize {
        self.list.len() + self.omitted
    }

    pub(super) fn is_empty(&self) -> bool {
        self.count() == 0
    }

    pub(super) fn into_error(self, file: String) -> UrdfError {
        let mut list = self.list.into_iter();
        UrdfError {
            file,
            // a failed build always holds an error
            kind: Box::new(list.next().unwrap_or(UrdfErrorKind::NoLinks)),
            more: list.collect(),
            omitted: self.omitted,
        }
    }
}
