//! The exact weighted response of a model to a stationary random road.

use std::f64::consts::PI;

use nalgebra::Complex;

use super::Weighting;
use crate::road::RoadInput;
use crate::{Error, Result, SecondOrderModel, StateSpace};

/// Relative tolerance of the integral (the quadrature's estimate of its
/// error, tails included, must be below it).
const RTOL: f64 = 1e-9;
/// Most refinement rounds before giving up.
const MAX_ROUNDS: usize = 60;
/// Widest band the integration may extend to (Hz).
const BAND_LIMITS: (f64, f64) = (1e-7, 1e7);

/// Gauss–Kronrod 7-15 nodes on [-1, 1] (positive half, Kronrod order) and weights.
const XK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss 7-point weights on the odd Kronrod nodes (1, 3, 5, 7).
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// The model's response at the road's wheels, ready to integrate.
///
/// The channel is the proper realization cut down to the one output and
/// the wheels' columns, or, when some output of the model needs `w'`, the
/// physical realization (states `[q; q']`, inputs `[w; w'; u]`, every
/// output proper) with, per wheel, the columns of its `w` and `w'`:
/// `H_i = G_w + jω G_w'`. Its
/// frequency response is the Hessenberg method of
/// [`StateSpace::frequency_response`], `O(n²)` per frequency.
struct Integrand<'a> {
    channel: StateSpace,
    /// Whether the channel's columns come in pairs `w_i, w_i'`.
    rates: bool,
    road: &'a RoadInput,
    weighting: Option<Weighting>,
}

impl<'a> Integrand<'a> {
    fn new<M: SecondOrderModel + ?Sized>(
        model: &'a M,
        road: &'a RoadInput,
        output: &str,
        weighting: Option<Weighting>,
    ) -> Result<Self> {
        road.checked()?;
        if road.class().is_none() {
            return Err(Error::InvalidArgument {
                name: "road",
                reason: "a ride r.m.s. needs a random profile (RoadInput::iso8608)".to_owned(),
            });
        }
        let outputs = model.output_names();
        let Some(output) = outputs.iter().position(|o| *o == output) else {
            return Err(Error::UnknownName {
                kind: "output",
                name: output.to_owned(),
                known: outputs.iter().map(|s| (*s).to_owned()).collect(),
            });
        };
        let displacements = model.displacement_input_names();
        let forces = model.force_input_names();
        let inputs = road
            .wheels()
            .iter()
            .map(|w| {
                if let Some(i) = displacements.iter().position(|d| *d == w.input) {
                    Ok(i)
                } else if forces.contains(&w.input.as_str()) {
                    Err(Error::WrongInputKind {
                        name: w.input.clone(),
                        reason: "a road wheel must name a displacement input, not a force",
                    })
                } else {
                    Err(Error::UnknownName {
                        kind: "input",
                        name: w.input.clone(),
                        known: displacements.iter().map(|s| (*s).to_owned()).collect(),
                    })
                }
            })
            .collect::<Result<Vec<usize>>>()?;
        // The proper realization (inputs [w; u]) when every output of the
        // model has one: half the columns. Otherwise the physical one
        // (inputs [w; w'; u]), where H_i = G_w + jω G_w'.
        let (realization, columns, rates) = match model.proper() {
            Ok(proper) => (proper, inputs.clone(), false),
            Err(Error::NotProper { .. }) => {
                let n_w = displacements.len();
                let columns = inputs.iter().flat_map(|&i| [i, n_w + i]).collect();
                (model.physical()?, columns, true)
            }
            Err(other) => return Err(other),
        };
        let channel = StateSpace::new(
            realization.a,
            realization.b.select_columns(&columns),
            realization.c.rows(output, 1).into_owned(),
            realization.d.rows(output, 1).select_columns(&columns),
        )?;
        Ok(Self {
            channel,
            rates,
            road,
            weighting,
        })
    }

