//! A weighting applied to a sampled signal (design and measured error on [`Weighting::filter`]).

use nalgebra::{DMatrix, Matrix2, Matrix4, Vector4};

use super::Weighting;
use crate::simulate::{InputHold, Sampled};
use crate::{Error, Result, StateSpace, scale};

/// The five taps `c[-2..=2]` of the interpolation correction.
const CORRECTION: [f64; 5] = [
    1.0 / 90.0,
    -23.0 / 180.0,
    37.0 / 30.0,
    -23.0 / 180.0,
    1.0 / 90.0,
];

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
    /// 2x2 block per second-order factor), so a sample costs about forty
    /// multiply-adds.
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
        let peak = checked_peak(signal)?;
        let minimum = self.min_sampling_rate();
        if !(fs.is_finite() && fs >= minimum) {
            return Err(Error::SamplingRateTooLow {
                fs,
                minimum,
                reason: "the sampling rate must be at least four times the upper band limit f2 of the weighting",
            });
        }
        let modal = block_diagonal(&self.state_space())?;
        let sampled = Sampled::new(&modal, 1.0 / fs, InputHold::Linear)?;
        // The filter is linear: a record beyond 2^±SAFE_EXPONENT is run
        // scaled by a power of two (exact) and the output scaled back.
        let e = scale::exponent(peak);
        let shift = if e > SAFE_EXPONENT {
            e - SAFE_EXPONENT
        } else if e < -SAFE_EXPONENT {
            e
        } else {
            0
        };
        let scaled: Vec<f64>;
        let input = if shift == 0 {
            signal
        } else {
            scaled = signal.iter().map(|v| scale::ldexp(*v, -shift)).collect();
            &scaled
        };
        let corrected = interpolation_corrected(input);
        let (mut out, not_finite) = match modal.n_states() {
            6 => run::<3>(&sampled, &modal.c, corrected, input.len()),
            _ => run::<4>(&sampled, &modal.c, corrected, input.len()),
        };
        if shift != 0 {
            out.iter_mut().for_each(|y| *y = scale::ldexp(*y, shift));
        }
        let first_bad = if not_finite || shift != 0 {
            out.iter().position(|y| !y.is_finite())
        } else {
            None
        };
        match first_bad {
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

/// The five-tap correction of the samples `w` (`w[2]` the centre).
fn tap(w: [f64; 5]) -> f64 {
    CORRECTION[0] * (w[0] + w[4]) + CORRECTION[1] * (w[1] + w[3]) + CORRECTION[2] * w[2]
}

/// The record with the five-tap correction applied, computed as it is
/// read (no copy of the record): two zeros before it (at rest) and its
/// linear continuation after it.
fn interpolation_corrected(x: &[f64]) -> impl Iterator<Item = f64> + '_ {
    let n = x.len();
    let last = x[n - 1];
    let slope = if n > 1 { last - x[n - 2] } else { 0.0 };
    let padded = move |i: usize| match i {
        0 | 1 => 0.0,
        i if i < n + 2 => x[i - 2],
        i => last + slope * (i - n - 1) as f64,
    };
    let edge = move |k: usize| tap(std::array::from_fn(|j| padded(k + j)));
    // the windows of the record itself need no padding: centres 2..n-2
    let (head, tail) = if n >= 5 {
        (0..2, n - 2..n)
    } else {
        (0..n, 0..0)
    };
    head.map(edge)
        .chain(x.windows(5).map(|w| tap([w[0], w[1], w[2], w[3], w[4]])))
        .chain(tail.map(edge))
}

