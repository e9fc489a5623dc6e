//! The error of the plots.

use std::path::PathBuf;

/// Why a plot was not written.
///
/// Kept apart from [`crate::Error`]: the numerics' error is `Clone` and
/// `PartialEq` and never carries I/O, while a plot can fail in the file
/// system or the drawing backend.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::{self, Chart, PlotError};
///
/// let dir = std::env::temp_dir().join("lumped-plot-error-doc");
/// std::fs::create_dir_all(&dir).unwrap();
/// let err = plot::lines(dir.join("empty.svg"), &Chart::new("t", "x", "y"), &[]).unwrap_err();
/// assert!(matches!(err, PlotError::NoData { .. }));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// Nothing to draw: no curve, or no finite point (none positive on a
    /// logarithmic axis).
    #[error("plot `{}`: nothing to draw ({reason})", path.display())]
    NoData {
        /// The file that was to be written.
        path: PathBuf,
        /// What was missing.
        reason: String,
    },
    /// The drawing backend failed (most often the file could not be
    /// created: a missing directory, no permission).
    #[error("plot `{}`: {reason}", path.display())]
    Draw {
        /// The file that was to be written.
        path: PathBuf,
        /// The backend's message.
        reason: String,
    },
    /// A directory for the plots could not be created.
    #[error("plot directory `{}`: {source}", path.display())]
    Io {
        /// The directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A name or index asked of a result that it does not have (an output
    /// of a frequency response, a mode).
    #[error(transparent)]
    Model(#[from] crate::Error),
}
