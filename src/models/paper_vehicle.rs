//! The seed paper's results on [`VehicleCrew`]: its modes (Table 3 as
//! printed), the investigation of the chassis frequency the paper reports
//! (which readings of Table 3 give it), and the response to the road bump.
//! `examples/paper` prints these and `tests/paper.rs` pins them.
//!
//! ```
//! use lumped::models::{paper_vehicle, VehicleCrew};
//!
//! let c = paper_vehicle::chassis_modes(&VehicleCrew::DEFAULT.with_suspension_values_swapped())?;
//! assert!((c.bounce_hz - 1.6323).abs() < 1e-4); // near the paper's 1.6731 Hz
//! # Ok::<(), lumped::Error>(())
//! ```

use super::VehicleCrew;
use crate::road::RoadEvents;
use crate::simulate::{self, InputHold};
use crate::{Error, Result, SecondOrderModel, modal};
use nalgebra::{Complex, DMatrix};

/// One undamped mode: frequency, dominant coordinate, its kinetic-energy share.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeRow {
    /// Natural frequency (Hz).
    pub hz: f64,
    /// The coordinate with the largest share of the mode's kinetic energy.
    pub dominant: String,
    /// That coordinate's share (0 to 1).
    pub share: f64,
}

/// Undamped modes of `M q'' + K q = 0`, ascending, one row each.
///
/// # Errors
///
/// The errors of [`modal::undamped`].
///
/// # Examples
///
/// ```
/// use lumped::models::{paper_vehicle, VehicleCrew};
///
/// let rows = paper_vehicle::undamped_modes(&VehicleCrew::DEFAULT)?;
/// assert_eq!((rows.len(), rows[0].dominant.as_str()), (9, "theta"));
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn undamped_modes(model: &VehicleCrew) -> Result<Vec<ModeRow>> {
    let modes = lumped::modal::undamped_of(model)?;
    let hz = modes.frequencies_hz();
    let rows = (0..modes.len())
        .map(|i| {
            let dominant = modes.dominant(i).unwrap_or(0);
            ModeRow {
                hz: hz[i],
                dominant: modes.dominant_name(i).unwrap_or("?").to_owned(),
                share: modes.energy_share(dominant, i).unwrap_or(f64::NAN),
            }
        })
        .collect();
    Ok(rows)
}

/// Eigenvalues of the damped model: natural frequency (Hz) and damping ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedRow {
    /// Natural frequency `|s| / 2 pi` (Hz).
    pub wn_hz: f64,
    /// Damping ratio (1 for a real pole).
    pub zeta: f64,
}

/// Damped modes (one row per conjugate pair or real pole), ascending in frequency.
///
/// # Errors
///
/// The errors of the realization and of [`modal::damped`].
///
/// # Examples
///
/// ```
/// use lumped::models::{paper_vehicle, VehicleCrew};
///
/// let rows = paper_vehicle::damped_modes(&VehicleCrew::DEFAULT)?;
/// assert!(rows.windows(2).all(|w| w[0].wn_hz <= w[1].wn_hz));
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn damped_modes(model: &VehicleCrew) -> Result<Vec<DampedRow>> {
    let a = model.physical()?.a;
    let mut rows: Vec<DampedRow> = modal::damped(&a)?
        .iter()
        .map(|m| DampedRow {
            wn_hz: m.natural_frequency_hz(),
            zeta: m.damping_ratio(),
        })
        .collect();
    rows.sort_by(|x, y| x.wn_hz.total_cmp(&y.wn_hz));
    Ok(rows)
}

/// The chassis modes of one reading of Table 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChassisModes {
    /// Undamped mode dominated by the bounce `y` (Hz).
    pub bounce_hz: f64,
    /// Undamped mode dominated by the pitch `theta` (Hz).
    pub pitch_hz: f64,
    /// The oscillatory damped mode in which the bounce `y` carries the
    /// largest share of the displacement energy (`None`: no such mode).
    pub bounce_damped: Option<Damped>,
    /// The same for the pitch.
    pub pitch_damped: Option<Damped>,
    /// Frequency of the largest `|Y / a1|` between 0.1 and 10 Hz (the
    /// transfer-function reading).
    pub frf_peak_hz: f64,
}

