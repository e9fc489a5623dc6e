//! Damped modes: eigenvalues of a state matrix with natural frequency and
//! damping ratio, reported like MATLAB's `damp`.

use nalgebra::{Complex, DMatrix};

use super::damped_shapes::{DampedModes, with_shapes};
use crate::linalg::{self, Order};
use crate::units::hz_of_omega;
use crate::{Result, StateSpace, check};

/// One mode of a linear system: an eigenvalue and the continuous-time
/// quantities derived from it.
///
/// With the continuous-time eigenvalue `s` (for a discrete system
/// `s = ln(z) / ts`): natural frequency `wn = |s|`, damping ratio
/// `zeta = -cos(arg s)` (that is `-Re(s) / |s|`, and `-1` at `s = 0`, as
/// MATLAB reports it), time constant `-1 / Re(s)` for a decaying mode.
///
/// # Examples
///
/// ```
/// use lumped_model::modal;
/// use nalgebra::DMatrix;
///
/// // x'' + 2 zeta wn x' + wn^2 x = 0 with wn = 10, zeta = 0.1
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -100.0, -2.0]);
/// let modes = modal::damped(&a)?;
/// assert_eq!(modes.len(), 1); // the conjugate pair is reported once
/// assert!((modes[0].natural_frequency() - 10.0).abs() < 1e-12);
/// assert!((modes[0].damping_ratio() - 0.1).abs() < 1e-12);
/// assert!(modes[0].is_oscillatory());
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedMode {
    eigenvalue: Complex<f64>,
    s: Complex<f64>,
}

impl DampedMode {
    /// The eigenvalue of the state matrix as computed (`s` for a continuous
    /// system, `z` for a discrete one), with non-negative imaginary part.
    pub fn eigenvalue(&self) -> Complex<f64> {
        self.eigenvalue
    }

    /// The continuous-time eigenvalue `s` (equal to [`eigenvalue`](Self::eigenvalue)
    /// for a continuous system, `ln(z) / ts` for a discrete one).
    pub fn continuous_eigenvalue(&self) -> Complex<f64> {
        self.s
    }

    /// Natural frequency `wn = |s|` in rad/s.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let modes = modal::damped(&DMatrix::from_element(1, 1, -3.0))?;
    /// assert!((modes[0].natural_frequency() - 3.0).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn natural_frequency(&self) -> f64 {
        self.s.norm()
    }

    /// Natural frequency `wn / (2 pi)` in Hz.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let modes = modal::damped(&DMatrix::from_element(1, 1, -2.0 * std::f64::consts::PI))?;
    /// assert!((modes[0].natural_frequency_hz() - 1.0).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn natural_frequency_hz(&self) -> f64 {
        hz_of_omega(self.natural_frequency())
    }

    /// Damping ratio `zeta = -cos(arg s)`: 1 for a stable real pole, -1 for an
    /// unstable one and for `s = 0`, between them for a conjugate pair.
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let modes = modal::damped(&DMatrix::from_element(1, 1, -3.0))?;
    /// assert!((modes[0].damping_ratio() - 1.0).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn damping_ratio(&self) -> f64 {
        -self.s.arg().cos()
    }

    /// Time constant `-1 / Re(s)` in seconds of a decaying mode, `None` when
    /// the mode does not decay (or decays so slowly, `Re(s)` subnormal, that
    /// the time constant overflows `f64`).
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let modes = modal::damped(&DMatrix::from_element(1, 1, -4.0))?;
    /// assert_eq!(modes[0].time_constant(), Some(0.25));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn time_constant(&self) -> Option<f64> {
        (self.s.re < 0.0)
            .then(|| -1.0 / self.s.re)
            .filter(|t| t.is_finite())
    }

    /// Whether this entry stands for a conjugate pair (non-zero imaginary part of `s`).
    ///
    /// ```
    /// # use lumped_model::modal; use nalgebra::DMatrix;
    /// let modes = modal::damped(&DMatrix::from_element(1, 1, -4.0))?;
    /// assert!(!modes[0].is_oscillatory());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn is_oscillatory(&self) -> bool {
        self.s.im > 0.0
    }
}

/// One line for the mode (a conjugate pair is one mode): its eigenvalue,
/// natural frequency in Hz and rad/s, damping ratio and time constant
/// (`∞` when the mode does not decay); for a discrete system the eigenvalue
/// `z` is followed by its continuous equivalent `s`.
///
/// # Examples
///
/// ```
/// use lumped_model::modal;
/// use nalgebra::DMatrix;
///
/// // wn = 10 rad/s, zeta = 0.1
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -100.0, -2.0]);
/// let line = modal::damped(&a)?[0].to_string();
/// assert!(line.starts_with("s = -1.000 ± 9.950i"));
/// assert!(line.contains("fn = 1.592 Hz (10.00 rad/s)"));
/// assert!(line.contains("zeta = 0.1000") && line.contains("tau = 1.000 s"));
/// # Ok::<(), lumped_model::Error>(())
/// ```
impl std::fmt::Display for DampedMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::display::sig4;
        fn complex(z: Complex<f64>) -> String {
            if z.im == 0.0 {
                sig4(z.re)
            } else {
                format!("{} ± {}i", sig4(z.re), sig4(z.im.abs()))
            }
        }
        if self.eigenvalue == self.s {
            write!(f, "s = {}", complex(self.s))?;
        } else {
            write!(
                f,
                "z = {} (s = {})",
                complex(self.eigenvalue),
                complex(self.s)
            )?;
        }
        let tau = self.time_constant().unwrap_or(f64::INFINITY);
        write!(
            f,
            ", fn = {} Hz ({} rad/s), zeta = {}, tau = {} s",
            sig4(self.natural_frequency_hz()),
            sig4(self.natural_frequency()),
            sig4(self.damping_ratio()),
            sig4(tau),
        )
    }
}

