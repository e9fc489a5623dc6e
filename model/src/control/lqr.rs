//! The linear-quadratic regulators, discrete [`dlqr`] and continuous
//! [`lqr`] (MATLAB's and python-control's names): the regulator problem
//! stated by its cost, solved through the Riccati equations [`Dare`] and
//! [`care`].

use nalgebra::DMatrix;

use super::care::care;
use super::riccati::Dare;
use super::solution::RiccatiSolution;
use crate::Result;

/// The discrete linear-quadratic regulator: for `x[k+1] = A x[k] + B u[k]`
/// and the cost `J = sum_k x'Qx + u'Ru`, the feedback `u = -K x` with
/// `K = (R + B'XB)^-1 B'XA` and `X` the stabilizing solution of the
/// [DARE](Dare) (the same result as [`dare`](super::dare), stated as the
/// regulator problem).
///
/// # Errors
///
/// As [`Dare::solve_cross`]: shapes, non-finite or non-symmetric weights,
/// singular `R + B'XB`, no stabilizing solution, no convergence.
///
/// # Examples
///
/// ```
/// use lumped_model::control::dlqr;
/// use nalgebra::DMatrix;
///
/// let a = DMatrix::from_element(1, 1, 2.0);
/// let one = DMatrix::from_element(1, 1, 1.0);
/// let lqr = dlqr(&a, &one, &one, &one)?;
/// assert!(lqr.closed_loop_poles()[0].norm() < 1.0);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn dlqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    Dare::default().solve(a, b, q, r)
}

/// The discrete linear-quadratic regulator for the cost
/// `J = sum_k x'Qx + 2x'Su + u'Ru` (`S` is MATLAB's `N`):
/// `K = (R + B'XB)^-1 (B'XA + S')`, as [`dare_cross`](super::dare_cross).
///
/// # Errors
///
/// As [`dlqr`], and [`Error::Shape`](crate::Error::Shape) when `S` is not `n x m`.
///
/// # Examples
///
/// ```
/// use lumped_model::control::dlqr_cross;
/// use nalgebra::DMatrix;
///
/// let m = |v: f64| DMatrix::from_element(1, 1, v);
/// let lqr = dlqr_cross(&m(1.0), &m(1.0), &m(1.0), &m(1.0), &m(0.5))?;
/// let x = lqr.x()[(0, 0)];
/// assert!((lqr.gain()[(0, 0)] - (x + 0.5) / (1.0 + x)).abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn dlqr_cross(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    Dare::default().solve_cross(a, b, q, r, s)
}

/// The continuous linear-quadratic regulator: for `x' = A x + B u` and the
/// cost `J = integral x'Qx + u'Ru dt`, the feedback `u = -K x` with
/// `K = R^-1 B'X` and `X` the stabilizing solution of the CARE (MATLAB's
/// and python-control's `lqr`). The result carries the gain, `X`, the
/// closed-loop poles and the residual: the same result as [`care`], stated as
/// the regulator problem.
///
/// # Errors
///
/// As [`care`].
///
/// # Examples
///
/// ```
/// use lumped_model::control::lqr;
/// use nalgebra::DMatrix;
///
/// // m x'' = u with cost x^2 + r u^2: K = [1/sqrt r, sqrt(2 m / sqrt r)]
/// let (m, r) = (2.0_f64, 0.01_f64);
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]);
/// let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
/// let design = lqr(&a, &b, &q, &DMatrix::from_element(1, 1, r))?;
/// let k = design.gain();
/// assert!((k[(0, 0)] - 1.0 / r.sqrt()).abs() < 1e-11);
/// assert!((k[(0, 1)] - (2.0 * m / r.sqrt()).sqrt()).abs() < 1e-11);
/// assert!(design.closed_loop_poles().iter().all(|p| p.re < 0.0));
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    care(a, b, q, r)
}