/// A damped mode: natural frequency `wn` (Hz), damping ratio, damped frequency `wd` (Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damped {
    /// Natural frequency (Hz).
    pub wn_hz: f64,
    /// Damping ratio.
    pub zeta: f64,
    /// Damped frequency `Im s / 2 pi` (Hz).
    pub wd_hz: f64,
}

/// A reading of Table 3: a name and the model it gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// What the reading assumes.
    pub name: &'static str,
    /// The model under that reading.
    pub model: VehicleCrew,
}

/// The readings of Table 3 examined for the chassis frequency: as printed,
/// equal suspension stiffnesses of two magnitudes, stiffness and damping
/// values swapped, the damping value taken as stiffness.
///
/// ```
/// use lumped::models::{paper_vehicle, VehicleCrew};
///
/// let readings = paper_vehicle::readings();
/// assert_eq!(readings[0].model, VehicleCrew::DEFAULT);
/// assert_eq!(readings.len(), 6);
/// ```
pub fn readings() -> Vec<Reading> {
    let printed = VehicleCrew::DEFAULT;
    let with_k = |k: f64| VehicleCrew {
        kf: k,
        kr: k,
        ..printed
    };
    let swapped = printed.with_suspension_values_swapped();
    let both_as_stiffness = VehicleCrew {
        kf: printed.kf + printed.cf,
        kr: printed.kr + printed.cr,
        cf: 0.0,
        cr: 0.0,
        ..printed
    };
    vec![
        Reading {
            name: "Table 3 as printed",
            model: printed,
        },
        Reading {
            name: "Kf = Kr = 0.51905e6",
            model: with_k(0.51905e6),
        },
        Reading {
            name: "Kf = Kr = 5.1905e6",
            model: with_k(5.1905e6),
        },
        Reading {
            name: "Kf, Cf values swapped",
            model: swapped,
        },
        Reading {
            name: "Cf value as stiffness, Cf = 0",
            model: VehicleCrew {
                cf: 0.0,
                cr: 0.0,
                ..swapped
            },
        },
        Reading {
            name: "Kf + Cf as stiffness, Cf = 0",
            model: both_as_stiffness,
        },
    ]
}

/// Chassis modes of `model`: the undamped bounce and pitch frequencies,
/// the damped modes they dominate, and the peak of `|y / a1|`.
///
/// # Errors
///
/// [`Error::UnknownName`] if the model lacks the coordinates `y`, `theta`
/// or the input `a1` (never for [`VehicleCrew`]); the errors of the modal
/// analyses.
///
/// # Examples
///
/// ```
/// use lumped::models::{paper_vehicle, VehicleCrew};
///
/// let c = paper_vehicle::chassis_modes(&VehicleCrew::DEFAULT)?;
/// assert!((c.bounce_hz - 0.376).abs() < 1e-3); // far from the paper's 1.6731 Hz
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn chassis_modes(model: &VehicleCrew) -> Result<ChassisModes> {
    let modes = lumped::modal::undamped_of(model)?;
    let hz = modes.frequencies_hz();
    let bounce_hz = hz[modes.mode_for_name("y")?];
    let pitch_hz = hz[modes.mode_for_name("theta")?];
    let a = model.physical()?.a;
    let damped = modal::damped(&a)?;
    let mass = model.m();
    let dominated = |coordinate: usize| {
        damped
            .iter()
            .filter(|m| m.is_oscillatory())
            .filter_map(|m| {
                Some((
                    m,
                    displacement_share(&a, &mass, m.continuous_eigenvalue(), coordinate)?,
                ))
            })
            .filter(|(_, share)| share.dominant)
            .max_by(|x, y| x.1.share.total_cmp(&y.1.share))
            .map(|(m, _)| Damped {
                wn_hz: m.natural_frequency_hz(),
                zeta: m.damping_ratio(),
                wd_hz: m.continuous_eigenvalue().im / (2.0 * std::f64::consts::PI),
            })
    };
    let bounce = position("coordinate", &model.coordinate_names(), "y")?;
    let pitch = position("coordinate", &model.coordinate_names(), "theta")?;
    let front_road = position("input", &model.displacement_input_names(), "a1")?;
    Ok(ChassisModes {
        bounce_hz,
        pitch_hz,
        bounce_damped: dominated(bounce),
        pitch_damped: dominated(pitch),
        frf_peak_hz: frf_peak(model, bounce, front_road)?,
    })
}

