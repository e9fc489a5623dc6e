//! Road profiles synthesized as sums of sinusoids with random phases.

use std::f64::consts::PI;

use super::Iso8608;
use crate::{Error, Result, scale};

/// A road profile `z(x) = Σ_k A_k cos(2π n_k x + φ_k)` (m) on the grid
/// `n_k = k Δn` inside a band `[n_min, n_max]` (cycle/m), with
/// `A_k = (2 Gd(n_k) Δn)^½` and phases `φ_k` uniform on `[0, 2π)` drawn from
/// a seeded generator (SplitMix64), so a seed reproduces the profile.
///
/// Amplitude convention: each sinusoid carries the variance
/// `A_k²/2 = Gd(n_k) Δn` of its band of the one-sided PSD, so the profile's
/// variance is the rectangle-rule integral `Σ Gd(n_k) Δn` and its
/// periodogram over one period `1/Δn` is exactly `Gd(n_k)` at every `n_k`
/// (the spectral representation of Shinozuka and Jan, "Digital simulation
/// of random processes and its applications", J. Sound Vib. 25, 1972).
///
/// # Examples
///
/// ```
/// use lumped_model::road::{Iso8608, Profile};
///
/// let p = Profile::sinusoids(Iso8608::C, 0.01, 10.0, 1e-4, 7)?;
/// let q = Profile::sinusoids(Iso8608::C, 0.01, 10.0, 1e-4, 7)?;
/// assert_eq!(p.height(12.5), q.height(12.5)); // the seed reproduces it
/// // variance: the band integral of Gd, Gd(n0) n0² (1/n_min - 1/n_max)
/// let exact = 256e-6 * 0.01 * (1.0 / 0.01 - 1.0 / 10.0);
/// assert!((p.variance() / exact - 1.0).abs() < 0.01); // rectangle rule on 1/n²
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    frequencies: Vec<f64>,
    amplitudes: Vec<f64>,
    phases: Vec<f64>,
}

/// The fractional part of the exact product `n x`, in `[0, 1)`: the
/// phase of `cos(2π n x)` in turns. The rounding error of `n x` is
/// recovered exactly by a fused multiply-add; a product of magnitude
/// `2^105` or more (or beyond `f64`) is a whole number, since `n` and `x`
/// carry 53 bits each, so its fraction is 0.
fn turns(n: f64, x: f64) -> f64 {
    let t = n * x;
    if !x.is_finite() {
        return f64::NAN;
    }
    if !t.is_finite() || t.abs() >= 2f64.powi(105) {
        return 0.0;
    }
    let error = n.mul_add(x, -t);
    let f = (t - t.floor()) + error;
    f - f.floor()
}

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014): a small seeded generator for reproducible phases.
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// A uniform sample in `[0, 1)` with 53 random bits.
    pub(crate) fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A standard normal sample (Box–Muller).
    pub(crate) fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // in (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }
}

/// Most sinusoids a profile may hold (the cost of a height is one cosine each).
const MAX_SINUSOIDS: f64 = 1e7;

/// Largest grid index `n / dn`: below it `k dn` is exact in `k`.
const MAX_INDEX: f64 = 9_007_199_254_740_992.0;

