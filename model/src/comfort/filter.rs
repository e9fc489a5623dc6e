//! A weighting applied to a sampled signal (design and measured error on [`Weighting::filter`]).

mod recursion;

use nalgebra::{DMatrix, Matrix2, Matrix4, Vector4};

use super::Weighting;
use crate::simulate::{InputHold, Sampled};
use crate::{Error, Result, StateSpace, scale};
use recursion::TwoStep;

/// Records whose largest magnitude lies outside `2^±SAFE_EXPONENT` are
/// filtered scaled by a power of two: inside, no intermediate of the
/// correction or the recursion can overflow or lose bits to underflow.
const SAFE_EXPONENT: i32 = 500;

/// How many times the upper band-limiting frequency `f2` the sampling rate
/// must be at least (see [`Weighting::min_sampling_rate`]).
const MIN_RATE_OVER_F2: f64 = 4.0;

impl Weighting {
    /// The lowest sampling rate [`Weighting::filter`] accepts: `4 f2`, four
    /// times the upper band-limiting frequency (400 Hz for every weighting
    /// but `Wf`, 2.52 Hz for `Wf`).
    ///
    /// Why: the weighting must be represented up to its band limit `f2`
    /// (ISO 2631-1 evaluates up to 80 Hz, ISO 8041 tests the response up to
    /// the band limit and beyond), and at `f2 = fs/4` the sampled filter's
    /// error is already 1.6 % (about 0.14 dB, `Wk`); at `f2 = fs/2` the band
    /// edge would sit on the Nyquist frequency, where no sampled filter can
    /// represent the analog one. At 1 kHz the error is below 2e-4 up to
    /// 100 Hz for every weighting (see [`Weighting::filter`]).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    ///
    /// assert_eq!(Weighting::Wk.min_sampling_rate(), 400.0);
    /// assert!((Weighting::Wf.min_sampling_rate() - 2.52).abs() < 1e-12);
    /// ```
    pub fn min_sampling_rate(self) -> f64 {
        MIN_RATE_OVER_F2 * self.f2()
    }

    /// The weighted signal: `signal` (acceleration samples at `fs` Hz)
    /// through this weighting, one output sample per input sample.
    ///
    /// The samples `x[k]` at `fs` are read as the band-limited signal they
    /// represent. The analog weighting is sampled exactly for a signal linear
    /// between samples (first-order hold: the block exponential of
    /// [`simulate`](crate::simulate), `x[k+1] = Φ x[k] + Γa v[k] + Γb v[k+1]`),
    /// which is exact for a piecewise-linear signal but, for a sampled sine,
    /// multiplies the response by the spectrum of the linear interpolation,
    /// `sinc²(ωT/2) ≈ 1 - (ωT)²/12`. The input is therefore first passed through
    /// the zero-phase five-tap filter
    ///
    /// ```text
    /// v[k] = 37/30 x[k] - 23/180 (x[k-1] + x[k+1]) + 1/90 (x[k-2] + x[k+2])
    /// ```
    ///
    /// whose response `37/30 - 23/90 cos ωT + 1/45 cos 2ωT` is `1/sinc²(ωT/2)`
    /// to fourth order in `ωT`. Measured against [`Weighting::response`]
    /// with steady-state sines through this function, 0.2 Hz (Wf: 0.02 Hz)
    /// to `fs/10`, the relative error of the complex response is 1.8e-5
    /// (`Wk`, `Wd` at 1 kHz), 2.9e-5 (`Wk` at 400 Hz), 7.6e-5 (`Wb` at
    /// 2 kHz), 1.6e-4 (`Wj` at 1 kHz), 6.1e-5 (`Wf` at 10 Hz); up to `fs/4`
    /// it stays below 2.2 %. What remains is the images of the linear
    /// interpolation, which the weighting's low pass attenuates.
    ///
    /// The recursion runs on the block-diagonal form of the realization (one
    /// 2x2 block per second-order factor, the blocks side by side as array
    /// lanes) and steps two samples at a time by `Φ²`, reading the sample in
    /// between off the state; the correction, the check of the record and
    /// its peak are computed in the same single pass over the record.
    ///
    /// Before the record the signal is zero (the filter starts at rest); past
    /// its end it is continued linearly from its last two samples.
    ///
    /// A record whose largest magnitude is above `2^500` or below `2^-500` is
    /// filtered scaled by a power of two (exact, the filter is linear) and
    /// the output scaled back, so that samples up to `f64::MAX` give their
    /// true weighted values, down to the subnormals.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] with `name: "signal"` for an empty signal,
    /// [`Error::NonFinite`] with `what: "signal"` at the first NaN or
    /// infinity, [`Error::SamplingRateTooLow`] when `fs` is below
    /// [`Weighting::min_sampling_rate`] (or not finite and positive),
    /// [`Error::Unsupported`] when the weighted signal itself is beyond
    /// `f64::MAX` (a record near `f64::MAX` at a frequency where the
    /// weighting's gain exceeds 1).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::comfort::Weighting;
    ///
    /// // a 4 Hz sine at 1 kHz: in steady state the amplitude is |Wk(4 Hz)|
    /// let fs = 1000.0;
    /// let x: Vec<f64> = (0..20_000)
    ///     .map(|k| (2.0 * std::f64::consts::PI * 4.0 * k as f64 / fs).sin())
    ///     .collect();
    /// let y = Weighting::Wk.filter(&x, fs)?;
    /// let peak = y[10_000..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    /// assert!((peak - Weighting::Wk.response(4.0).norm()).abs() < 1e-4);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn filter(self, signal: &[f64], fs: f64) -> Result<Vec<f64>> {
        if signal.is_empty() {
            checked_signal(signal)?;
        }
        let minimum = self.min_sampling_rate();
        if !(fs.is_finite() && fs >= minimum) {
            // a bad record is reported before a bad rate
            checked_signal(signal)?;
            return Err(Error::SamplingRateTooLow {
                fs,
                minimum,
                reason: "the sampling rate must be at least four times the upper band limit f2 of the weighting",
            });
        }
        let modal = block_diagonal(&self.state_space())?;
        let sampled = Sampled::new(&modal, 1.0 / fs, InputHold::Linear)?;
        let recursion = TwoStep::new(&sampled, &modal.c).ok_or_else(|| Error::Unsupported {
            reason: format!(
                "a weighting of {} states; the filter takes at most {}",
                modal.n_states(),
                2 * recursion::LANES
            ),
        })?;
        // The record is checked while it is filtered: most records need no
        // scaling, and one that is not finite or needs it is run again.
        let (out, scan) = recursion.run(signal);
        if !scan.finite {
            checked_signal(signal)?;
        }
        // The filter is linear: a record beyond 2^±SAFE_EXPONENT is run
        // scaled by a power of two (exact) and the output scaled back.
        let peak = scan.peak;
        let e = scale::exponent(peak);
        let shift = if e > SAFE_EXPONENT {
            e - SAFE_EXPONENT
        } else if e < -SAFE_EXPONENT {
            e
        } else {
            0
        };
        if shift == 0 {
            // |x| < 2^501: neither the state nor the output can overflow
            return Ok(out);
        }
        drop(out);
        let scaled: Vec<f64> = signal.iter().map(|v| scale::ldexp(*v, -shift)).collect();
        let (mut out, _) = recursion.run(&scaled);
        out.iter_mut().for_each(|y| *y = scale::ldexp(*y, shift));
        match out.iter().position(|y| !y.is_finite()) {
            Some(k) => Err(Error::Unsupported {
                reason: format!(
                    "the weighted signal overflows f64 at sample {k} (input peak {peak:e}); scale the record"
                ),
            }),
            None => Ok(out),
        }
    }
}

