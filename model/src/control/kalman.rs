//! Stationary Kalman filters: the discrete [`dlqe`] and the continuous [`lqe`]
//! (python-control's and MATLAB's names), by duality with the regulator.
//!
//! Plant and noises (`w` process noise of covariance `Qn`, `v` measurement
//! noise of covariance `Rn`, uncorrelated):
//!
//! ```text
//! discrete:    x[k+1] = A x[k] + B u[k] + G w[k]      y[k] = C x[k] + D u[k] + v[k]
//! continuous:  x'     = A x    + B u    + G w         y    = C x    + D u    + v
//! ```
//!
//! The estimator covariance `P` is the stabilizing solution of the Riccati
//! equation of the *dual* regulator problem `(A', C', G Qn G', Rn)`:
//!
//! ```text
//! discrete:    P = A P A' - A P C' (C P C' + Rn)^-1 C P A' + G Qn G'
//! continuous:  A P + P A' - P C' Rn^-1 C P + G Qn G' = 0
//! ```
//!
//! solved by [`Dare`](super::Dare) / [`care`](super::care) on the
//! transposed data; the gain of the dual regulator is `L'`.

use nalgebra::{Cholesky, Complex, DMatrix};

use super::solution::RiccatiSolution;

use super::care::care;
use super::controllability::staircase;
use super::fmt_complex;
use super::riccati::Dare;
use crate::linalg::sym;
use crate::{Error, Result, check};

/// A stationary Kalman filter: the estimator gain, the error covariance and
/// the estimator poles, kept with the [`RiccatiSolution`] of the dual
/// regulator problem (its gain is `L'`, hence a type of its own) (see [`dlqe`] and [`lqe`]).
///
/// Discrete ([`dlqe`]): `P` is the *a priori* (one-step prediction) error
/// covariance `E[(x[k] - x^[k|k-1]) (x[k] - x^[k|k-1])']`, the gain
/// [`gain`](Self::gain) `L = A P C' (C P C' + Rn)^-1` is that of the
/// predictor
///
/// ```text
/// x^[k+1|k] = A x^[k|k-1] + B u[k] + L (y[k] - C x^[k|k-1] - D u[k])
/// ```
///
/// (python-control's `dlqe`), and [`filter_gain`](Self::filter_gain)
/// `M = P C' (C P C' + Rn)^-1` that of the current estimator
/// `x^[k|k] = x^[k|k-1] + M (y[k] - C x^[k|k-1] - D u[k])` (MATLAB's `dlqe`),
/// so that `L = A M`.
///
/// Continuous ([`lqe`]): `P` is the error covariance, `L = P C' Rn^-1` the
/// gain of `x^' = A x^ + B u + L (y - C x^ - D u)`; there is no separate
/// "current" estimate in continuous time, and
/// [`filter_gain`](Self::filter_gain) is `None`.
///
/// # Examples
///
/// ```
/// use lumped_model::control::dlqe;
/// use nalgebra::DMatrix;
///
/// // x[k+1] = x[k] + w, y = x + v, Qn = Rn = 1: P = golden ratio
/// let one = DMatrix::from_element(1, 1, 1.0);
/// let kf = dlqe(&one, &one, &one, &one, &one)?;
/// let p = (1.0 + 5f64.sqrt()) / 2.0;
/// assert!((kf.covariance()[(0, 0)] - p).abs() < 1e-14);
/// assert!((kf.gain()[(0, 0)] - p / (p + 1.0)).abs() < 1e-14);
/// assert!((kf.closed_loop_poles()[0].re - 1.0 / (p + 1.0)).abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KalmanSolution {
    gain: DMatrix<f64>,
    filter_gain: Option<DMatrix<f64>>,
    /// The solution of the dual regulator problem: `X = P`, gain `L'`.
    dual: RiccatiSolution,
}

