//! The plots of the library's own results: frequency responses, road
//! spectra, time histories, comfort against speed, mode shapes.

use std::f64::consts::PI;
use std::path::Path;

use super::chart::{Area, Panel, draw_panels};
use super::{Band, Chart, Curve, PlotError, points};
use crate::comfort::ComfortReaction;
use crate::modal::UndampedModes;
use crate::road::Iso8608;
use crate::simulate::{PiecewiseResponse, Response};
use crate::{Error, FrequencyResponse};

/// Most points drawn of one time history (longer records are thinned).
const MAX_POINTS: usize = 4000;
/// The band of spatial frequencies ISO 8608 classifies (cycle/m).
const ISO8608_BAND: (f64, f64) = (0.011, 2.83);

/// The frequencies of `response` in Hz (it holds rad/s).
fn hz(response: &FrequencyResponse) -> Vec<f64> {
    response.omega().iter().map(|w| w / (2.0 * PI)).collect()
}

/// Bode diagram of one input-output pair: `20 log10 |G|` (dB) above, the
/// unwrapped phase (degrees) below, both against the frequency in Hz on a
/// logarithmic axis.
///
/// # Errors
///
/// [`PlotError::Model`] with [`Error::UnknownName`] for an output or input
/// `response` does not have; [`PlotError::NoData`] for an empty response;
/// [`PlotError::Draw`] when the file cannot be written.
///
/// # Examples
///
/// ```
/// use lumped_model::{plot, StateSpace};
/// use nalgebra::DMatrix;
///
/// // x' = -x + u, y = x: a first-order lag with its corner at 1 rad/s
/// let lag = StateSpace::new(
///     DMatrix::from_element(1, 1, -1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
/// )?;
/// let omega: Vec<f64> = (0..200).map(|k| 10f64.powf(-2.0 + 4.0 * k as f64 / 199.0)).collect();
/// let path = std::env::temp_dir().join("lumped-plot-bode-doc.svg");
/// plot::bode(&path, "First-order lag", &lag.frequency_response(&omega)?, "y0", "u0")?;
/// assert!(plot::bode(&path, "", &lag.frequency_response(&omega)?, "y9", "u0").is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn bode(
    path: impl AsRef<Path>,
    title: &str,
    response: &FrequencyResponse,
    output: &str,
    input: &str,
) -> Result<(), PlotError> {
    let (i, j) = (response.output_index(output)?, response.input_index(input)?);
    let f = hz(response);
    let name = format!("{output} / {input}");
    let magnitude = [Curve {
        name: &name,
        points: f.iter().copied().zip(response.magnitude_db(i, j)).collect(),
    }];
    let phase = [Curve {
        name: &name,
        points: f.iter().copied().zip(response.phase_deg(i, j)).collect(),
    }];
    let top = Chart {
        x_log: true,
        ..Chart::new(title, "frequency f (Hz)", "magnitude (dB)")
    };
    let bottom = Chart {
        x_log: true,
        ..Chart::new("", "frequency f (Hz)", "phase (deg)")
    };
    draw_panels(
        path.as_ref(),
        &[
            Panel {
                chart: &top,
                curves: &magnitude,
                areas: &[],
            },
            Panel {
                chart: &bottom,
                curves: &phase,
                areas: &[],
            },
        ],
    )
}