    /// The one-sided output PSD at each of `f_hz` (Hz, each > 0):
    /// `|Σ_i H_i(jω) e^{-jωτ_i}|² G(f) |W(jω)|²`.
    fn psd(&self, f_hz: &[f64]) -> Result<Vec<f64>> {
        self.spectrum(f_hz, true, false)
    }

    /// The PSD with the cross-spectra of the wheels (`coherent`) or without
    /// them, `Σ_i |H_i|² G |W|²`: the average over the ripple `e^{-jω(τ_i - τ_k)}`
    /// that the tails far above `1/|τ_i - τ_k|` see.
    ///
    /// Formed as the square of the amplitude `|Σ_i ...| |W| G^½`, so that
    /// `G` and `|W|²` may over- or underflow where the product does not; a
    /// PSD beyond `f64::MAX` is [`Error::Unsupported`], and with `strict`
    /// so is one that rounds to zero although no factor is zero (within an
    /// integral such a value is negligible and kept).
    fn spectrum(&self, f_hz: &[f64], coherent: bool, strict: bool) -> Result<Vec<f64>> {
        let omega: Vec<f64> = f_hz.iter().map(|f| 2.0 * PI * f).collect();
        let fr = self.channel.frequency_response(&omega)?;
        f_hz.iter()
            .zip(&omega)
            .enumerate()
            .map(|(k, (&f, &w))| {
                let h = fr.at(k);
                let terms = self.road.wheels().iter().enumerate().map(|(i, wheel)| {
                    let h_i = if self.rates {
                        h[(0, 2 * i)] + Complex::new(0.0, w) * h[(0, 2 * i + 1)]
                    } else {
                        h[(0, i)]
                    };
                    h_i * Complex::from_polar(1.0, -w * wheel.delay)
                });
                let response = if coherent {
                    terms.sum::<Complex<f64>>().norm()
                } else {
                    terms.fold(0.0_f64, |r, t| r.hypot(t.norm()))
                };
                let weight = self.weighting.map_or(1.0, |wt| wt.response(f).norm());
                let amplitude = response * weight * self.road.temporal_amplitude(f)?;
                let psd = amplitude * amplitude;
                let how = if !psd.is_finite() {
                    "overflows"
                } else if strict && psd == 0.0 && response > 0.0 {
                    // |W| and G are positive at f > 0: a zero is underflow
                    "underflows"
                } else {
                    return Ok(psd);
                };
                Err(Error::Unsupported {
                    reason: format!("the output PSD at f = {f:e} Hz {how} f64"),
                })
            })
            .collect()
    }
}

/// A panel `[a, b]` of `u = ln f` with its Kronrod estimate and error.
#[derive(Debug, Clone, Copy)]
struct Panel {
    a: f64,
    b: f64,
    integral: f64,
    error: f64,
}

/// The 15 nodes (in f) of each panel `[a, b]` of `u = ln f`.
fn nodes(panels: &[(f64, f64)]) -> Vec<f64> {
    let mut f = Vec::with_capacity(15 * panels.len());
    for &(a, b) in panels {
        let (c, h) = ((a + b) / 2.0, (b - a) / 2.0);
        for x in XK {
            f.push((c - h * x).exp());
        }
        for x in XK[..7].iter().rev() {
            f.push((c + h * x).exp());
        }
    }
    f
}

/// Gauss–Kronrod on each panel from the PSD at its nodes (`∫ G(f) df = ∫ G f du`).
fn panels_from(bounds: &[(f64, f64)], f: &[f64], g: &[f64]) -> Vec<Panel> {
    bounds
        .iter()
        .enumerate()
        .map(|(p, &(a, b))| {
            let v = |i: usize| g[15 * p + i] * f[15 * p + i];
            let h = (b - a) / 2.0;
            // node i (0..8) at c - h XK[i], node 8 + j at c + h XK[6 - j]
            let mut kronrod = WK[7] * v(7);
            let mut gauss = WG[3] * v(7);
            for i in 0..7 {
                let pair = v(i) + v(14 - i);
                kronrod += WK[i] * pair;
                if i % 2 == 1 {
                    gauss += WG[i / 2] * pair;
                }
            }
            // QUADPACK's estimate (Piessens et al., QUADPACK, 1983, QK15):
            // |K - G| scaled by (200 |K - G| / |K|)^1.5, capped at |K - G|
            let (integral, diff) = (h * kronrod, (h * (kronrod - gauss)).abs());
            let scale = if integral == 0.0 {
                1.0
            } else {
                (200.0 * diff / integral.abs()).powf(1.5).min(1.0)
            };
            Panel {
                a,
                b,
                integral,
                error: diff * scale,
            }
        })
        .collect()
}