impl KalmanSolution {
    /// The estimator gain `L` (`n x p`) of the predictor
    /// `x^[k+1] = A x^ + B u + L (y - C x^ - D u)`, or of
    /// `x^' = A x^ + B u + L (y - C x^ - D u)` in continuous time: `A P C'
    /// (C P C' + Rn)^-1` (discrete), `P C' Rn^-1` (continuous).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::dlqe; use nalgebra::DMatrix;
    /// // x[k+1] = 0.5 x + w, y = x + v: L = a p / (p + r)
    /// let m = |v: f64| DMatrix::from_element(1, 1, v);
    /// let kf = dlqe(&m(0.5), &m(1.0), &m(1.0), &m(1.0), &m(1.0))?;
    /// let p = kf.covariance()[(0, 0)];
    /// assert!((kf.gain()[(0, 0)] - 0.5 * p / (p + 1.0)).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }

    /// The gain `M = P C' (C P C' + Rn)^-1` (`n x p`) of the discrete current
    /// estimator `x^[k|k] = x^[k|k-1] + M (y[k] - C x^[k|k-1] - D u[k])`
    /// (MATLAB's `dlqe`); `L = A M`. `None` for the continuous [`lqe`], whose
    /// only gain is [`gain`](Self::gain).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::{dlqe, lqe}; use nalgebra::DMatrix;
    /// let m = |v: f64| DMatrix::from_element(1, 1, v);
    /// let kf = dlqe(&m(0.5), &m(1.0), &m(1.0), &m(1.0), &m(1.0))?;
    /// let p = kf.covariance()[(0, 0)];
    /// assert!((kf.filter_gain().unwrap()[(0, 0)] - p / (p + 1.0)).abs() < 1e-15);
    /// assert!(lqe(&m(-1.0), &m(1.0), &m(1.0), &m(1.0), &m(1.0))?.filter_gain().is_none());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn filter_gain(&self) -> Option<&DMatrix<f64>> {
        self.filter_gain.as_ref()
    }

    /// The error covariance `P` (symmetric positive semidefinite, `n x n`):
    /// the stabilizing solution of the dual Riccati equation (the a priori
    /// covariance in the discrete case).
    pub fn covariance(&self) -> &DMatrix<f64> {
        self.dual.x()
    }

    /// The estimator poles, the eigenvalues of `A - L C`: inside the unit
    /// circle (discrete, by decreasing modulus) or in the open left
    /// half-plane (continuous, by ascending real part).
    pub fn closed_loop_poles(&self) -> &[Complex<f64>] {
        self.dual.closed_loop_poles()
    }

    /// Relative residual of the dual Riccati equation (see
    /// [`RiccatiSolution::residual`]).
    pub fn residual(&self) -> f64 {
        self.dual.residual()
    }

    /// Doubling steps of the dual Riccati solver (see
    /// [`RiccatiSolution::iterations`]).
    pub fn iterations(&self) -> usize {
        self.dual.iterations()
    }

    /// Newton refinement steps of the dual Riccati solver (see
    /// [`RiccatiSolution::refinements`]).
    pub fn refinements(&self) -> usize {
        self.dual.refinements()
    }
}

