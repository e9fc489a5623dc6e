//! Exposure values of a weighted acceleration record (ISO 2631-1:1997, 6).

use super::filter::checked_signal;
use crate::{Error, Result, scale};

/// How a running r.m.s. value integrates the recent past (ISO 2631-1:1997,
/// 6.3.1; the "integration time" `τ`, 1 s by default).
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::{Exposure, RunningRms};
///
/// let x = vec![1.0; 2000]; // 1 m/s² for 2 s at 1 kHz
/// let e = Exposure::new(&x, 1000.0)?;
/// assert!((e.mtvv(RunningRms::Linear) - 1.0).abs() < 1e-12);
/// assert!((e.mtvv(RunningRms::Exponential) - (1.0 - (-2.0_f64).exp()).sqrt()).abs() < 1e-3);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunningRms {
    /// `a(t0) = [1/τ ∫_{t0-τ}^{t0} a²(t) dt]^½` (ISO 2631-1, eq. 2).
    Linear,
    /// `a(t0) = [1/τ ∫_{-∞}^{t0} a²(t) e^{(t-t0)/τ} dt]^½` (ISO 2631-1, eq. 3;
    /// ISO 8041 "exponential averaging").
    Exponential,
}

/// ISO 2631-1:1997, 6.2.1: above this crest factor the basic (r.m.s.)
/// method may underestimate the effect of the vibration.
pub const CREST_FACTOR_LIMIT: f64 = 9.0;

/// ISO 2631-1:1997, 6.3.3, eq. (8): the running r.m.s. method is to be
/// reported as well when `MTVV / a_w` exceeds this.
pub const MTVV_RATIO_LIMIT: f64 = 1.5;

/// ISO 2631-1:1997, 6.3.3, eq. (9): the fourth-power dose method is to be
/// reported as well when `VDV / (a_w T^¼)` exceeds this.
pub const VDV_RATIO_LIMIT: f64 = 1.75;

/// The exposure values of one frequency-weighted acceleration record
/// `a_w[k]` sampled at `fs` (duration `T = N / fs`, sums as integrals of
/// the sampled signal, `∫ f dt ≈ Σ f[k] / fs`):
///
/// ```text
/// a_w  = [1/T ∫ a² dt]^½              r.m.s.                     ISO 2631-1, eq. (1)
/// VDV  = [∫ a⁴ dt]^¼     (m/s^1.75)   vibration dose value       ISO 2631-1, eq. (5)
/// MSDV = [∫ a² dt]^½     (m/s^1.5)    motion sickness dose value ISO 2631-1, 9.2.2 (with Wf)
/// MTVV = max_t0 a(t0)                 running r.m.s. (RunningRms) ISO 2631-1, eq. (4)
/// CF   = max|a| / a_w                 crest factor               ISO 2631-1, 6.2.1
/// ```
///
/// # Examples
///
/// ```
/// use lumped_model::comfort::{Exposure, RunningRms, Weighting};
///
/// // 60 s of a 1 m/s² (peak) sine at 5 Hz, sampled at 1 kHz
/// let fs = 1000.0;
/// let a: Vec<f64> = (0..60_000)
///     .map(|k| (2.0 * std::f64::consts::PI * 5.0 * k as f64 / fs).sin())
///     .collect();
/// let e = Exposure::new(&a, fs)?;
/// assert!((e.rms() - 0.5_f64.sqrt()).abs() < 1e-9);
/// // ∫ sin⁴ = 3T/8
/// assert!((e.vdv() - (3.0 * 60.0 / 8.0_f64).powf(0.25)).abs() < 1e-9);
/// assert!((e.crest_factor().unwrap() - 2.0_f64.sqrt()).abs() < 1e-6);
/// assert!(!e.additional_methods().any()); // a steady sine: r.m.s. suffices
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Exposure {
    /// The record scaled by `2^-exponent` (exact), its largest magnitude in `[1, 2)`.
    signal: Vec<f64>,
    /// The power of two the record was scaled by.
    exponent: i32,
    fs: f64,
    integration_time: f64,
    /// `Σ a²` and `Σ a⁴` of the scaled record (in `[1, 4N]` and `[1, 16N]`).
    sum2: f64,
    sum4: f64,
    peak: f64,
}

/// Which additional evaluations ISO 2631-1:1997, 6.2.1 and 6.3.3 call for
/// (each `true` when its ratio exceeds its limit).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AdditionalMethods {
    /// Crest factor above [`CREST_FACTOR_LIMIT`] (9).
    pub crest_factor: bool,
    /// `MTVV / a_w` above [`MTVV_RATIO_LIMIT`] (1.5), with the linear running r.m.s.
    pub mtvv: bool,
    /// `VDV / (a_w T^¼)` above [`VDV_RATIO_LIMIT`] (1.75).
    pub vdv: bool,
}

