//! The line chart every plot of this module is drawn as.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::PlotError;
use super::ticks::{log_tick, tick};

/// Width of every chart (SVG pixels).
const WIDTH: u32 = 900;
/// Height of one panel of a chart (SVG pixels).
const PANEL_HEIGHT: u32 = 540;

/// One curve: a legend name and its points `(x, y)`. Non-finite points are
/// left out when it is drawn.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::Curve;
///
/// let c = Curve { name: "y = x^2", points: (0..5).map(|i| (i as f64, (i * i) as f64)).collect() };
/// assert_eq!(c.points[2], (2.0, 4.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Curve<'a> {
    /// The name in the legend.
    pub name: &'a str,
    /// The points, in the order they are joined.
    pub points: Vec<(f64, f64)>,
}

/// A shaded horizontal band `[from, to]` of the y axis with a label (a
/// tolerance, the comfort bands of ISO 2631-1). It is clipped to the range
/// of the data and never widens it.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::Band;
///
/// let stroke = Band { label: "stroke", from: -50.0, to: 50.0 };
/// assert_eq!(stroke.to - stroke.from, 100.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band<'a> {
    /// The name in the legend.
    pub label: &'a str,
    /// Lower edge (y units).
    pub from: f64,
    /// Upper edge (y units, may be infinite).
    pub to: f64,
}

/// A marked point with a label (an impact, an optimum).
///
/// # Examples
///
/// ```
/// use lumped_model::plot::Marker;
///
/// let m = Marker { label: "impact", at: (0.42, 50.0) };
/// assert_eq!(m.at.0, 0.42);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker<'a> {
    /// The name in the legend.
    pub label: &'a str,
    /// Where, in data coordinates.
    pub at: (f64, f64),
}

/// Title, axes and decorations of a chart.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::{Band, Chart};
///
/// let bands = [Band { label: "limit", from: 0.0, to: 1.0 }];
/// let chart = Chart { bands: &bands, ..Chart::new("Travel", "time t (s)", "travel (mm)") };
/// assert!(!chart.x_log && chart.bands.len() == 1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chart<'a> {
    /// The caption.
    pub title: &'a str,
    /// The x axis' name, with its unit.
    pub x_label: &'a str,
    /// The y axis' name, with its unit.
    pub y_label: &'a str,
    /// Logarithmic x axis.
    pub x_log: bool,
    /// Logarithmic y axis.
    pub y_log: bool,
    /// Names of the integer x positions `0, 1, ...` (a categorical axis).
    pub x_names: &'a [&'a str],
    /// Shaded horizontal bands.
    pub bands: &'a [Band<'a>],
    /// Marked points.
    pub markers: &'a [Marker<'a>],
}

impl<'a> Chart<'a> {
    /// A chart with linear axes and no bands, markers or names.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::plot::Chart;
    ///
    /// let chart = Chart::new("Step", "time t (s)", "y (m)");
    /// assert_eq!(chart.x_label, "time t (s)");
    /// ```
    pub fn new(title: &'a str, x_label: &'a str, y_label: &'a str) -> Self {
        Self {
            title,
            x_label,
            y_label,
            x_log: false,
            y_log: false,
            x_names: &[],
            bands: &[],
            markers: &[],
        }
    }

    /// The same chart with both axes logarithmic.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::plot::Chart;
    ///
    /// let chart = Chart::new("PSD", "f (Hz)", "G (m^2/Hz)").log_log();
    /// assert!(chart.x_log && chart.y_log);
    /// ```
    pub fn log_log(self) -> Self {
        Self {
            x_log: true,
            y_log: true,
            ..self
        }
    }
}

