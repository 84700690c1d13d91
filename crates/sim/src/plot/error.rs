//! What can go wrong when a figure is drawn; below every figure module.

/// Why a figure could not be drawn (the caller knows the file's name).
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// plotters failed to lay out or draw a part of the figure, or to write the SVG file.
    #[error("cannot draw figure: {0}")]
    Draw(#[from] plotters::drawing::DrawingAreaErrorKind<std::io::Error>),
}