/// `∫₀^∞ G(f) df` of a PSD by adaptive Gauss–Kronrod (7-15) in `ln f`,
/// with the tails beyond the band estimated from the local power law of
/// `tails` (see [`ride_rms`]).
fn integrate(
    psd: &dyn Fn(&[f64]) -> Result<Vec<f64>>,
    tails: &dyn Fn(&[f64]) -> Result<Vec<f64>>,
) -> Result<(f64, f64)> {
    let (mut lo, mut hi) = (1e-3_f64.ln(), 1e4_f64.ln());
    let initial = |lo: f64, hi: f64, count: usize| -> Vec<(f64, f64)> {
        let step = (hi - lo) / count as f64;
        (0..count)
            .map(|i| (lo + i as f64 * step, lo + (i + 1) as f64 * step))
            .collect()
    };
    let bounds = initial(lo, hi, 14);
    let f = nodes(&bounds);
    let mut panels = panels_from(&bounds, &f, &psd(&f)?);
    for _ in 0..MAX_ROUNDS {
        let total: f64 = panels.iter().map(|p| p.integral).sum();
        let error: f64 = panels.iter().map(|p| p.error).sum();
        // tails: G f ~ e^{s u} near each end (u = ln f); the tail beyond is
        // (G f)/|s| when it decays outward, with the change of the slope
        // over the last two half-units of u as its uncertainty
        let probe = [lo, lo + 0.5, lo + 1.0, hi - 1.0, hi - 0.5, hi];
        let f_probe: Vec<f64> = probe.iter().map(|u| u.exp()).collect();
        let gf: Vec<f64> = tails(&f_probe)?
            .iter()
            .zip(&f_probe)
            .map(|(g, f)| g * f)
            .collect();
        let tail = |end: f64, next: f64, after: f64| -> (f64, f64) {
            if end == 0.0 {
                return (0.0, 0.0);
            }
            let (s1, s2) = ((next / end).ln() / 0.5, (after / next).ln() / 0.5);
            if s1 > 0.0 && s1.is_finite() {
                let t = end / s1;
                (t, t * ((s1 - s2) / s1).abs())
            } else {
                (f64::INFINITY, f64::INFINITY)
            }
        };
        let (t_lo, e_lo) = tail(gf[0], gf[1], gf[2]);
        let (t_hi, e_hi) = tail(gf[5], gf[4], gf[3]);
        if !(total.is_finite() && error.is_finite()) {
            return Err(Error::Unsupported {
                reason:
                    "the output PSD is not integrable (an undamped mode on the frequency axis?)"
                        .to_owned(),
            });
        }
        let tol = RTOL * total.abs();
        if e_lo > tol / 4.0 && lo > BAND_LIMITS.0.ln() {
            let new = initial(lo - 2.0 * std::f64::consts::LN_10, lo, 4);
            lo = new[0].0;
            let f = nodes(&new);
            panels.extend(panels_from(&new, &f, &psd(&f)?));
            continue;
        }
        if e_hi > tol / 4.0 && hi < BAND_LIMITS.1.ln() {
            let new = initial(hi, hi + 2.0 * std::f64::consts::LN_10, 4);
            hi = new[3].1;
            let f = nodes(&new);
            panels.extend(panels_from(&new, &f, &psd(&f)?));
            continue;
        }
        if e_lo > tol / 4.0 || e_hi > tol / 4.0 {
            return Err(Error::Unsupported {
                reason: format!(
                    "the output PSD does not decay fast enough to integrate up to {:e} Hz and down to {:e} Hz (a displacement under a 1/n^2 road without cut-off?)",
                    BAND_LIMITS.1, BAND_LIMITS.0
                ),
            });
        }
        if error + e_lo + e_hi <= tol {
            return Ok((total + t_lo + t_hi, error + e_lo + e_hi));
        }
        // split every panel whose error is above its share
        let share = tol / (2.0 * panels.len() as f64);
        let (split, keep): (Vec<Panel>, Vec<Panel>) =
            panels.into_iter().partition(|p| p.error > share);
        let halves: Vec<(f64, f64)> = split
            .iter()
            .flat_map(|p| {
                let m = (p.a + p.b) / 2.0;
                [(p.a, m), (m, p.b)]
            })
            .collect();
        let f = nodes(&halves);
        panels = keep;
        panels.extend(panels_from(&halves, &f, &psd(&f)?));
    }
    let total: f64 = panels.iter().map(|p| p.integral).sum();
    Err(Error::NoConvergence {
        algorithm: "ride_rms quadrature",
        iterations: MAX_ROUNDS,
        residual: panels.iter().map(|p| p.error).sum::<f64>() / total.abs(),
    })
}