/// Index of `name` among `names` (coordinates or inputs of the model).
fn position(kind: &'static str, names: &[&str], name: &str) -> Result<usize> {
    names
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| Error::UnknownName {
            kind,
            name: name.to_owned(),
            known: names.iter().map(|n| (*n).to_owned()).collect(),
        })
}

/// Share of `coordinate` in the displacement energy `sum M_ii |x_i|^2` of
/// the eigenvector of `a` for the eigenvalue `s`, and whether it is the largest.
struct Share {
    share: f64,
    dominant: bool,
}

/// The eigenvector comes from two steps of inverse iteration with a shift
/// just off `s` (the eigenvalues are simple here).
fn displacement_share(
    a: &DMatrix<f64>,
    mass: &DMatrix<f64>,
    s: Complex<f64>,
    coordinate: usize,
) -> Option<Share> {
    let (states, n) = (a.nrows(), mass.nrows());
    let shift = s * (1.0 + 1e-9);
    let shifted = DMatrix::from_fn(states, states, |i, j| {
        Complex::new(a[(i, j)], 0.0)
            - if i == j {
                shift
            } else {
                Complex::new(0.0, 0.0)
            }
    });
    let lu = shifted.lu();
    let start = DMatrix::from_fn(states, 1, |i, _| Complex::new(1.0 + i as f64 * 0.1, 0.0));
    let once = lu.solve(&start)?;
    let x = lu.solve(&once.unscale(once.norm()))?;
    let energy: Vec<f64> = (0..n)
        .map(|i| mass[(i, i)] * x[(i, 0)].norm_sqr())
        .collect();
    let total: f64 = energy.iter().sum();
    let largest = energy.iter().fold(0.0_f64, |m, &e| m.max(e));
    let share = *energy.get(coordinate)?;
    Some(Share {
        share: share / total,
        dominant: share >= largest,
    })
}

/// `|q_out(j w) / w_in(j w)|` from `(K - w^2 M + j w C) q = -(Kw + j w Cw) w`.
fn frf_magnitude(model: &VehicleCrew, out: usize, input: usize, hz: f64) -> Option<f64> {
    let w = 2.0 * std::f64::consts::PI * hz;
    let (m, c, k) = (model.m(), model.c(), model.k());
    let (kw, cw) = (model.kw(), model.cw());
    let n = m.nrows();
    let dynamic = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(k[(i, j)] - w * w * m[(i, j)], w * c[(i, j)])
    });
    let rhs = DMatrix::from_fn(n, 1, |i, _| {
        -Complex::new(kw[(i, input)], w * cw[(i, input)])
    });
    let q = dynamic.lu().solve(&rhs)?;
    Some(q[(out, 0)].norm())
}

/// Frequency (Hz) of the largest `|q_out / w_in|` on a log grid from 0.1 to
/// 10 Hz, refined by a parabola through the best three points (in log f).
fn frf_peak(model: &VehicleCrew, out: usize, input: usize) -> Result<f64> {
    const POINTS: usize = 2001;
    let f = |i: usize| 0.1 * 100f64.powf(i as f64 / (POINTS - 1) as f64);
    let mags: Vec<f64> = (0..POINTS)
        .map(|i| frf_magnitude(model, out, input, f(i)).unwrap_or(0.0))
        .collect();
    let best = (0..POINTS)
        .max_by(|&a, &b| mags[a].total_cmp(&mags[b]))
        .unwrap_or(0);
    if best == 0 || best == POINTS - 1 {
        return Ok(f(best));
    }
    let (y0, y1, y2) = (mags[best - 1], mags[best], mags[best + 1]);
    let offset = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2);
    let step = (f(1) / f(0)).ln();
    Ok(f(best) * (offset * step).exp())
}

