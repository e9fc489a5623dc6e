//! The road roughness classes of ISO 8608.

use crate::{Error, Result, StateSpace, check, scale};
use nalgebra::DMatrix;

/// A road roughness class of ISO 8608:2016 (Table 1 / Annex C): the
/// displacement PSD `Gd(n) = Gd(n0) (n / n0)^-2` with `n0 = 0.1` cycle/m and
/// the geometric mean `Gd(n0)` of the class, `16e-6 m³` for A and four times
/// the one before for each next class (A 16, B 64, C 256, D 1024, E 4096,
/// F 16 384, G 65 536, H 262 144, all `× 1e-6 m³`). A class spans half to
/// twice its mean (A from 0).
///
/// # Examples
///
/// ```
/// use lumped_model::road::Iso8608;
///
/// assert_eq!(Iso8608::C.gd_n0(), 256e-6);
/// assert_eq!(Iso8608::C.bounds(), (128e-6, 512e-6));
/// // one octave up, a quarter of the PSD
/// assert!((Iso8608::C.psd(0.2)? - 64e-6).abs() < 1e-18);
/// // at 20 m/s, 2 Hz is n = 0.1 cycle/m: G(f) = Gd(n0) / V
/// assert!((Iso8608::C.temporal_psd(20.0, 2.0)? - 256e-6 / 20.0).abs() < 1e-18);
/// assert_eq!(Iso8608::classify(300e-6)?, Iso8608::C);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Iso8608 {
    /// Very good (`Gd(n0)` = 16e-6 m³).
    A,
    /// Good (64e-6 m³).
    B,
    /// Average (256e-6 m³).
    C,
    /// Poor (1024e-6 m³).
    D,
    /// Very poor (4096e-6 m³).
    E,
    /// 16 384e-6 m³.
    F,
    /// 65 536e-6 m³.
    G,
    /// 262 144e-6 m³.
    H,
}

impl Iso8608 {
    /// The reference spatial frequency `n0 = 0.1` cycle/m.
    pub const N0: f64 = 0.1;
    /// Every class, from the smoothest.
    pub const ALL: [Iso8608; 8] = [
        Iso8608::A,
        Iso8608::B,
        Iso8608::C,
        Iso8608::D,
        Iso8608::E,
        Iso8608::F,
        Iso8608::G,
        Iso8608::H,
    ];

    /// The geometric mean `Gd(n0)` of the class (m³).
    pub fn gd_n0(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }

    /// The class bounds `(lower, upper)` of `Gd(n0)` (m³): half and twice the
    /// mean, 0 for the lower bound of A.
    pub fn bounds(self) -> (f64, f64) {
        let g = self.gd_n0();
        (if self == Iso8608::A { 0.0 } else { g / 2.0 }, 2.0 * g)
    }

    /// The class whose bounds hold `gd_n0` (a lower bound belongs to the
    /// class above it); H for anything above H's lower bound.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) unless `gd_n0` is positive and finite.
    pub fn classify(gd_n0: f64) -> Result<Iso8608> {
        check::positive("gd_n0", gd_n0)?;
        Ok(Self::ALL
            .into_iter()
            .rev()
            .find(|c| gd_n0 >= c.bounds().0)
            .unwrap_or(Iso8608::A))
    }