/// The stationary discrete Kalman filter (python-control's `dlqe`): for
/// `x[k+1] = A x + B u + G w`, `y = C x + D u + v`, `E[w w'] = Qn`,
/// `E[v v'] = Rn`, the predictor gain `L = A P C' (C P C' + Rn)^-1` with `P`
/// the stabilizing solution of
///
/// ```text
/// P = A P A' - A P C' (C P C' + Rn)^-1 C P A' + G Qn G'
/// ```
///
/// (the DARE of `(A', C', G Qn G', Rn)`), the current-estimator gain
/// `M = P C' (C P C' + Rn)^-1` and the estimator poles `eig(A - L C)`. See
/// [`KalmanSolution`] for the estimator equations.
///
/// # Errors
///
/// * [`Error::Shape`] when `A` is not square, `G` has not `n` rows, `C` has
///   not `n` columns or no row, `Qn` is not `w x w` (`w` the columns of `G`)
///   or `Rn` not `p x p`, naming `"A"`, `"G"`, `"C"`, `"Qn"`, `"Rn"`;
/// * [`Error::NonFinite`] and [`Error::NotSymmetric`] naming the matrix;
/// * [`Error::NotPositiveDefinite`] (`"Rn"`) unless `Rn` is positive definite;
/// * [`Error::NoStabilizingSolution`] when `(A, C)` is not detectable (the
///   unobservable mode outside the open unit disc is named), or the noise
///   `G w` leaves a mode on the unit circle unexcited;
/// * [`Error::NoConvergence`] from the Riccati solver.
///
/// # Examples
///
/// ```
/// use lumped_model::{Error, control::dlqe};
/// use nalgebra::DMatrix;
///
/// // a sampled double integrator measured in position
/// let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
/// let g = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
/// let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
/// let (qn, rn) = (DMatrix::from_element(1, 1, 1.0), DMatrix::from_element(1, 1, 0.01));
/// let kf = dlqe(&a, &g, &c, &qn, &rn)?;
/// assert!(kf.closed_loop_poles().iter().all(|z| z.norm() < 1.0));
/// // L = A M
/// let m = kf.filter_gain().expect("discrete");
/// assert!((kf.gain() - &a * m).amax() < 1e-14);
///
/// // a velocity measurement cannot see the position
/// let c = DMatrix::from_row_slice(1, 2, &[0.0, 1.0]);
/// let err = dlqe(&a, &g, &c, &qn, &rn).unwrap_err();
/// assert!(matches!(err, Error::NoStabilizingSolution { ref reason } if reason.contains("not detectable")));
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn dlqe(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    c: &DMatrix<f64>,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
) -> Result<KalmanSolution> {
    let dual = Dual::checked(a, g, c, qn, rn)?;
    let sol = Dare::default()
        .solve(&dual.at, &dual.ct, &dual.q, rn)
        .map_err(|e| dual.explain(e, Time::Discrete))?;
    let p = sym(sol.x());
    let gain = sol.gain().transpose();
    // M = P C' (C P C' + Rn)^-1, from the symmetric positive definite C P C' + Rn
    let s = sym(&(c * &p * &dual.ct + rn));
    let filter_gain = Cholesky::new(s)
        .map(|ch| ch.solve(&(c * &p)).transpose())
        .ok_or(Error::Singular {
            what: "C P C' + Rn",
        })?;
    Ok(KalmanSolution {
        gain,
        filter_gain: Some(filter_gain),
        dual: RiccatiSolution { x: p, ..sol },
    })
}

/// The stationary continuous Kalman(-Bucy) filter (python-control's `lqe`):
/// for `x' = A x + B u + G w`, `y = C x + D u + v`, `E[w w'] = Qn δ`,
/// `E[v v'] = Rn δ`, the gain `L = P C' Rn^-1` of
/// `x^' = A x^ + B u + L (y - C x^ - D u)` with `P` the stabilizing solution of
///
/// ```text
/// A P + P A' - P C' Rn^-1 C P + G Qn G' = 0
/// ```
///
/// (the CARE of `(A', C', G Qn G', Rn)`) and the estimator poles
/// `eig(A - L C)`. [`KalmanSolution::filter_gain`] is `None`: a continuous
/// filter has no separate current-estimate gain.
///
/// # Errors
///
/// As [`dlqe`], with the continuous stability region: an unobservable mode
/// in the closed right half-plane, or a mode on the imaginary axis that
/// `G w` does not excite, gives [`Error::NoStabilizingSolution`].
///
/// # Examples
///
/// ```
/// use lumped_model::control::lqe;
/// use nalgebra::DMatrix;
///
/// // x' = w, y = x + v, Qn = q, Rn = r: P = sqrt(q r), L = sqrt(q / r)
/// let (q, r) = (4.0_f64, 0.25_f64);
/// let one = DMatrix::from_element(1, 1, 1.0);
/// let kf = lqe(&DMatrix::zeros(1, 1), &one, &one,
///              &DMatrix::from_element(1, 1, q), &DMatrix::from_element(1, 1, r))?;
/// assert!((kf.covariance()[(0, 0)] - (q * r).sqrt()).abs() < 1e-14);
/// assert!((kf.gain()[(0, 0)] - (q / r).sqrt()).abs() < 1e-13);
/// assert!((kf.closed_loop_poles()[0].re + (q / r).sqrt()).abs() < 1e-13);
/// assert!(kf.filter_gain().is_none());
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn lqe(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    c: &DMatrix<f64>,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
) -> Result<KalmanSolution> {
    let dual = Dual::checked(a, g, c, qn, rn)?;
    let sol =
        care(&dual.at, &dual.ct, &dual.q, rn).map_err(|e| dual.explain(e, Time::Continuous))?;
    Ok(KalmanSolution {
        gain: sol.gain().transpose(),
        filter_gain: None,
        dual: RiccatiSolution {
            x: sym(sol.x()),
            ..sol
        },
    })
}