/// The r.m.s. of the output `output` of `model` under the stationary random
/// `road`, frequency weighted by `weighting` (`None`: unweighted), with the
/// wheel delays exact:
///
/// ```text
/// σ² = ∫₀^∞ |Σ_i H_i(j2πf) e^{-j2πf τ_i}|² G(f) |W(j2πf)|² df
/// ```
///
/// `H_i` the response of the output to wheel `i`'s displacement input
/// ([`SecondOrderModel::frequency_response`], `w'` folded in), `τ_i` its
/// delay, `G` the road's one-sided temporal PSD
/// ([`RoadInput::temporal_psd`]). The cross-spectra of the delayed inputs
/// are in the modulus of the sum: every wheel sees the same profile.
///
/// Quadrature: adaptive Gauss–Kronrod (7-15) in `ln f`, 14 panels on
/// 1 mHz–10 kHz refined by bisection until the sum of the panel error
/// estimates (QUADPACK's `|K15 - G7| min(1, (200 |K15 - G7| / |K15|)^1.5)`)
/// and of the tails is below `1e-9` of the variance. The tails beyond the
/// band are integrated from the local power law, in `ln f`, of `f` times the
/// PSD without the wheels' cross-spectra (their average over the delay
/// ripple `e^{-jω(τ_i - τ_k)}`, which far above `1/|τ_i - τ_k|` oscillates
/// too fast to follow), with the change of that law over the last unit of
/// `ln f` as their error; the band is extended by two decades while a
/// tail's error exceeds its share (up to 0.1 µHz–10 MHz). Inside the band
/// the bisection resolves the ripple. Measured on the crew model (tests):
/// agreement with the Lyapunov solution to 4e-12 (weighted head and seat)
/// and 2e-9 (unweighted chassis); about 500 frequencies for one wheel, 800
/// for two wheels 0.5 s apart (weighted head).
///
/// # Errors
///
/// [`Error::InvalidArgument`] for a road without random profile, a speed
/// `<= 0`, a negative or non-finite delay, no wheel or one twice;
/// [`Error::UnknownName`] for an output or wheel input the model lacks;
/// [`Error::WrongInputKind`] for a wheel naming a force input; the errors of
/// [`SecondOrderModel::frequency_response`]; [`Error::Unsupported`] when the
/// PSD is not integrable (an undamped mode, or an output that does not roll
/// off), [`Error::NoConvergence`] if the tolerance is not met.
///
/// # Examples
///
/// A body on its suspension over a class-C road: the road PSD is
/// `G(f) = Gd(n0) n0² V / f²`, proportional to the speed, so the weighted
/// r.m.s. acceleration grows as `√V`.
///
/// ```
/// use lumped_model::comfort::{ride_rms, Weighting};
/// use lumped_model::road::{Iso8608, RoadInput};
/// use lumped_model::{OutputMap, SecondOrderSystem};
/// use nalgebra::DMatrix;
///
/// let (m, c, k) = (400.0, 1500.0, 20_000.0);
/// let mut acc = OutputMap::zeros(1, 1, 1, 0);
/// acc.a[(0, 0)] = 1.0;
/// let car = SecondOrderSystem::new(
///     DMatrix::from_element(1, 1, m),
///     DMatrix::from_element(1, 1, c),
///     DMatrix::from_element(1, 1, k),
/// )?
/// .with_displacement_inputs(["road"], DMatrix::from_element(1, 1, -k), DMatrix::from_element(1, 1, -c))?
/// .with_outputs(["acc"], acc)?;
/// let slow = RoadInput::iso8608(Iso8608::C, 10.0).wheel("road", 0.0);
/// let fast = RoadInput::iso8608(Iso8608::C, 20.0).wheel("road", 0.0);
/// let a10 = ride_rms(&car, &slow, "acc", Some(Weighting::Wk))?;
/// let a20 = ride_rms(&car, &fast, "acc", Some(Weighting::Wk))?;
/// assert!((a20 / a10 - 2f64.sqrt()).abs() < 1e-8); // G(f) = Gd(f/V)/V ∝ V for Gd ∝ n^-2
/// assert!(ride_rms(&car, &slow, "speed", None).is_err());
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn ride_rms<M: SecondOrderModel + ?Sized>(
    model: &M,
    road: &RoadInput,
    output: &str,
    weighting: Option<Weighting>,
) -> Result<f64> {
    let integrand = Integrand::new(model, road, output, weighting)?;
    let (variance, _) = integrate(&|f: &[f64]| integrand.psd(f), &|f: &[f64]| {
        integrand.spectrum(f, false, false)
    })?;
    Ok(variance.max(0.0).sqrt())
}