impl Profile {
    /// A profile of `class` on the band `[n_min, n_max]` (cycle/m) with
    /// spacing `dn`, phases from `seed`.
    ///
    /// The amplitudes are formed as `A_k = n0 (2 Gd(n0) Δn)^½ / n_k`
    /// (`(2 Gd(n_k) Δn)^½` without forming `Gd(n_k)`, which overflows on a
    /// band near 1e-160 cycle/m), and the variance as a scaled sum of squares.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `0 < n_min < n_max` and `dn > 0` are
    /// finite, the band holds at least one grid frequency and at most 10⁷,
    /// and the grid indices `n / dn` are below `2^53` (exact);
    /// [`Error::Unsupported`] when the variance overflows `f64` or rounds to
    /// zero, or the sum of the amplitudes (the largest height) overflows.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::road::{Iso8608, Profile};
    ///
    /// // a band near 1e-200 cycle/m: Gd(n) ≈ 1e395 overflows, the variance
    /// // Σ Gd(n_k) dn = Gd(n0) n0² / dn Σ 1/k² (k = 10..=20) does not
    /// let p = Profile::sinusoids(Iso8608::C, 1e-200, 2e-200, 1e-201, 1)?;
    /// let exact = 256e-6 * 0.01 / 1e-201 * (10..=20).map(|k| 1.0 / f64::from(k * k)).sum::<f64>();
    /// assert!((p.variance() / exact - 1.0).abs() < 1e-14);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn sinusoids(class: Iso8608, n_min: f64, n_max: f64, dn: f64, seed: u64) -> Result<Self> {
        let ok = [n_min, n_max, dn].iter().all(|v| v.is_finite() && *v > 0.0) && n_min < n_max;
        let (first, last) = ((n_min / dn).ceil(), (n_max / dn).floor());
        if !(ok && last >= first && last <= MAX_INDEX) || last - first + 1.0 > MAX_SINUSOIDS {
            return Err(Error::InvalidArgument {
                name: "band",
                reason: format!(
                    "need 0 < n_min < n_max and dn > 0, finite, with 1 to 1e7 grid frequencies and n_max / dn below 2^53; got [{n_min}, {n_max}] step {dn}"
                ),
            });
        }
        let mut rng = SplitMix64::new(seed);
        let frequencies: Vec<f64> = (first as u64..=last as u64)
            .map(|k| k as f64 * dn)
            .collect();
        // A_k = (2 Gd(n0) n0² dn)^½ / n_k = n0 (2 Gd(n0))^½ dn^½ / n_k
        let numerator = Iso8608::N0 * (2.0 * class.gd_n0()).sqrt() * dn.sqrt();
        let amplitudes: Vec<f64> = frequencies.iter().map(|&n| numerator / n).collect();
        let phases = frequencies
            .iter()
            .map(|_| 2.0 * PI * rng.uniform())
            .collect();
        let profile = Self {
            frequencies,
            amplitudes,
            phases,
        };
        let (m, e) = profile.scaled_variance();
        let variance = scale::ldexp(m, e);
        let largest = profile.amplitudes.iter().sum::<f64>();
        let how = if !variance.is_finite() {
            Some("its variance overflows f64")
        } else if variance == 0.0 {
            Some("its variance underflows f64")
        } else if !largest.is_finite() {
            Some("its heights (up to the sum of the amplitudes) overflow f64")
        } else {
            None
        };
        match how {
            Some(how) => Err(Error::Unsupported {
                reason: format!(
                    "a profile of class {class:?} on [{n_min:e}, {n_max:e}] cycle/m step {dn:e}: {how}"
                ),
            }),
            None => Ok(profile),
        }
    }

    /// `Σ A_k² / 2` as `(m, e)`, the value `m 2^e`: the squares of the
    /// amplitudes scaled by the largest one's power of two.
    fn scaled_variance(&self) -> (f64, i32) {
        let largest = self.amplitudes.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        let e = scale::exponent(largest);
        let sum: f64 = self
            .amplitudes
            .iter()
            .map(|a| {
                let s = scale::ldexp(*a, -e);
                s * s / 2.0
            })
            .sum();
        (sum, 2 * e)
    }

    /// The height `z(x)` (m) at the distance `x` (m): finite for every
    /// finite `x` (the phase of each sinusoid is reduced to whole turns
    /// exactly, so a far distance or a high spatial frequency keeps its
    /// phase instead of overflowing), NaN for a NaN or infinite `x`.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::road::{Iso8608, Profile};
    ///
    /// let p = Profile::sinusoids(Iso8608::C, 0.01, 10.0, 0.01, 7)?;
    /// let bound: f64 = p.amplitudes().iter().sum();
    /// for x in [0.0, 12.5, 1e6, 1e300, -f64::MAX] {
    ///     assert!(p.height(x).abs() <= bound);
    /// }
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn height(&self, x: f64) -> f64 {
        self.frequencies
            .iter()
            .zip(&self.amplitudes)
            .zip(&self.phases)
            .map(|((n, a), p)| a * (2.0 * PI * turns(*n, x) + p).cos())
            .sum()
    }

    /// The variance `Σ A_k² / 2` of the profile (m²).
    pub fn variance(&self) -> f64 {
        let (m, e) = self.scaled_variance();
        scale::ldexp(m, e)
    }

    /// The grid frequencies `n_k` (cycle/m).
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// The amplitudes `A_k` (m).
    pub fn amplitudes(&self) -> &[f64] {
        &self.amplitudes
    }

    /// `count` samples at spacing `dx` (m) of the road whose spatial PSD is
    /// the shaping-filter spectrum `Gd(n0) n0² / (n² + n_c²)` (see
    /// [`Iso8608::shaping_filter`]): the exact sampling of that
    /// Ornstein–Uhlenbeck process in `x`, `z[k+1] = e^{-2π n_c dx} z[k] +
    /// σ (1 - e^{-4π n_c dx})^½ ξ[k]` with `σ² = π Gd(n0) n0² / (2 n_c)`,
    /// started in its stationary distribution, `ξ` standard normal from `seed`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] unless `cutoff` and `dx` are positive and
    /// finite and `count` is at most 10⁹. Every such input gives finite
    /// samples: `σ` and the step's gain are formed so that neither
    /// overflows nor underflows (`σ` is at most about `3e160`, at the
    /// smallest cut-off).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::road::{Iso8608, Profile};
    ///
    /// let z = Profile::shaped_samples(Iso8608::D, 0.05, 0.1, 200_000, 3)?;
    /// let var = z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64;
    /// let exact = std::f64::consts::PI * 1024e-6 * 0.01 / (2.0 * 0.05);
    /// assert!((var / exact - 1.0).abs() < 0.1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn shaped_samples(
        class: Iso8608,
        cutoff: f64,
        dx: f64,
        count: usize,
        seed: u64,
    ) -> Result<Vec<f64>> {
        if !([cutoff, dx].iter().all(|v| v.is_finite() && *v > 0.0) && count <= 1_000_000_000) {
            return Err(Error::InvalidArgument {
                name: "shaped profile",
                reason: format!(
                    "cutoff and dx must be positive and finite, count at most 1e9; got {cutoff}, {dx}, {count}"
                ),
            });
        }
        // σ = (π Gd(n0) / 2)^½ n0 / n_c^½, without forming Gd(n0) n0² / n_c
        // (which overflows for n_c near 1e-320)
        let sigma = (PI * class.gd_n0() / 2.0).sqrt() * Iso8608::N0 / cutoff.sqrt();
        let x = 2.0 * PI * cutoff * dx;
        let decay = (-x).exp();
        // σ (1 - e^{-2x})^½: from expm1 (1 - e^{-2x} cancels for a small x),
        // and for an x below the normal range from its limit σ (2x)^½, in
        // which n_c cancels: π n0 (2 Gd(n0) dx)^½
        let kick = if 2.0 * x >= f64::MIN_POSITIVE {
            sigma * (-(-2.0 * x).exp_m1()).sqrt()
        } else {
            PI * Iso8608::N0 * (2.0 * class.gd_n0()).sqrt() * dx.sqrt()
        };
        let mut rng = SplitMix64::new(seed);
        let mut z = sigma * rng.normal();
        let samples: Vec<f64> = (0..count)
            .map(|_| {
                let now = z;
                z = decay * z + kick * rng.normal();
                now
            })
            .collect();
        // |z| stays within a few σ <= 3e160: a guard, not an expected case
        match samples.iter().position(|v| !v.is_finite()) {
            Some(k) => Err(Error::Unsupported {
                reason: format!("the shaped profile overflows f64 at sample {k}"),
            }),
            None => Ok(samples),
        }
    }
}