#[derive(Clone, Copy)]
enum Time {
    Discrete,
    Continuous,
}

/// The checked data of the dual regulator problem `(A', C', G Qn G', Rn)`.
struct Dual {
    at: DMatrix<f64>,
    ct: DMatrix<f64>,
    q: DMatrix<f64>,
}

impl Dual {
    fn checked(
        a: &DMatrix<f64>,
        g: &DMatrix<f64>,
        c: &DMatrix<f64>,
        qn: &DMatrix<f64>,
        rn: &DMatrix<f64>,
    ) -> Result<Self> {
        let n = check::square("A", a)?;
        check::shape("G", g, n, g.ncols())?;
        let p = c.nrows();
        if p == 0 {
            return Err(Error::Shape {
                what: "C",
                expected: format!("px{n} with p >= 1"),
                rows: 0,
                cols: c.ncols(),
            });
        }
        check::shape("C", c, p, n)?;
        check::shape("Qn", qn, g.ncols(), g.ncols())?;
        check::shape("Rn", rn, p, p)?;
        for (what, m) in [("A", a), ("G", g), ("C", c), ("Qn", qn), ("Rn", rn)] {
            check::finite(what, m)?;
        }
        check::symmetric("Qn", qn)?;
        check::symmetric("Rn", rn)?;
        let positive = Cholesky::new(sym(rn)).is_some_and(|ch| {
            ch.l_dirty()
                .diagonal()
                .iter()
                .all(|d| d * d > p as f64 * f64::EPSILON * rn.amax())
        });
        if !positive {
            return Err(Error::NotPositiveDefinite { what: "Rn" });
        }
        Ok(Self {
            at: a.transpose(),
            ct: c.transpose(),
            q: sym(&(g * qn * g.transpose())),
        })
    }

    /// The Riccati solver's error in the words of the filter: an
    /// undetectable mode of `(A, C)` when there is one, otherwise the
    /// solver's reason as a statement about the dual equation.
    fn explain(&self, err: Error, time: Time) -> Error {
        if !matches!(
            err,
            Error::NoStabilizingSolution { .. }
                | Error::NoConvergence { .. }
                | Error::Singular { .. }
        ) {
            return err;
        }
        let scale = self.at.amax().max(1.0);
        if let Ok(st) = staircase(&self.at, &self.ct)
            && let Ok(modes) = st.uncontrollable_poles()
        {
            let bad = modes.iter().find(|z| match time {
                Time::Discrete => z.norm() >= 1.0 - 1e3 * f64::EPSILON,
                Time::Continuous => z.re >= -1e3 * f64::EPSILON * scale,
            });
            if let Some(z) = bad {
                let (var, test) = match time {
                    Time::Discrete => ("z", format!("|z| = {} >= 1", z.norm())),
                    Time::Continuous => ("s", format!("Re s = {} >= 0", z.re)),
                };
                return Error::NoStabilizingSolution {
                    reason: format!(
                        "(A, C) is not detectable: the unobservable mode at {var} = {} has {test}",
                        fmt_complex(*z)
                    ),
                };
            }
        }
        match err {
            Error::NoStabilizingSolution { reason } => Error::NoStabilizingSolution {
                reason: format!(
                    "the filter Riccati equation of (A', C', G Qn G', Rn) has none ({reason}; \
                     in the filter's terms: a mode on the stability boundary that G w does not excite)"
                ),
            },
            other => other,
        }
    }
}