/// Draws `curves` on `chart` into the SVG file `path`.
///
/// The x axis spans the data exactly; the y axis the data and the markers
/// with a 5 % margin. Points that are not finite, or not positive on a
/// logarithmic axis, are left out.
///
/// # Errors
///
/// [`PlotError::NoData`] when no curve has a point to draw;
/// [`PlotError::Draw`] when the file cannot be written.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::{self, Chart, Curve};
///
/// let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
/// let decay = Curve { name: "exp(-3t)", points: t.iter().map(|&t| (t, (-3.0 * t).exp())).collect() };
/// let path = std::env::temp_dir().join("lumped-plot-lines-doc.svg");
/// plot::lines(&path, &Chart::new("Decay", "time t (s)", "y (-)"), &[decay])?;
/// assert!(std::fs::read_to_string(&path).unwrap().contains("Decay"));
/// # Ok::<(), plot::PlotError>(())
/// ```
pub fn lines(path: impl AsRef<Path>, chart: &Chart, curves: &[Curve]) -> Result<(), PlotError> {
    draw_panels(
        path.as_ref(),
        &[Panel {
            chart,
            curves,
            areas: &[],
        }],
    )
}

/// A shaded polygon in data coordinates (a sloped band) with a label.
pub(super) struct Area {
    pub label: String,
    pub polygon: Vec<(f64, f64)>,
}

/// One panel of a file: a chart, its curves and its shaded polygons.
pub(super) struct Panel<'a> {
    pub chart: &'a Chart<'a>,
    pub curves: &'a [Curve<'a>],
    pub areas: &'a [Area],
}

/// The ranges of one panel, checked before anything is written.
struct Ranges {
    x: (f64, f64),
    y: (f64, f64),
}

/// Draws `panels` stacked one below the other into `path`.
pub(super) fn draw_panels(path: &Path, panels: &[Panel]) -> Result<(), PlotError> {
    let ranges = panels
        .iter()
        .map(|p| ranges(path, p))
        .collect::<Result<Vec<_>, _>>()?;
    let draw_error = |e: DrawingAreaErrorKind<std::io::Error>| PlotError::Draw {
        path: path.to_owned(),
        reason: e.to_string(),
    };
    let rows = u32::try_from(panels.len()).unwrap_or(u32::MAX).max(1);
    let root =
        SVGBackend::new(path, (WIDTH, PANEL_HEIGHT.saturating_mul(rows))).into_drawing_area();
    root.fill(&WHITE).map_err(draw_error)?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for ((panel, range), area) in panels.iter().zip(&ranges).zip(&areas) {
        draw_panel(area, panel, range).map_err(draw_error)?;
    }
    root.present().map_err(draw_error)
}

/// Whether a point can be drawn on the axes of `chart`.
fn drawable(chart: &Chart, (x, y): (f64, f64)) -> bool {
    x.is_finite() && y.is_finite() && (!chart.x_log || x > 0.0) && (!chart.y_log || y > 0.0)
}

fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |b, v| match b {
        None => Some((v, v)),
        Some((l, h)) => Some((l.min(v), h.max(v))),
    })
}

fn padded((lo, hi): (f64, f64), log: bool) -> (f64, f64) {
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = 0.05 * (b - a).max(1e-3);
        (10f64.powf(a - pad), 10f64.powf(b + pad))
    } else {
        let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0));
        (lo - pad, hi + pad)
    }
}

fn ranges(path: &Path, panel: &Panel) -> Result<Ranges, PlotError> {
    let chart = panel.chart;
    let data: Vec<(f64, f64)> = panel
        .curves
        .iter()
        .flat_map(|c| c.points.iter().copied())
        .chain(panel.areas.iter().flat_map(|a| a.polygon.iter().copied()))
        .filter(|&p| drawable(chart, p))
        .collect();
    let no_data = || PlotError::NoData {
        path: path.to_owned(),
        reason: format!("no drawable point in the chart \"{}\"", chart.title),
    };
    let x = bounds(data.iter().map(|p| p.0)).ok_or_else(no_data)?;
    let markers = chart
        .markers
        .iter()
        .map(|m| m.at)
        .filter(|&p| drawable(chart, p));
    let y = bounds(data.iter().copied().chain(markers).map(|p| p.1)).ok_or_else(no_data)?;
    let x = if !chart.x_names.is_empty() {
        (x.0 - 0.5, x.1 + 0.5)
    } else if x.1 <= x.0 {
        padded(x, chart.x_log)
    } else {
        x
    };
    Ok(Ranges {
        x,
        y: padded(y, chart.y_log),
    })
}

