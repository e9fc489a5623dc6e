//! The chart interface `examples/comfort` and `tests/comfort_vehicle.rs`
//! were written against, as a thin layer over `lumped::plot` (included with
//! `#[path]`). New code calls `lumped::plot` directly; what remains here is
//! the file name carried in the chart and the `target/<example>` directory.

#![allow(dead_code, unused_imports)] // each includer uses the part it needs

use std::path::{Path, PathBuf};

pub use lumped::plot::{Band, Curve, Marker, PlotError, log_tick, points, tick};

/// A chart and the file name it is written to.
pub struct Chart<'a> {
    pub file: &'a str,
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x_log: bool,
    pub y_log: bool,
    pub x_names: &'a [&'a str],
    pub bands: &'a [Band<'a>],
    pub markers: &'a [Marker<'a>],
}

impl<'a> Chart<'a> {
    /// A linear chart without bands, markers or names.
    pub fn new(file: &'a str, title: &'a str, x_label: &'a str, y_label: &'a str) -> Self {
        let c = lumped::plot::Chart::new(title, x_label, y_label);
        Self {
            file,
            title: c.title,
            x_label: c.x_label,
            y_label: c.y_label,
            x_log: c.x_log,
            y_log: c.y_log,
            x_names: c.x_names,
            bands: c.bands,
            markers: c.markers,
        }
    }

    /// Both axes logarithmic.
    pub fn log_log(self) -> Self {
        Self {
            x_log: true,
            y_log: true,
            ..self
        }
    }
}

/// The directory of an example's plots, `target/<example>` (or under
/// `$CARGO_TARGET_DIR`), created if needed.
pub fn plot_dir(example: &str) -> Result<PathBuf, PlotError> {
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| PathBuf::from("target"), PathBuf::from);
    lumped::plot::plot_dir(target.join(example))
}

/// Draws the curves into `dir/chart.file` with `lumped::plot::lines`;
/// returns the path written (the boxed error the includers return).
pub fn draw(
    dir: &Path,
    chart: &Chart,
    curves: &[Curve],
) -> Result<PathBuf, Box<dyn std::error::Error>> {
    let path = dir.join(chart.file);
    let lib = lumped::plot::Chart {
        title: chart.title,
        x_label: chart.x_label,
        y_label: chart.y_label,
        x_log: chart.x_log,
        y_log: chart.y_log,
        x_names: chart.x_names,
        bands: chart.bands,
        markers: chart.markers,
    };
    lumped::plot::lines(&path, &lib, curves)?;
    Ok(path)
}