/// Transmissibility `|output / input|` of each pair of `pairs` (output
/// name, input name) against the frequency in Hz, both axes logarithmic.
///
/// # Errors
///
/// As [`bode`].
///
/// # Examples
///
/// ```
/// use lumped_model::{plot, SecondOrderModel, SecondOrderSystem, OutputMap};
/// use nalgebra::DMatrix;
///
/// // a 1 kg mass on 1 kN/m and 10 N s/m over a moving base `w`
/// let mut y = OutputMap::zeros(1, 1, 1, 0);
/// y.q[(0, 0)] = 1.0;
/// let isolator = SecondOrderSystem::new(
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 10.0),
///     DMatrix::from_element(1, 1, 1000.0),
/// )?
/// .with_displacement_inputs(["w"], DMatrix::from_element(1, 1, -1000.0), DMatrix::from_element(1, 1, -10.0))?
/// .with_outputs(["y"], y)?;
/// let omega: Vec<f64> = (1..=400).map(|k| k as f64 * 0.5).collect();
/// let fr = isolator.frequency_response(&omega)?; // the rate w' folded in: a true transmissibility
/// let path = std::env::temp_dir().join("lumped-plot-transmissibility-doc.svg");
/// plot::transmissibility(&path, "Isolator", &fr, &[("y", "w")])?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn transmissibility(
    path: impl AsRef<Path>,
    title: &str,
    response: &FrequencyResponse,
    pairs: &[(&str, &str)],
) -> Result<(), PlotError> {
    let f = hz(response);
    let names: Vec<String> = pairs.iter().map(|(o, i)| format!("{o} / {i}")).collect();
    let curves = pairs
        .iter()
        .zip(&names)
        .map(|((o, i), name)| {
            let (o, i) = (response.output_index(o)?, response.input_index(i)?);
            Ok(Curve {
                name,
                points: f.iter().copied().zip(response.magnitude(o, i)).collect(),
            })
        })
        .collect::<Result<Vec<_>, PlotError>>()?;
    let chart = Chart::new(
        title,
        "frequency f (Hz)",
        "transmissibility |output / input| (-)",
    )
    .log_log();
    super::lines(path, &chart, &curves)
}

/// Displacement PSDs `Gd(n)` of roads (m³ against the spatial frequency
/// `n` in cycle/m, both axes logarithmic) over the shaded bands of the
/// ISO 8608 classes `classes` (each from half to twice its mean, class A
/// from a quarter of its mean on the logarithmic axis). With no curves the
/// classes are drawn over the band ISO 8608 classifies, 0.011 to 2.83
/// cycle/m.
///
/// # Errors
///
/// [`PlotError::NoData`] with neither curves nor classes;
/// [`PlotError::Draw`] when the file cannot be written.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::{self, Curve};
/// use lumped_model::road::Iso8608;
///
/// // a road with waviness 2.5 instead of ISO 8608's 2, against classes B to E
/// let n: Vec<f64> = (0..100).map(|k| 0.011 * 257f64.powf(k as f64 / 99.0)).collect();
/// let road = Curve { name: "measured", points: n.iter().map(|&n| (n, 3e-4 * (n / 0.1).powf(-2.5))).collect() };
/// let path = std::env::temp_dir().join("lumped-plot-road-psd-doc.svg");
/// plot::road_psd(&path, "Road spectrum", &[road], &Iso8608::ALL[1..5])?;
/// # Ok::<(), plot::PlotError>(())
/// ```
pub fn road_psd(
    path: impl AsRef<Path>,
    title: &str,
    psds: &[Curve],
    classes: &[Iso8608],
) -> Result<(), PlotError> {
    let range = psds
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.0))
        .filter(|n| n.is_finite() && *n > 0.0)
        .fold(None, |r: Option<(f64, f64)>, n| {
            Some(r.map_or((n, n), |(a, b)| (a.min(n), b.max(n))))
        })
        .unwrap_or(ISO8608_BAND);
    let at = |gd_n0: f64, n: f64| gd_n0 * (n / Iso8608::N0).powi(-2);
    let areas: Vec<Area> = classes
        .iter()
        .map(|class| {
            let (lo, hi) = class.bounds();
            let lo = if lo > 0.0 { lo } else { hi / 8.0 };
            Area {
                label: format!("class {class:?}"),
                polygon: vec![
                    (range.0, at(lo, range.0)),
                    (range.1, at(lo, range.1)),
                    (range.1, at(hi, range.1)),
                    (range.0, at(hi, range.0)),
                ],
            }
        })
        .collect();
    let chart = Chart::new(
        title,
        "spatial frequency n (cycle/m)",
        "displacement PSD Gd(n) (m^3)",
    )
    .log_log();
    draw_panels(
        path.as_ref(),
        &[Panel {
            chart: &chart,
            curves: psds,
            areas: &areas,
        }],
    )
}