fn draw_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    panel: &Panel,
    r: &Ranges,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let (x, y) = (r.x.0..r.x.1, r.y.0..r.y.1);
    match (panel.chart.x_log, panel.chart.y_log) {
        (false, false) => render(area, panel, x, y),
        (true, false) => render(area, panel, x.log_scale(), y),
        (false, true) => render(area, panel, x, y.log_scale()),
        (true, true) => render(area, panel, x.log_scale(), y.log_scale()),
    }
}

const COLORS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(0, 0, 0),
];

const BAND_COLORS: [RGBColor; 6] = [
    RGBColor(198, 239, 206),
    RGBColor(230, 245, 200),
    RGBColor(255, 242, 204),
    RGBColor(252, 228, 214),
    RGBColor(248, 203, 173),
    RGBColor(244, 176, 132),
];

fn render<X, Y>(
    area: &DrawingArea<SVGBackend, Shift>,
    panel: &Panel,
    x: X,
    y: Y,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let chart = panel.chart;
    let mut ctx = ChartBuilder::on(area)
        .caption(chart.title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(x, y)?;
    let (xr, yr) = (ctx.x_range(), ctx.y_range());
    let x_step = (xr.end - xr.start) / 10.0;
    let y_step = (yr.end - yr.start) / 10.0;
    let names = chart.x_names;
    let x_fmt = |v: &f64| {
        if names.is_empty() {
            if chart.x_log {
                log_tick(*v)
            } else {
                tick(*v, x_step)
            }
        } else {
            let i = v.round();
            match names.get(i as usize) {
                Some(name) if (v - i).abs() < 1e-6 && i >= 0.0 => (*name).to_owned(),
                _ => String::new(),
            }
        }
    };
    let y_fmt = |v: &f64| {
        if chart.y_log {
            log_tick(*v)
        } else {
            tick(*v, y_step)
        }
    };
    let mut mesh = ctx.configure_mesh();
    mesh.x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt);
    if !names.is_empty() {
        mesh.x_labels(names.len() * 2 + 1);
    }
    mesh.draw()?;
    for (i, band) in chart.bands.iter().enumerate() {
        let color = BAND_COLORS[i % BAND_COLORS.len()];
        let (bottom, top) = (band.from.max(yr.start), band.to.min(yr.end));
        if top > bottom {
            ctx.draw_series(std::iter::once(Rectangle::new(
                [(xr.start, bottom), (xr.end, top)],
                color.mix(0.6).filled(),
            )))?
            .label(band.label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], color.filled()));
        }
    }
    for (i, a) in panel.areas.iter().enumerate() {
        let color = BAND_COLORS[i % BAND_COLORS.len()];
        let polygon: Vec<(f64, f64)> = a
            .polygon
            .iter()
            .copied()
            .filter(|&p| drawable(chart, p))
            .collect();
        ctx.draw_series(std::iter::once(Polygon::new(
            polygon,
            color.mix(0.5).filled(),
        )))?
        .label(a.label.as_str())
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], color.filled()));
    }
    for (i, curve) in panel.curves.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let points = curve.points.iter().copied().filter(|&p| drawable(chart, p));
        ctx.draw_series(LineSeries::new(points, color.stroke_width(2)))?
            .label(curve.name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    for m in chart.markers.iter().filter(|m| drawable(chart, m.at)) {
        ctx.draw_series(std::iter::once(Cross::new(m.at, 8, BLACK.stroke_width(2))))?
            .label(m.label)
            .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
    }
    ctx.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}
