//! SVG plots of the library's results (cargo feature `plot`): Bode
//! diagrams and transmissibilities of a [`FrequencyResponse`](crate::FrequencyResponse),
//! road spectra over the ISO 8608 classes, time histories of a simulation,
//! weighted accelerations against speed over the ISO 2631-1 comfort bands,
//! mode shapes; and the line chart they are drawn as, for anything else.
//!
//! Every function writes one SVG file at the path it is given and returns
//! [`PlotError`] rather than panicking. Axes are named with their units;
//! the x axis spans the data exactly; logarithmic axes leave out points
//! that are not positive; tick labels never read `-0`.
//!
//! The feature is off by default, so a build without it compiles no
//! plotting code: `lumped = { version = "0.1", features = ["plot"] }`.
//!
//! # Examples
//!
//! ```
//! use lumped_model::plot::{self, Band, Chart, Curve};
//!
//! let t: Vec<f64> = (0..=200).map(|k| k as f64 * 0.01).collect();
//! let travel = Curve { name: "travel", points: t.iter().map(|&t| (t, 60.0 * (-t).exp() * (9.0 * t).sin())).collect() };
//! let stroke = [Band { label: "stroke +-50 mm", from: -50.0, to: 50.0 }];
//! let chart = Chart { bands: &stroke, ..Chart::new("Seat travel", "time t (s)", "travel (mm)") };
//! let dir = plot::plot_dir(std::env::temp_dir().join("lumped-plot-doc"))?;
//! plot::lines(dir.join("travel.svg"), &chart, &[travel])?;
//! # Ok::<(), plot::PlotError>(())
//! ```

mod chart;
mod error;
mod results;
mod ticks;

pub use chart::{Band, Chart, Curve, Marker, lines};
pub use error::PlotError;
pub use results::{
    TimeRecord, aw_speed, bode, comfort_bands, mode_shapes, road_psd, time_history,
    transmissibility,
};
pub use ticks::{log_tick, points, tick};

use std::path::{Path, PathBuf};

/// Creates the directory `dir` (and its parents) if needed and returns it,
/// to write plots into.
///
/// # Errors
///
/// [`PlotError::Io`] when the directory cannot be created.
///
/// # Examples
///
/// ```
/// let dir = lumped_model::plot::plot_dir(std::env::temp_dir().join("lumped-plots"))?;
/// assert!(dir.is_dir());
/// # Ok::<(), lumped_model::plot::PlotError>(())
/// ```
pub fn plot_dir(dir: impl AsRef<Path>) -> Result<PathBuf, PlotError> {
    let dir = dir.as_ref();
    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.to_owned(),
        source,
    })?;
    Ok(dir.to_owned())
}

#[cfg(test)]
mod tests;