impl AdditionalMethods {
    /// Whether any additional method is called for.
    pub fn any(&self) -> bool {
        self.crest_factor || self.mtvv || self.vdv
    }
}

impl Exposure {
    /// The exposure values of `weighted` (already frequency weighted, m/s²)
    /// sampled at `fs` Hz, with a 1 s running-r.m.s. integration time.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] for an empty signal or a sampling rate that
    /// is not positive and finite, [`Error::NonFinite`] at the first NaN or
    /// infinity, [`Error::Unsupported`] naming the value (r.m.s., VDV, MSDV,
    /// duration, running r.m.s.) when one is not representable in `f64`: it
    /// overflows, or it rounds to zero though the record is not zero.
    ///
    /// The sums are formed on the record scaled by a power of two (exact),
    /// as LAPACK's `dnrm2` scales a sum of squares, so that neither the
    /// squares nor the fourth powers overflow or underflow on the way: a
    /// record of `1e-170` or `1e160` m/s² has the exact r.m.s. and VDV of
    /// its values, and only a value that itself lies outside `f64` is refused.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Exposure;
    ///
    /// // (1e160)^4 overflows f64, the VDV (∫ a⁴ dt)^¼ does not
    /// let e = Exposure::new(&[1e160; 2], 100.0)?;
    /// assert!((e.rms() / 1e160 - 1.0).abs() < 1e-15);
    /// assert!((e.vdv() / (1e160 * 0.02_f64.powf(0.25)) - 1.0).abs() < 1e-15);
    /// // a sample rate so low that the VDV itself overflows is refused
    /// assert!(Exposure::new(&[1e300; 2], 1e-300).is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new(weighted: &[f64], fs: f64) -> Result<Self> {
        checked_signal(weighted)?;
        if !(fs.is_finite() && fs > 0.0) {
            return Err(Error::InvalidArgument {
                name: "fs",
                reason: format!("sampling rate must be positive and finite, got {fs}"),
            });
        }
        let peak = weighted.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let exponent = scale::exponent(peak);
        let signal: Vec<f64> = weighted
            .iter()
            .map(|v| scale::ldexp(*v, -exponent))
            .collect();
        let (mut sum2, mut sum4) = (0.0, 0.0);
        for v in &signal {
            let v2 = v * v;
            sum2 += v2;
            sum4 += v2 * v2;
        }
        let exposure = Self {
            signal,
            exponent,
            fs,
            integration_time: 1.0,
            sum2,
            sum4,
            peak,
        };
        exposure.representable()?;
        Ok(exposure)
    }

    /// Fails with [`Error::Unsupported`] when a value of the exposure
    /// overflows `f64` or rounds to zero for a record that is not zero.
    fn representable(&self) -> Result<()> {
        let nonzero = self.peak > 0.0;
        let width = self.integration_time * self.fs;
        // the running r.m.s. at the peak sample is at least peak / √max(τ fs, 1)
        let running = scale::ldexp(1.0 / width.max(1.0).sqrt(), self.exponent);
        for (what, value) in [
            ("r.m.s.", self.rms()),
            ("VDV", self.vdv()),
            ("MSDV", self.msdv()),
            ("duration", self.duration()),
            ("running r.m.s.", running),
        ] {
            let wrong = if !value.is_finite() {
                Some("overflows")
            } else if nonzero && value == 0.0 {
                Some("underflows")
            } else {
                None
            };
            if let Some(how) = wrong {
                return Err(Error::Unsupported {
                    reason: format!(
                        "the {what} of the record {how} f64 (peak {:e} m/s², fs {} Hz, tau {} s)",
                        self.peak, self.fs, self.integration_time
                    ),
                });
            }
        }
        Ok(())
    }

    /// The same exposure with the running-r.m.s. integration time `tau`
    /// (seconds; ISO 2631-1 recommends 1 s).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `tau` is finite and at least one
    /// sampling interval, and `tau fs` (the window in samples) is finite;
    /// [`Error::Unsupported`] when the running r.m.s. would round to zero
    /// (a window of more than about `1e308` samples on a tiny record).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::{Exposure, RunningRms};
    ///
    /// let mut x = vec![0.0; 4000];
    /// x[1000..1500].fill(2.0); // 0.5 s at 2 m/s²
    /// let e = Exposure::new(&x, 1000.0)?;
    /// assert!((e.mtvv(RunningRms::Linear) - 2.0 * 0.5_f64.sqrt()).abs() < 1e-12);
    /// let short = e.with_integration_time(0.25)?;
    /// assert!((short.mtvv(RunningRms::Linear) - 2.0).abs() < 1e-12);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_integration_time(mut self, tau: f64) -> Result<Self> {
        if !(tau.is_finite() && tau * self.fs >= 1.0 && (tau * self.fs).is_finite()) {
            return Err(Error::InvalidArgument {
                name: "tau",
                reason: format!(
                    "integration time must be finite and at least one sample (1/fs = {}), got {tau}",
                    1.0 / self.fs
                ),
            });
        }
        self.integration_time = tau;
        self.representable()?;
        Ok(self)
    }

    /// Duration of the record `T = N / fs` (s).
    pub fn duration(&self) -> f64 {
        self.signal.len() as f64 / self.fs
    }

    /// The running-r.m.s. integration time `τ` (s).
    pub fn integration_time(&self) -> f64 {
        self.integration_time
    }

    /// Weighted r.m.s. acceleration `a_w` (m/s²).
    pub fn rms(&self) -> f64 {
        scale::ldexp(self.scaled_rms(), self.exponent)
    }

    /// The r.m.s. of the scaled record.
    fn scaled_rms(&self) -> f64 {
        (self.sum2 / self.signal.len() as f64).sqrt()
    }

    /// Vibration dose value `VDV = [∫ a⁴ dt]^¼` (m/s^1.75).
    pub fn vdv(&self) -> f64 {
        let q = self.sum4 / self.fs;
        let root = if q.is_finite() && q >= f64::MIN_POSITIVE {
            q.powf(0.25)
        } else {
            // fs near the ends of the range: the quotient alone over- or underflows
            self.sum4.powf(0.25) / self.fs.powf(0.25)
        };
        scale::ldexp(root, self.exponent)
    }

    /// Motion sickness dose value `MSDV = [∫ a² dt]^½` (m/s^1.5); meaningful
    /// for a record weighted with [`Weighting::Wf`](super::Weighting::Wf).
    pub fn msdv(&self) -> f64 {
        let q = self.sum2 / self.fs;
        let root = if q.is_finite() && q >= f64::MIN_POSITIVE {
            q.sqrt()
        } else {
            self.sum2.sqrt() / self.fs.sqrt()
        };
        scale::ldexp(root, self.exponent)
    }

    /// Largest absolute value of the weighted signal (m/s²).
    pub fn peak(&self) -> f64 {
        self.peak
    }

    /// Crest factor `max|a| / a_w`, `None` for a record that is zero throughout.
    pub fn crest_factor(&self) -> Option<f64> {
        let rms = self.scaled_rms();
        (rms > 0.0).then(|| scale::ldexp(self.peak, -self.exponent) / rms)
    }

    /// The running r.m.s. value at every sample (m/s²), integration time
    /// [`Exposure::integration_time`].
    ///
    /// The samples are read as in [`Exposure::rms`] and [`Exposure::vdv`]:
    /// sample `k` stands for `a[k]` held over `[k/fs, (k+1)/fs)`, and the
    /// value at sample `k` is the one at the end of that interval,
    /// `t0 = (k+1)/fs`.
    ///
    /// Linear: ISO 2631-1 eq. (2) integrated exactly over the last `τ`
    /// seconds of that piecewise-constant signal. With `τ fs = m + φ`
    /// (`m` whole samples, `0 <= φ < 1`) that is the `m` latest samples in
    /// full and the fraction `φ` of the one before, divided by `τ fs`; at
    /// the start, where less than `τ` has elapsed, the integral from 0 (still
    /// divided by `τ`). Exponential: `r[k] = α r[k-1] + (1 - α) a²[k]`,
    /// `α = e^{-1/(τ fs)}`, the exact response of `τ r' = a² - r` to `a²`
    /// held over each step (eq. 3 for the same signal), so a constant `a`
    /// gives `a (1 - e^{-t0/τ})^½` at any `τ fs`.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::{Exposure, RunningRms};
    ///
    /// // τ fs = 2.52 is not a whole number of samples: the window takes two
    /// // samples and 0.52 of a third, and a constant 1 m/s² reads 1
    /// let e = Exposure::new(&[1.0; 10], 2.52)?;
    /// let r = e.running_rms(RunningRms::Linear);
    /// assert!((r[9] - 1.0).abs() < 1e-15);
    /// // before τ has elapsed: the integral from 0 (2 samples) over τ
    /// assert!((r[1] - (2.0 / 2.52_f64).sqrt()).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn running_rms(&self, kind: RunningRms) -> Vec<f64> {
        self.scaled_running(kind)
            .into_iter()
            .map(|r| scale::ldexp(r, self.exponent))
            .collect()
    }

    /// The running r.m.s. of the scaled record.
    fn scaled_running(&self, kind: RunningRms) -> Vec<f64> {
        let tau = self.integration_time;
        let squares = self.signal.iter().map(|v| v * v);
        match kind {
            RunningRms::Linear => {
                let width = tau * self.fs;
                let whole = width.floor();
                let fraction = width - whole;
                // a window longer than the record never drops a sample
                let m = if whole < self.signal.len() as f64 {
                    whole as usize
                } else {
                    usize::MAX
                };
                linear_running(&squares.collect::<Vec<f64>>(), m, fraction)
                    .into_iter()
                    .map(|s| (s / width).sqrt())
                    .collect()
            }
            RunningRms::Exponential => {
                // 1 - α without the cancellation of 1 - e^{-x} for a long τ
                let x = 1.0 / (tau * self.fs);
                let (alpha, gain) = ((-x).exp(), -(-x).exp_m1());
                let mut r = 0.0;
                squares
                    .map(|s| {
                        r = alpha * r + gain * s;
                        r.sqrt()
                    })
                    .collect()
            }
        }
    }

    /// Maximum transient vibration value: the largest running r.m.s. value
    /// (ISO 2631-1:1997, eq. 4), m/s².
    pub fn mtvv(&self, kind: RunningRms) -> f64 {
        scale::ldexp(self.scaled_mtvv(kind), self.exponent)
    }

    /// The MTVV of the scaled record.
    fn scaled_mtvv(&self, kind: RunningRms) -> f64 {
        self.scaled_running(kind).into_iter().fold(0.0, f64::max)
    }

    /// `MTVV / a_w` (ISO 2631-1:1997, eq. 8), `None` for a zero record.
    pub fn mtvv_ratio(&self, kind: RunningRms) -> Option<f64> {
        let rms = self.scaled_rms();
        (rms > 0.0).then(|| self.scaled_mtvv(kind) / rms)
    }

    /// `VDV / (a_w T^¼)` (ISO 2631-1:1997, eq. 9), `None` for a zero record.
    pub fn vdv_ratio(&self) -> Option<f64> {
        // VDV / (a_w T^¼) = (Σ a⁴ / N)^¼ / (Σ a² / N)^½: free of fs and the scale
        let n = self.signal.len() as f64;
        let rms = self.scaled_rms();
        (rms > 0.0).then(|| (self.sum4 / n).powf(0.25) / rms)
    }

    /// Which additional evaluation methods ISO 2631-1 calls for on this
    /// record (all `false` for a zero record).
    pub fn additional_methods(&self) -> AdditionalMethods {
        AdditionalMethods {
            crest_factor: self.crest_factor().is_some_and(|c| c > CREST_FACTOR_LIMIT),
            mtvv: self
                .mtvv_ratio(RunningRms::Linear)
                .is_some_and(|r| r > MTVV_RATIO_LIMIT),
            vdv: self.vdv_ratio().is_some_and(|r| r > VDV_RATIO_LIMIT),
        }
    }
}

