//! A fixed quadrature rule in frequency for the spectral integrals of a
//! road: the nodes of [`spectral_gradients`](super::spectral_gradients)
//! checked against the adaptive [`ride_rms`].

use nalgebra::{Complex, DVector};

use super::{SpectralNode, SpectralOutput, spectral_gradients};
use crate::comfort::{Weighting, ride_rms};
use crate::road::RoadInput;
use crate::state_space::names::position;
use crate::units::{hz_of_omega, omega_of_hz};
use crate::{Error, Result, SecondOrderModel};

/// Eight-point Gauss-Legendre on [-1, 1]: positive nodes and their weights.
const GL_X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// Band of the rule (Hz): below 0.1 mHz the integrands of ride outputs fall
/// at least as `f³`, above 1 kHz a vehicle's response has fallen by many
/// decades.
const BAND: (f64, f64) = (1e-4, 1e3);
/// End of the low band and of the band that resolves the delays (Hz).
const LOW: f64 = 0.1;
const HIGH: f64 = 40.0;
/// Panel lengths in `ln f` below [`LOW`], between [`LOW`] and [`HIGH`],
/// above [`HIGH`], and the panel length in `f` times the longest delay
/// between [`LOW`] and [`HIGH`], at level 0; each level halves them.
const LOG_STEPS: (f64, f64, f64) = (4.0, 0.64, 4.0);
const DELAY_STEP: f64 = 4.0;
/// Finest level [`SpectralRule::for_ride`] tries.
///
/// # Examples
///
/// ```
/// use lumped_model::road::{Iso8608, RoadInput};
/// use lumped_model::sensitivity::{MAX_LEVEL, SpectralRule};
/// # use lumped_model::design::doc_support::Body;
/// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
/// assert!(SpectralRule::new(&Body::default(), &road, MAX_LEVEL + 1).is_err());
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub const MAX_LEVEL: u32 = 7;

/// A fixed quadrature rule for the spectral integrals of a road
///
/// ```text
/// σ² = ∫₀^∞ |Σ_i H_i(j2πf) e^{-j2πf τ_i}|² G(f) |W(j2πf)|² df  ≈  Σ_k w_k G(f_k) |W(j2πf_k)|² |Σ_i H_i e^{-j2πf_k τ_i}|²
/// ```
///
/// (the integral of [`ride_rms`]): composite 8-point Gauss-Legendre on
/// panels from 0.1 mHz to 1 kHz, of `4·2^-level` in `ln f` below 0.1 Hz
/// and above 40 Hz, of `0.64·2^-level` in `ln f` but at most
/// `4·2^-level / τ_max` Hz (so that the delays' ripple `cos(2πf τ)` is resolved) in between.
/// Its [`nodes`](Self::nodes) carry `w_k G(f_k)` and the input combination
/// `e^{-j2πf_k τ_i}` on each wheel's input, ready for
/// [`spectral_gradients`]; [`weights`](Self::weights) gives the
/// `|W(j2πf_k)|²` of a frequency weighting as that function's per-output
/// weights.
///
/// On one set of nodes the integrals are smooth functions of the model's
/// parameters with exact gradients, which the adaptive rule of
/// [`ride_rms`] (its panels change with the parameters) is not: the rule
/// of an optimisation. [`for_ride`](Self::for_ride) picks the coarsest
/// level that agrees with [`ride_rms`] within a relative tolerance on the
/// outputs asked for, and [`relative_error`](Self::relative_error) checks
/// it again at another design.
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::{Weighting, ride_rms};
/// use lumped_model::road::{Iso8608, RoadInput};
/// use lumped_model::sensitivity::SpectralRule;
/// use lumped_model::{OutputMap, SecondOrderSystem};
/// use nalgebra::DMatrix;
///
/// let one = |v| DMatrix::from_element(1, 1, v);
/// let mut acc = OutputMap::zeros(1, 1, 1, 0);
/// acc.a[(0, 0)] = 1.0;
/// let car = SecondOrderSystem::new(one(400.0), one(1500.0), one(20_000.0))?
///     .with_displacement_inputs(["road"], one(-20_000.0), one(-1500.0))?
///     .with_outputs(["acc"], acc)?;
/// let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("road", 0.0);
/// let rule = SpectralRule::for_ride(&car, &road, &[("acc", Some(Weighting::Wk))], 1e-6)?;
/// let exact = ride_rms(&car, &road, "acc", Some(Weighting::Wk))?;
/// assert!((rule.rms(&car, "acc", Some(Weighting::Wk))? / exact - 1.0).abs() < 1e-6);
/// assert!(rule.len() < 1000);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralRule {
    nodes: Vec<SpectralNode>,
    level: u32,
    band: (f64, f64),
    road: RoadInput,
}