    /// The displacement PSD `Gd(n)` (m³) at the spatial frequency `n` (cycle/m).
    ///
    /// Formed as `Gd(n0) n0² / n²` on the mantissa and exponent of `n`, so
    /// that every `n` whose PSD is a finite double gets it.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) unless `n` is positive and finite;
    /// [`Error::Unsupported`](crate::Error::Unsupported) when `Gd(n)` overflows `f64` (`n` below
    /// about `1e-156` cycle/m) or rounds to zero (`n` above about `1e158`).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, road::Iso8608};
    ///
    /// assert!((Iso8608::H.psd(1e-150)? / (262_144e-6 * 0.01 / 1e-300) - 1.0).abs() < 1e-15);
    /// assert!(matches!(Iso8608::H.psd(1e-160), Err(Error::Unsupported { .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn psd(self, n: f64) -> Result<f64> {
        check::positive("n", n)?;
        representable(self.level(1.0, n), || format!("Gd(n) at n = {n:e} cycle/m"))
    }

    /// `Gd(n0) n0² num / den²` as `(m, e)`, the value `m 2^e`, for positive
    /// finite `num` and `den`: no intermediate over- or underflows.
    pub(crate) fn level(self, num: f64, den: f64) -> (f64, i32) {
        let (mn, en) = scale::frexp(num);
        let (md, ed) = scale::frexp(den);
        (
            self.gd_n0() * Self::N0 * Self::N0 * mn / (md * md),
            en - 2 * ed,
        )
    }

    /// The temporal PSD `G(f) = Gd(f / V) / V` (m²/Hz) of the road height
    /// under a wheel at `speed` (m/s), at `f_hz`.
    ///
    /// Formed as `Gd(n0) n0² V / f²` on mantissas and exponents, so that
    /// `f / V` may over- or underflow where `G(f)` does not (at 1e300 m/s
    /// and 1 Hz, `G = 2.56e294` for class C).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) unless `speed` and `f_hz` are positive and finite;
    /// [`Error::Unsupported`](crate::Error::Unsupported) when `G(f)` overflows `f64` or rounds to zero.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, road::Iso8608};
    ///
    /// assert!((Iso8608::C.temporal_psd(1e300, 1.0)? / 2.56e294 - 1.0).abs() < 1e-15);
    /// assert!(matches!(Iso8608::C.temporal_psd(10.0, 1e-300), Err(Error::Unsupported { .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn temporal_psd(self, speed: f64, f_hz: f64) -> Result<f64> {
        check::positive("speed", speed)?;
        check::positive("f_hz", f_hz)?;
        representable(self.level(speed, f_hz), || {
            format!("the road PSD G(f) at f = {f_hz:e} Hz and {speed:e} m/s")
        })
    }

    /// A shaping filter for stochastic simulation: the road height at speed
    /// `speed` as the output of `z' = -2π n_c V z + π n0 (2 Gd(n0) V)^½ ξ`,
    /// `ξ` white noise of unit intensity (`E ξ(t) ξ(t+τ) = δ(τ)`), whose
    /// one-sided temporal PSD is `G(f) = Gd(n0) n0² V / (f² + (n_c V)²)`:
    /// the class PSD above the cut-off `n_c` (cycle/m), levelled below it so
    /// that the variance `σ² = π Gd(n0) n0² / (2 n_c)` is finite. This is
    /// [`RoadInput::with_cutoff`](super::RoadInput::with_cutoff)'s spectrum.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) unless `speed` and `cutoff` are positive and finite.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::road::Iso8608;
    ///
    /// let f = Iso8608::C.shaping_filter(10.0, 0.01)?;
    /// assert_eq!(f.n_states(), 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn shaping_filter(self, speed: f64, cutoff: f64) -> Result<StateSpace> {
        check::positive("speed", speed)?;
        check::positive("cutoff", cutoff)?;
        let two_pi = 2.0 * std::f64::consts::PI;
        StateSpace::new(
            DMatrix::from_element(1, 1, -two_pi * cutoff * speed),
            DMatrix::from_element(
                1,
                1,
                std::f64::consts::PI * Self::N0 * (2.0 * self.gd_n0() * speed).sqrt(),
            ),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::zeros(1, 1),
        )
    }
}

/// `m 2^e`, or [`Error::Unsupported`] naming `what` when it overflows `f64`
/// or rounds to zero (every PSD here is positive).
pub(crate) fn representable(scaled: (f64, i32), what: impl Fn() -> String) -> Result<f64> {
    let value = scale::ldexp(scaled.0, scaled.1);
    let how = if !value.is_finite() {
        "overflows"
    } else if value == 0.0 {
        "underflows"
    } else {
        return Ok(value);
    };
    Err(Error::Unsupported {
        reason: format!("{} {how} f64", what()),
    })
}