/// Peak and RMS of one output over the bump record.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakRms {
    /// The displacement output's name.
    pub name: String,
    /// Largest `|displacement|` (m; NaN if the record lacks the output).
    pub peak_disp: f64,
    /// R.m.s. displacement (m).
    pub rms_disp: f64,
    /// Largest `|acceleration|` of `<name>_acc` (m/s²).
    pub peak_acc: f64,
    /// R.m.s. acceleration (m/s²).
    pub rms_acc: f64,
}

/// The bump record: time and the model's outputs (one row per output).
#[derive(Debug, Clone, PartialEq)]
pub struct BumpRecord {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// One row per output, one column per sample.
    pub outputs: DMatrix<f64>,
    /// The output names, in row order.
    pub names: Vec<String>,
}

/// Response of `model` to the road events `bump` under its wheels (inputs
/// `a1`, `a2` and their rates `a1'`, `a2'`), sampled exactly at `h` with the
/// road and its rate held linearly between samples.
///
/// # Errors
///
/// [`Error::UnknownName`] for a wheel naming no input; the errors of the
/// road events and of [`simulate::lsim_continuous`].
///
/// # Examples
///
/// ```
/// use lumped::models::{paper_bump, paper_vehicle, VehicleCrew};
///
/// let v = VehicleCrew::DEFAULT;
/// let record = paper_vehicle::bump_response(&v, &paper_bump(v.l1 + v.l2), 2.0, 1e-3)?;
/// assert_eq!(record.time.len(), 2001);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn bump_response(
    model: &VehicleCrew,
    bump: &RoadEvents,
    duration: f64,
    h: f64,
) -> Result<BumpRecord> {
    let sys = model.physical()?;
    let samples = (duration / h).round() as usize + 1;
    let times: Vec<f64> = (0..samples).map(|k| k as f64 * h).collect();
    let (z, rate) = (bump.event_displacements(&times)?, bump.event_rates(&times)?);
    // each physical input by name: the road under either wheel and its rate
    let mut u = DMatrix::zeros(sys.n_inputs(), samples);
    for (i, wheel) in bump.wheels().iter().enumerate() {
        let (row, rate_row) = (
            sys.input_index(&wheel.input)?,
            sys.input_index(&format!("{}'", wheel.input))?,
        );
        for k in 0..samples {
            u[(row, k)] = z[i][k];
            u[(rate_row, k)] = rate[i][k];
        }
    }
    let response = simulate::lsim_continuous(&sys, &u, h, None, InputHold::Linear)?;
    Ok(BumpRecord {
        time: response.time().iter().copied().collect(),
        outputs: response.outputs().clone(),
        names: model
            .output_names()
            .iter()
            .map(|s| (*s).to_owned())
            .collect(),
    })
}

/// Peak and RMS of the displacement `name` and acceleration `name_acc`
/// outputs of `record`, one row per name (NaN for an output it lacks).
///
/// ```
/// use lumped::models::{paper_bump, paper_vehicle, VehicleCrew};
///
/// let v = VehicleCrew::DEFAULT;
/// let record = paper_vehicle::bump_response(&v, &paper_bump(v.l1 + v.l2), 2.0, 1e-3)?;
/// let head = &paper_vehicle::peak_rms(&record, &["head"])[0];
/// assert!(head.peak_disp > head.rms_disp && head.peak_acc > 0.0);
/// # Ok::<(), lumped::Error>(())
/// ```
pub fn peak_rms(record: &BumpRecord, names: &[&str]) -> Vec<PeakRms> {
    let row = |name: &str| record.names.iter().position(|n| n == name);
    let stats = |i: Option<usize>| match i {
        Some(i) => {
            let r = record.outputs.row(i);
            let peak = r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            (
                peak,
                (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt(),
            )
        }
        None => (f64::NAN, f64::NAN),
    };
    names
        .iter()
        .map(|name| {
            let (peak_disp, rms_disp) = stats(row(name));
            let (peak_acc, rms_acc) = stats(row(&format!("{name}_acc")));
            PeakRms {
                name: (*name).to_owned(),
                peak_disp,
                rms_disp,
                peak_acc,
                rms_acc,
            }
        })
        .collect()
}