/// `∫` over the last `m + fraction` samples of the piecewise-constant
/// `squares` (in units of one sample), at the end of every sample: the `m`
/// latest in full (fewer at the start) and `fraction` of the one before.
/// The running sum of the `m` latest is recomputed from the samples once
/// every `m` steps, so that the rounding of the additions and subtractions
/// does not accumulate over a long record (`O(N)` in all).
fn linear_running(squares: &[f64], m: usize, fraction: f64) -> Vec<f64> {
    let mut full = 0.0_f64;
    squares
        .iter()
        .enumerate()
        .map(|(k, s)| {
            if m == 0 {
                return fraction * s;
            }
            full += s;
            if k >= m {
                full -= squares[k - m];
                if (k + 1) % m == 0 {
                    full = squares[k + 1 - m..=k].iter().sum();
                }
            }
            // the running difference can leave a rounding residue below zero
            let partial = if k >= m {
                fraction * squares[k - m]
            } else {
                0.0
            };
            (full + partial).max(0.0)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_shock_calls_for_every_additional_method() {
        let mut x = vec![0.01; 60_000];
        x[30_000] = 50.0;
        let e = Exposure::new(&x, 1000.0).unwrap();
        let m = e.additional_methods();
        assert!(m.crest_factor && m.vdv, "{m:?}");
    }

    #[test]
    fn bad_records_are_refused() {
        assert!(matches!(
            Exposure::new(&[], 100.0),
            Err(Error::InvalidArgument { name: "signal", .. })
        ));
        assert!(matches!(
            Exposure::new(&[0.0, f64::NAN], 100.0),
            Err(Error::NonFinite {
                what: "signal",
                row: 1,
                col: 0
            })
        ));
        assert!(Exposure::new(&[1.0], 0.0).is_err());
        assert!(matches!(
            Exposure::new(&[1e300; 2], 1e-300),
            Err(Error::Unsupported { reason }) if reason.contains("VDV of the record overflows")
        ));
        let e = Exposure::new(&[0.0; 10], 10.0).unwrap();
        assert!(e.crest_factor().is_none() && e.vdv_ratio().is_none());
        assert!(e.clone().with_integration_time(0.01).is_err());
        assert!(e.with_integration_time(f64::INFINITY).is_err());
    }
}