/// The comfort reactions of ISO 2631-1:1997, C.2.3, as bands of a chart
/// (m/s², overlapping as the standard prints them), labelled in its words.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::comfort_bands;
///
/// let bands = comfort_bands();
/// assert_eq!((bands[1].label, bands[1].from, bands[1].to), ("a little uncomfortable", 0.315, 0.63));
/// assert!(bands[5].to.is_infinite());
/// ```
pub fn comfort_bands() -> Vec<Band<'static>> {
    const LABELS: [&str; 6] = [
        "not uncomfortable",
        "a little uncomfortable",
        "fairly uncomfortable",
        "uncomfortable",
        "very uncomfortable",
        "extremely uncomfortable",
    ];
    ComfortReaction::ALL
        .iter()
        .zip(LABELS)
        .map(|(r, label)| {
            let (from, to) = r.band();
            Band {
                label,
                from,
                to: to.unwrap_or(f64::INFINITY),
            }
        })
        .collect()
}

/// Weighted r.m.s. accelerations `a_w` (m/s², logarithmic axis) against
/// the speed (m/s), one curve per road or design, over the comfort bands
/// of ISO 2631-1 ([`comfort_bands`]). Each curve's points are `(speed,
/// a_w)`, for instance from [`comfort::ride_rms`](crate::comfort::ride_rms)
/// at each speed.
///
/// # Errors
///
/// [`PlotError::NoData`] when no curve has a finite positive point;
/// [`PlotError::Draw`] when the file cannot be written.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::{self, Curve};
///
/// let speeds = [5.0, 10.0, 15.0, 20.0];
/// let class_c = Curve { name: "class C", points: speeds.iter().map(|&v| (v, 0.06 * v)).collect() };
/// let path = std::env::temp_dir().join("lumped-plot-aw-doc.svg");
/// plot::aw_speed(&path, "Seat a_w, Wk", &[class_c])?;
/// # Ok::<(), plot::PlotError>(())
/// ```
pub fn aw_speed(path: impl AsRef<Path>, title: &str, curves: &[Curve]) -> Result<(), PlotError> {
    let bands = comfort_bands();
    let chart = Chart {
        y_log: true,
        bands: &bands,
        ..Chart::new(
            title,
            "speed V (m/s)",
            "weighted r.m.s. acceleration a_w (m/s^2)",
        )
    };
    super::lines(path, &chart, curves)
}

/// A record of signals over time that [`time_history`] can draw: a
/// simulation's [`Response`] or [`PiecewiseResponse`].
pub trait TimeRecord {
    /// The sample times (s).
    fn times(&self) -> Vec<f64>;
    /// The signal called `name`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] for a name the record does not have.
    fn signal(&self, name: &str) -> crate::Result<Vec<f64>>;
}

impl TimeRecord for Response {
    fn times(&self) -> Vec<f64> {
        self.time().iter().copied().collect()
    }
    fn signal(&self, name: &str) -> crate::Result<Vec<f64>> {
        self.output(name)
    }
}

impl TimeRecord for PiecewiseResponse {
    fn times(&self) -> Vec<f64> {
        self.time().iter().copied().collect()
    }
    fn signal(&self, name: &str) -> crate::Result<Vec<f64>> {
        self.output(name).map(<[f64]>::to_vec)
    }
}