impl SpectralRule {
    /// The rule of `level` (0: coarsest, 104 nodes for two wheels 0.24 s
    /// apart; each level about doubles the nodes) for `road` under
    /// `model`'s displacement inputs.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for a non-positive speed, a negative wheel
    /// position or a level above [`MAX_LEVEL`];
    /// [`Error::UnknownName`] for a wheel that is not a displacement input
    /// of the model.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// use lumped_model::sensitivity::SpectralRule;
    /// use lumped_model::SecondOrderSystem;
    /// use nalgebra::DMatrix;
    ///
    /// let one = |v| DMatrix::from_element(1, 1, v);
    /// let car = SecondOrderSystem::new(one(400.0), one(1500.0), one(20_000.0))?
    ///     .with_displacement_inputs(["road"], one(-20_000.0), one(-1500.0))?;
    /// let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("road", 0.0);
    /// let coarse = SpectralRule::new(&car, &road, 0)?;
    /// let fine = SpectralRule::new(&car, &road, 1)?;
    /// assert!(fine.len() > coarse.len() * 3 / 2);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new<M: SecondOrderModel + ?Sized>(
        model: &M,
        road: &RoadInput,
        level: u32,
    ) -> Result<Self> {
        Self::with_band(model, road, level, BAND)
    }

    /// The rule of `level` on the band `band` (Hz, `0 < low < 0.1`,
    /// `40 < high`) instead of 0.1 mHz to 1 kHz: for outputs whose spectra
    /// reach further (a travel under a road whose PSD falls as `f⁻²` only).
    ///
    /// # Errors
    ///
    /// As [`new`](Self::new), and [`Error::InvalidArgument`] for a band
    /// outside those limits.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// use lumped_model::sensitivity::SpectralRule;
    /// use lumped_model::SecondOrderSystem;
    /// use nalgebra::DMatrix;
    ///
    /// let one = |v| DMatrix::from_element(1, 1, v);
    /// let car = SecondOrderSystem::new(one(400.0), one(1500.0), one(20_000.0))?
    ///     .with_displacement_inputs(["road"], one(-20_000.0), one(-1500.0))?;
    /// let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("road", 0.0);
    /// let wide = SpectralRule::with_band(&car, &road, 0, (1e-6, 1e5))?;
    /// assert_eq!(wide.band(), (1e-6, 1e5));
    /// assert!(wide.len() > SpectralRule::new(&car, &road, 0)?.len());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_band<M: SecondOrderModel + ?Sized>(
        model: &M,
        road: &RoadInput,
        level: u32,
        band: (f64, f64),
    ) -> Result<Self> {
        if !(band.0 > 0.0 && band.0 < LOW && band.1 > HIGH && band.1.is_finite()) {
            return Err(Error::InvalidArgument {
                name: "band",
                reason: format!(
                    "must be 0 < low < {LOW} Hz and {HIGH} Hz < high < inf, got {band:?}"
                ),
            });
        }
        if level > MAX_LEVEL {
            return Err(Error::InvalidArgument {
                name: "level",
                reason: format!("at most {MAX_LEVEL}, got {level}"),
            });
        }
        road.checked()?;
        let names = model.displacement_input_names();
        let n_inputs = names.len() + model.force_input_names().len();
        let mut wheels = Vec::with_capacity(road.wheels().len());
        for wheel in road.wheels() {
            let i = position("input", &names, &wheel.input)?;
            wheels.push((i, road.delay(wheel)));
        }
        let scale = 0.5f64.powi(level as i32);
        let steps = (
            LOG_STEPS.0 * scale,
            LOG_STEPS.1 * scale,
            LOG_STEPS.2 * scale,
        );
        let longest = wheels.iter().map(|w| w.1).fold(0.0, f64::max);
        let max_width = if longest > 0.0 {
            DELAY_STEP * scale / longest
        } else {
            f64::INFINITY
        };
        let mut nodes = Vec::new();
        let mut a = band.0;
        while a < band.1 {
            let b = if a < LOW {
                (a * steps.0.exp()).min(LOW)
            } else if a < HIGH {
                (a + (a * steps.1.exp_m1()).min(max_width)).min(HIGH)
            } else {
                (a * steps.2.exp()).min(band.1)
            };
            let (mid, half) = ((a + b) / 2.0, (b - a) / 2.0);
            for (x, w) in GL_X.iter().zip(&GL_W) {
                for f in [mid - half * x, mid + half * x] {
                    let omega = omega_of_hz(f);
                    let mut inputs = DVector::from_element(n_inputs, Complex::new(0.0, 0.0));
                    for &(i, delay) in &wheels {
                        inputs[i] += Complex::from_polar(1.0, -omega * delay);
                    }
                    nodes.push(SpectralNode {
                        omega,
                        weight: w * half * road.temporal_psd(f)?,
                        inputs,
                    });
                }
            }
            a = b;
        }
        Ok(Self {
            nodes,
            level,
            band,
            road: road.clone(),
        })
    }

    /// The coarsest rule (level 0 to [`MAX_LEVEL`]) whose r.m.s. of each of
    /// `outputs` (name, weighting) is within `tolerance` (relative) of
    /// [`ride_rms`] on `model`.
    ///
    /// # Errors
    ///
    /// As [`new`](Self::new) and [`ride_rms`]; [`Error::InvalidArgument`]
    /// for a tolerance that is not positive and finite, or no output;
    /// [`Error::NoConvergence`] (residual: the largest relative error)
    /// when the finest level misses the tolerance.
    ///
    /// # Examples
    ///
    /// See [`SpectralRule`].
    pub fn for_ride<M: SecondOrderModel + ?Sized>(
        model: &M,
        road: &RoadInput,
        outputs: &[(&str, Option<Weighting>)],
        tolerance: f64,
    ) -> Result<Self> {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(Error::InvalidArgument {
                name: "tolerance",
                reason: format!("must be positive and finite, got {tolerance}"),
            });
        }
        if outputs.is_empty() {
            return Err(Error::InvalidArgument {
                name: "outputs",
                reason: "at least one output to check the rule on".to_owned(),
            });
        }
        let exact = outputs
            .iter()
            .map(|(o, w)| ride_rms(model, road, o, *w))
            .collect::<Result<Vec<_>>>()?;
        let band = Self::band_for(model, road, outputs, &exact, tolerance)?;
        let mut worst = f64::INFINITY;
        for level in 0..=MAX_LEVEL {
            let rule = Self::with_band(model, road, level, band)?;
            worst = rule.worst(model, outputs, &exact)?;
            if worst <= tolerance {
                return Ok(rule);
            }
        }
        Err(Error::NoConvergence {
            algorithm: "SpectralRule::for_ride",
            iterations: MAX_LEVEL as usize + 1,
            residual: worst,
        })
    }

    /// The band whose tails hold less than `tolerance / 4` of each
    /// output's variance: from 0.1 mHz to 1 kHz, extended by two decades
    /// at a time (up to 0.1 µHz and 10 MHz, as `ride_rms`) while
    /// `f S(f)` at an end (the tail of a spectrum falling as `f⁻²`) is above
    /// that share.
    fn band_for<M: SecondOrderModel + ?Sized>(
        model: &M,
        road: &RoadInput,
        outputs: &[(&str, Option<Weighting>)],
        exact: &[f64],
        tolerance: f64,
    ) -> Result<(f64, f64)> {
        let names = model.displacement_input_names();
        let n_inputs = names.len() + model.force_input_names().len();
        let tail = |f: f64| -> Result<f64> {
            let omega = omega_of_hz(f);
            let mut inputs = DVector::from_element(n_inputs, Complex::new(0.0, 0.0));
            for wheel in road.wheels() {
                if let Some(i) = names.iter().position(|n| *n == wheel.input) {
                    inputs[i] += Complex::from_polar(1.0, -omega * road.delay(wheel));
                }
            }
            let node = [SpectralNode {
                omega,
                weight: f * road.temporal_psd(f)?,
                inputs,
            }];
            let shaping: Vec<Option<[f64; 1]>> = outputs
                .iter()
                .map(|(_, w)| w.map(|w| [w.response(f).norm_sqr()]))
                .collect();
            let out: Vec<SpectralOutput<'_>> = outputs
                .iter()
                .zip(&shaping)
                .map(|((name, _), w)| SpectralOutput {
                    name,
                    weights: w.as_ref().map(|w| &w[..]),
                })
                .collect();
            let values = spectral_gradients(model, &out, &node, &[])?;
            Ok(values
                .iter()
                .zip(exact)
                .filter(|(_, e)| **e > 0.0)
                .map(|(v, e)| v.value() / (e * e))
                .fold(0.0, f64::max))
        };
        let (mut lo, mut hi) = BAND;
        while lo > 1.01e-7 && tail(lo)? > tolerance / 4.0 {
            lo /= 100.0;
        }
        while hi < 0.99e7 && tail(hi)? > tolerance / 4.0 {
            hi *= 100.0;
        }
        Ok((lo, hi))
    }

    fn worst<M: SecondOrderModel + ?Sized>(
        &self,
        model: &M,
        outputs: &[(&str, Option<Weighting>)],
        exact: &[f64],
    ) -> Result<f64> {
        let weights: Vec<Option<Vec<f64>>> =
            outputs.iter().map(|(_, w)| self.weights(*w)).collect();
        let spectral: Vec<SpectralOutput<'_>> = outputs
            .iter()
            .zip(&weights)
            .map(|((name, _), w)| SpectralOutput {
                name,
                weights: w.as_deref(),
            })
            .collect();
        let values = spectral_gradients(model, &spectral, &self.nodes, &[])?;
        Ok(values
            .iter()
            .zip(exact)
            .map(|(v, e)| relative(v.value().max(0.0).sqrt(), *e))
            .fold(0.0, f64::max))
    }

    /// The nodes, for [`spectral_gradients`].
    pub fn nodes(&self) -> &[SpectralNode] {
        &self.nodes
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the rule has no node (never: a rule covers its band).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The level (0: coarsest; each level halves the panels).
    pub fn level(&self) -> u32 {
        self.level
    }

    /// The band (Hz).
    pub fn band(&self) -> (f64, f64) {
        self.band
    }

    /// The road the rule integrates.
    pub fn road(&self) -> &RoadInput {
        &self.road
    }

    /// `|W(j2πf_k)|²` at each node for `weighting`, as the `weights` of a
    /// [`SpectralOutput`] (`None` for `None`: the nodes' weights alone).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// use lumped_model::sensitivity::SpectralRule;
    /// # use lumped_model::design::doc_support::Body;
    /// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
    /// let rule = SpectralRule::new(&Body::default(), &road, 1)?;
    /// let wk = rule.weights(Some(Weighting::Wk)).unwrap();
    /// assert_eq!(wk.len(), rule.len());
    /// assert!(rule.weights(None).is_none());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn weights(&self, weighting: Option<Weighting>) -> Option<Vec<f64>> {
        weighting.map(|w| {
            self.nodes
                .iter()
                .map(|n| w.response(hz_of_omega(n.omega)).norm_sqr())
                .collect()
        })
    }

    /// The rule's r.m.s. of `output`, weighted by `weighting`, on `model`.
    ///
    /// # Errors
    ///
    /// As [`spectral_gradients`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// use lumped_model::sensitivity::SpectralRule;
    /// # use lumped_model::design::doc_support::Body;
    /// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
    /// let rule = SpectralRule::new(&Body::default(), &road, 1)?;
    /// let a = rule.rms(&Body::default(), "acc", Some(Weighting::Wk))?;
    /// assert!(a > 0.1 && a < 10.0);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn rms<M: SecondOrderModel + ?Sized>(
        &self,
        model: &M,
        output: &str,
        weighting: Option<Weighting>,
    ) -> Result<f64> {
        let w = self.weights(weighting);
        let out = [SpectralOutput {
            name: output,
            weights: w.as_deref(),
        }];
        let v = spectral_gradients(model, &out, &self.nodes, &[])?;
        Ok(v.first().map_or(0.0, |v| v.value().max(0.0).sqrt()))
    }

    /// `|rule / ride_rms - 1|` for `output` on `model`: how far the rule is
    /// from the adaptive integral at this design.
    ///
    /// # Errors
    ///
    /// As [`rms`](Self::rms) and [`ride_rms`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    /// use lumped_model::road::{Iso8608, RoadInput};
    /// use lumped_model::sensitivity::SpectralRule;
    /// # use lumped_model::design::doc_support::Body;
    /// let road = RoadInput::iso8608(Iso8608::C, 15.0).wheel_at("road", 0.0);
    /// let rule = SpectralRule::new(&Body::default(), &road, 1)?;
    /// assert!(rule.relative_error(&Body::default(), "acc", Some(Weighting::Wk))? < 1e-4);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn relative_error<M: SecondOrderModel + ?Sized>(
        &self,
        model: &M,
        output: &str,
        weighting: Option<Weighting>,
    ) -> Result<f64> {
        let exact = ride_rms(model, &self.road, output, weighting)?;
        Ok(relative(self.rms(model, output, weighting)?, exact))
    }
}

fn relative(value: f64, exact: f64) -> f64 {
    if exact == 0.0 {
        value.abs()
    } else {
        (value / exact - 1.0).abs()
    }
}