/// The one-sided PSD of the (weighted) output at each of `f_hz` (Hz, each
/// positive): the integrand of [`ride_rms`], for plots.
///
/// # Errors
///
/// As [`ride_rms`], [`Error::InvalidArgument`] for a frequency that is
/// not positive and finite, and [`Error::Unsupported`] at a frequency where
/// the PSD overflows `f64` or rounds to zero though the response is not
/// zero. The PSD is formed as the square of `|Σ_i H_i e^{-jωτ_i}| |W| G^½`,
/// so that the road PSD `G` (about `1/f²`) and the weighting `|W|²` (about
/// `f⁴` at low frequency) may over- and underflow where their product does
/// not.
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::ride_psd;
/// use lumped_model::road::{Iso8608, RoadInput};
/// use lumped_model::{OutputMap, SecondOrderSystem};
/// use nalgebra::DMatrix;
///
/// let mut z = OutputMap::zeros(1, 1, 1, 0);
/// z.q[(0, 0)] = 1.0;
/// let body = SecondOrderSystem::new(
///     DMatrix::from_element(1, 1, 400.0),
///     DMatrix::from_element(1, 1, 1500.0),
///     DMatrix::from_element(1, 1, 20_000.0),
/// )?
/// .with_displacement_inputs(["road"], DMatrix::from_element(1, 1, -20_000.0), DMatrix::from_element(1, 1, -1500.0))?
/// .with_outputs(["z"], z)?;
/// let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel("road", 0.0);
/// // far below the body mode the body follows the road: its PSD is the road's
/// let s = ride_psd(&body, &road, "z", None, &[0.01])?;
/// assert!((s[0] / road.temporal_psd(0.01)? - 1.0).abs() < 1e-3);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn ride_psd<M: SecondOrderModel + ?Sized>(
    model: &M,
    road: &RoadInput,
    output: &str,
    weighting: Option<Weighting>,
    f_hz: &[f64],
) -> Result<Vec<f64>> {
    if let Some(f) = f_hz.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
        return Err(Error::InvalidArgument {
            name: "f_hz",
            reason: format!("frequencies must be positive and finite, got {f}"),
        });
    }
    Integrand::new(model, road, output, weighting)?.spectrum(f_hz, true, true)
}