/// Fails unless `signal` is non-empty and finite.
pub(super) fn checked_signal(signal: &[f64]) -> Result<()> {
    if signal.is_empty() {
        return Err(Error::InvalidArgument {
            name: "signal",
            reason: "the signal has no sample".to_owned(),
        });
    }
    match signal.iter().position(|v| !v.is_finite()) {
        Some(row) => Err(Error::NonFinite {
            what: "signal",
            row,
            col: 0,
        }),
        None => Ok(()),
    }
}

/// The cascade realization (block lower triangular, 2x2 blocks with
/// distinct poles) brought to block-diagonal form `T^-1 A T = diag(A_ii)`
/// by a unit block lower triangular `T`, whose blocks solve the Sylvester
/// equations `A_ii T_ij - T_ij A_jj = -Σ_{k=j}^{i-1} A_ik T_kj`; the sampled
/// filter then costs four 2x2 products per sample instead of one 8x8.
fn block_diagonal(sys: &StateSpace) -> Result<StateSpace> {
    let n = sys.n_states();
    let blocks = n / 2;
    let block = |m: &DMatrix<f64>, i: usize, j: usize| m.view((2 * i, 2 * j), (2, 2)).into_owned();
    let mut t = DMatrix::<f64>::identity(n, n);
    for j in 0..blocks {
        for i in j + 1..blocks {
            let mut rhs = Matrix2::zeros();
            for k in j..i {
                rhs -= block(&sys.a, i, k) * block(&t, k, j);
            }
            let (aii, ajj) = (block(&sys.a, i, i), block(&sys.a, j, j));
            // vec(A X - X B) = (I ⊗ A - Bᵀ ⊗ I) vec(X), column-major vec
            let mut kron = Matrix4::zeros();
            for c in 0..2 {
                for r in 0..2 {
                    for cc in 0..2 {
                        for rr in 0..2 {
                            let mut v = 0.0;
                            if c == cc {
                                v += aii[(r, rr)];
                            }
                            if r == rr {
                                v -= ajj[(cc, c)];
                            }
                            kron[(2 * c + r, 2 * cc + rr)] = v;
                        }
                    }
                }
            }
            let x = kron
                .lu()
                .solve(&Vector4::new(
                    rhs[(0, 0)],
                    rhs[(1, 0)],
                    rhs[(0, 1)],
                    rhs[(1, 1)],
                ))
                .ok_or(Error::Singular {
                    what: "weighting sections with a common pole",
                })?;
            t.view_mut((2 * i, 2 * j), (2, 2))
                .copy_from(&Matrix2::new(x[0], x[2], x[1], x[3]));
        }
    }
    let t_inv = t
        .clone()
        .try_inverse()
        .ok_or(Error::Singular { what: "T" })?;
    let mut a = &t_inv * &sys.a * &t;
    // exactly block diagonal: what is left off the blocks is rounding
    for i in 0..n {
        for j in 0..n {
            if i / 2 != j / 2 {
                a[(i, j)] = 0.0;
            }
        }
    }
    StateSpace::new(a, &t_inv * &sys.b, &sys.c * &t, sys.d.clone())
}

#[cfg(test)]
mod tests;