/// Peak magnitude of a non-empty, finite `signal`, in one pass of four
/// independent lanes; fails as [`checked_signal`].
fn checked_peak(signal: &[f64]) -> Result<f64> {
    let mut peak = [0.0_f64; 4];
    // x * 0 is 0 for a finite x and NaN otherwise: the sum stays 0 exactly
    // for a finite record
    let mut finite = [0.0_f64; 4];
    let mut chunks = signal.chunks_exact(4);
    for chunk in &mut chunks {
        for lane in 0..4 {
            peak[lane] = peak[lane].max(chunk[lane].abs());
            finite[lane] += chunk[lane] * 0.0;
        }
    }
    for (lane, &v) in chunks.remainder().iter().enumerate() {
        peak[lane] = peak[lane].max(v.abs());
        finite[lane] += v * 0.0;
    }
    if signal.is_empty() || finite.iter().any(|&s| s != 0.0) {
        checked_signal(signal)?;
    }
    Ok(peak.into_iter().fold(0.0, f64::max))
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

/// The first-order-hold recursion `x[k+1] = Φ x[k] + Γa v[k] + Γb v[k+1]`,
/// `y[k] = C x[k]` (`D = 0` for every weighting), block by block on the
/// block-diagonal `Φ` (`B` 2x2 blocks), in the state `z[k] = x[k] - Γb v[k]`:
/// `z[k+1] = Φ z[k] + (Φ Γb + Γa) v[k]`, `y[k] = C z[k] + C Γb v[k]`, which
/// needs one input sample per step. Each block is turned by the scaled
/// rotation `T_b = [c; c⊥]' / |c|²` of its output row `c`, whose condition
/// number is 1, so that its output is its first state (no product for
/// `y`); the blocks are the lanes of arrays, one update for all of them.
/// `v` yields the corrected record (one value a sample, at least one);
/// returns the output and whether a sample is not finite.
fn run<const B: usize>(
    sampled: &Sampled,
    c: &DMatrix<f64>,
    mut v: impl Iterator<Item = f64>,
    n: usize,
) -> (Vec<f64>, bool) {
    let phi: [[f64; 4]; B] = std::array::from_fn(|b| {
        let r = 2 * b;
        [
            sampled.phi[(r, r)],
            sampled.phi[(r, r + 1)],
            sampled.phi[(r + 1, r)],
            sampled.phi[(r + 1, r + 1)],
        ]
    });
    let column = |m: &DMatrix<f64>| -> [[f64; 2]; B] {
        std::array::from_fn(|b| [m[(2 * b, 0)], m[(2 * b + 1, 0)]])
    };
    let g0 = column(&sampled.b0);
    let g1 = sampled.b1.as_ref().map_or([[0.0; 2]; B], column);
    let c: [[f64; 2]; B] = std::array::from_fn(|b| [c[(0, 2 * b)], c[(0, 2 * b + 1)]]);
    let input: [[f64; 2]; B] = std::array::from_fn(|b| {
        let p = &phi[b];
        [
            p[0] * g1[b][0] + p[1] * g1[b][1] + g0[b][0],
            p[2] * g1[b][0] + p[3] * g1[b][1] + g0[b][1],
        ]
    });
    let direct: f64 = (0..B)
        .map(|b| c[b][0] * g1[b][0] + c[b][1] * g1[b][1])
        .sum();
    // in the coordinates w = T^-1 z, T^-1 = [[c0, c1], [-c1, c0]]:
    // Φ' = T^-1 Φ T, input' = T^-1 input, C' = [1, 0]
    let rotate = |b: usize, u: [f64; 2]| {
        [
            c[b][0] * u[0] + c[b][1] * u[1],
            c[b][0] * u[1] - c[b][1] * u[0],
        ]
    };
    let mut p = [[0.0; B]; 4];
    let mut g = [[0.0; B]; 2];
    for b in 0..B {
        let s = c[b][0] * c[b][0] + c[b][1] * c[b][1];
        if s == 0.0 {
            continue; // a block the output does not see: it stays out
        }
        // columns of Φ T = Φ [c0, c1]' / s and Φ [-c1, c0]' / s
        let f = &phi[b];
        let t0 = [
            (f[0] * c[b][0] + f[1] * c[b][1]) / s,
            (f[2] * c[b][0] + f[3] * c[b][1]) / s,
        ];
        let t1 = [
            (f[1] * c[b][0] - f[0] * c[b][1]) / s,
            (f[3] * c[b][0] - f[2] * c[b][1]) / s,
        ];
        let (r0, r1) = (rotate(b, t0), rotate(b, t1));
        [p[0][b], p[2][b], p[1][b], p[3][b]] = [r0[0], r0[1], r1[0], r1[1]];
        [g[0][b], g[1][b]] = rotate(b, input[b]);
    }
    let Some(v0) = v.next() else {
        return (Vec::new(), false);
    };
    let start: [[f64; 2]; B] = std::array::from_fn(|b| rotate(b, [-g1[b][0] * v0, -g1[b][1] * v0]));
    let mut w0: [f64; B] = std::array::from_fn(|b| start[b][0]);
    let mut w1: [f64; B] = std::array::from_fn(|b| start[b][1]);
    let mut not_finite = false;
    let mut out = Vec::with_capacity(n);
    // the corrected record in stack chunks: the recursion itself is a plain
    // loop over a slice
    let mut chunk = [0.0; 256];
    let mut v = std::iter::once(v0).chain(v).take(n);
    loop {
        let mut len = 0;
        for (slot, value) in chunk.iter_mut().zip(&mut v) {
            *slot = value;
            len += 1;
        }
        if len == 0 {
            break;
        }
        for &vk in &chunk[..len] {
            let y = w0.iter().fold(direct * vk, |y, w| y + w);
            not_finite |= !y.is_finite();
            let next0: [f64; B] =
                std::array::from_fn(|b| p[0][b] * w0[b] + p[1][b] * w1[b] + g[0][b] * vk);
            w1 = std::array::from_fn(|b| p[2][b] * w0[b] + p[3][b] * w1[b] + g[1][b] * vk);
            w0 = next0;
            out.push(y);
        }
    }
    (out, not_finite)
}