/// The outputs `outputs` of a simulation against time, on `chart` (its
/// title, y label, bands and markers; the x axis is the time in s). Records
/// longer than 4000 samples are thinned for the drawing.
///
/// # Errors
///
/// [`PlotError::Model`] with [`Error::UnknownName`] for an output the record
/// does not have; [`PlotError::NoData`] for an empty record;
/// [`PlotError::Draw`] when the file cannot be written.
///
/// # Examples
///
/// ```
/// use lumped_model::plot::{self, Chart};
/// use lumped_model::simulate::{step, StepSettings};
/// use lumped_model::StateSpace;
/// use nalgebra::DMatrix;
///
/// let lag = StateSpace::new(
///     DMatrix::from_element(1, 1, -2.0),
///     DMatrix::from_element(1, 1, 2.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
/// )?
/// .with_output_names(["y"])?;
/// let response = step(&lag, &StepSettings::new(0, 3.0).with_time_step(0.01))?;
/// let path = std::env::temp_dir().join("lumped-plot-time-doc.svg");
/// plot::time_history(&path, &Chart::new("Step", "time t (s)", "y (-)"), &response, &["y"])?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn time_history(
    path: impl AsRef<Path>,
    chart: &Chart,
    record: &impl TimeRecord,
    outputs: &[&str],
) -> Result<(), PlotError> {
    let t = record.times();
    let curves = outputs
        .iter()
        .map(|name| {
            Ok(Curve {
                name,
                points: points(&t, &record.signal(name)?, 1.0, MAX_POINTS),
            })
        })
        .collect::<Result<Vec<_>, PlotError>>()?;
    let chart = Chart {
        x_label: "time t (s)",
        ..*chart
    };
    super::lines(path, &chart, &curves)
}

/// The shapes of the undamped modes `which` (indices, ascending frequency
/// from 0), each scaled to its largest entry, against the coordinates by
/// name (`q1, q2, ...` when the modes carry no names).
///
/// # Errors
///
/// [`PlotError::Model`] with [`Error::InvalidArgument`] for a mode index
/// past the last mode; [`PlotError::NoData`] for an empty list;
/// [`PlotError::Draw`] when the file cannot be written.
///
/// # Examples
///
/// ```
/// use lumped_model::{modal, plot};
/// use nalgebra::DMatrix;
///
/// // two equal masses on three equal springs: in phase, then in opposition
/// let m = DMatrix::identity(2, 2);
/// let k = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -1.0, 2.0]);
/// let modes = modal::undamped(&m, &k)?;
/// let path = std::env::temp_dir().join("lumped-plot-modes-doc.svg");
/// plot::mode_shapes(&path, "Two masses", &modes, &[0, 1])?;
/// assert!(plot::mode_shapes(&path, "", &modes, &[2]).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn mode_shapes(
    path: impl AsRef<Path>,
    title: &str,
    modes: &UndampedModes,
    which: &[usize],
) -> Result<(), PlotError> {
    let hz = modes.frequencies_hz();
    let numbered: Vec<String>;
    let names: Vec<&str> = match modes.coordinate_names() {
        Some(names) => names.iter().map(String::as_str).collect(),
        None => {
            numbered = (1..=modes.shapes().nrows())
                .map(|i| format!("q{i}"))
                .collect();
            numbered.iter().map(String::as_str).collect()
        }
    };
    let labels: Vec<String> = which
        .iter()
        .map(|&i| {
            format!(
                "mode {} ({:.3} Hz)",
                i + 1,
                hz.get(i).copied().unwrap_or(f64::NAN)
            )
        })
        .collect();
    let curves = which
        .iter()
        .zip(&labels)
        .map(|(&i, name)| {
            let shape = modes.shape(i).ok_or_else(|| Error::InvalidArgument {
                name: "which",
                reason: format!("mode {i} asked of {} modes", modes.len()),
            })?;
            let peak = shape
                .iter()
                .fold(0.0_f64, |m, v| if v.abs() > m.abs() { *v } else { m });
            let scale = if peak == 0.0 { 1.0 } else { 1.0 / peak };
            let points = shape
                .iter()
                .enumerate()
                .map(|(j, v)| (j as f64, v * scale))
                .collect();
            Ok(Curve { name, points })
        })
        .collect::<Result<Vec<_>, PlotError>>()?;
    let chart = Chart {
        x_names: &names,
        ..Chart::new(title, "coordinate", "mode shape / its largest entry (-)")
    };
    super::lines(path, &chart, &curves)
}