/// Eigenvalues of `a` from its real Schur form (scaled and balanced first,
/// see the crate's shared eigenvalue routine).
fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>> {
    linalg::eigenvalues(a, Order::AscendingReal)
}

/// Sorted by natural frequency, then by imaginary part, conjugates dropped.
///
/// Each natural frequency (a `hypot`) is computed once, not at every comparison.
fn collect(modes: impl Iterator<Item = DampedMode>) -> Vec<DampedMode> {
    let mut keyed: Vec<(f64, DampedMode)> = modes
        .filter(|m| m.eigenvalue.im >= 0.0)
        .map(|m| (m.natural_frequency(), m))
        .collect();
    keyed.sort_by(|(wa, a), (wb, b)| {
        wa.total_cmp(wb)
            .then(a.s.im.total_cmp(&b.s.im))
            .then(a.s.re.total_cmp(&b.s.re))
    });
    keyed.into_iter().map(|(_, m)| m).collect()
}

/// Modes of the continuous state matrix `a`, like MATLAB's `damp`.
///
/// Every real eigenvalue (including overdamped and unstable poles) is one
/// entry; a conjugate pair is one entry with positive imaginary part. Sorted
/// by ascending natural frequency.
///
/// # Errors
///
/// [`Error::Shape`](crate::Error::Shape) unless `a` is square, [`Error::NonFinite`](crate::Error::NonFinite),
/// [`Error::NoConvergence`](crate::Error::NoConvergence) if the Schur iteration stalls.
///
/// # Examples
///
/// ```
/// use lumped_model::modal;
/// use nalgebra::DMatrix;
///
/// // overdamped: poles -1 and -4
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -5.0]);
/// let modes = modal::damped(&a)?;
/// assert_eq!(modes.len(), 2);
/// assert!((modes[0].natural_frequency() - 1.0).abs() < 1e-12);
/// assert!((modes[1].natural_frequency() - 4.0).abs() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn damped(a: &DMatrix<f64>) -> Result<Vec<DampedMode>> {
    let poles = eigenvalues(a)?;
    Ok(collect(
        poles.into_iter().map(|s| DampedMode { eigenvalue: s, s }),
    ))
}

/// Modes of the discrete state matrix `a` sampled at `ts`, through
/// `s = ln(z) / ts` (principal logarithm, as MATLAB does).
///
/// A pole on the negative real axis `z = -r` maps to `s = (ln r + i pi) / ts`:
/// an oscillation at the Nyquist frequency `pi / ts`, reported once (with
/// positive imaginary part) for each such eigenvalue. A pole at `z = 0`
/// gives `s = -inf`: natural frequency infinite, damping ratio 1, time
/// constant 0 (a deadbeat mode).
///
/// # Errors
///
/// As [`damped`], and [`Error::InvalidArgument`](crate::Error::InvalidArgument) unless `ts` is positive and finite.
///
/// # Examples
///
/// ```
/// use lumped_model::modal;
/// use nalgebra::DMatrix;
///
/// // z = exp(s ts) for s = -1 +- 2i, ts = 0.1
/// let (ts, s_re, s_im) = (0.1_f64, -1.0_f64, 2.0_f64);
/// let (r, t) = ((s_re * ts).exp(), s_im * ts);
/// let a = DMatrix::from_row_slice(2, 2, &[r * t.cos(), -r * t.sin(), r * t.sin(), r * t.cos()]);
/// let modes = modal::damped_discrete(&a, ts)?;
/// assert_eq!(modes.len(), 1);
/// assert!((modes[0].natural_frequency() - 5.0_f64.sqrt()).abs() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn damped_discrete(a: &DMatrix<f64>, ts: f64) -> Result<Vec<DampedMode>> {
    check::sampling_time(ts)?;
    let poles = eigenvalues(a)?;
    let modes = poles.into_iter().filter_map(|z| {
        if z.im < 0.0 {
            return None;
        }
        let s = if z.norm() > 0.0 {
            let mut s = z.ln() / ts;
            // ln gives arg in (-pi, pi]; a real negative z yields +pi, kept positive
            s.im = s.im.abs();
            s
        } else {
            Complex::new(f64::NEG_INFINITY, 0.0)
        };
        Some(DampedMode { eigenvalue: z, s })
    });
    Ok(collect(modes))
}

/// Modes of a state-space system with their shapes: [`damped`] for a
/// continuous one, [`damped_discrete`] with its sampling time for a
/// discrete one, and each mode's eigenvector over the named states
/// ([`DampedModes`]).
///
/// # Errors
///
/// As [`damped`] and [`damped_discrete`], and
/// [`Error::NoConvergence`](crate::Error::NoConvergence) if no shift near
/// an eigenvalue gives a finite eigenvector.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, modal};
/// use nalgebra::DMatrix;
///
/// let sys = StateSpace::new_discrete(
///     DMatrix::from_element(1, 1, -0.5),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
///     0.01,
/// )?;
/// let modes = modal::damped_of(&sys)?;
/// // z = -0.5 oscillates at the Nyquist frequency pi / ts
/// assert!((modes[0].continuous_eigenvalue().im - std::f64::consts::PI / 0.01).abs() < 1e-9);
/// assert_eq!(modes.dominant_name(0), Some("x0"));
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn damped_of(sys: &StateSpace) -> Result<DampedModes> {
    sys.checked()?;
    let modes = match sys.ts {
        Some(ts) => damped_discrete(&sys.a, ts)?,
        None => damped(&sys.a)?,
    };
    with_shapes(&sys.a, modes, sys.state_names().to_vec())
}
