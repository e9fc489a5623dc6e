//! Discrete linear-quadratic regulator.
//!
//! For `x[k+1] = A x[k] + B u[k]` and the cost
//! `J = sum_k x'Qx + 2 x'Su + u'Ru`, the optimal feedback is `u = -K x` with
//! `K = (R + B'XB)^-1 (B'XA + S')` and `X` the stabilizing solution of the DARE
//! (see [`Dare`]). The names follow MATLAB's and python-control's `dlqr`.

use nalgebra::{Complex, DMatrix};

use super::riccati::{Dare, DareSolution};
use crate::Result;

/// A discrete LQR design: gain, Riccati solution, closed-loop poles, residual.
///
/// For `x[k+1] = A x[k] + B u[k]` and the cost `J = sum_k x'Qx + 2 x'Su + u'Ru`
/// the optimal feedback is `u = -K x` with `K = (R + B'XB)^-1 (B'XA + S')`,
/// `X` the stabilizing solution of the DARE (see [`Dare`]); the names follow
/// MATLAB's and python-control's `dlqr`.
///
/// # Examples
///
/// ```
/// use lumped_model::control::dlqr;
/// use nalgebra::DMatrix;
///
/// // double integrator sampled at 0.1 s
/// let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
/// let lqr = dlqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::from_element(1, 1, 0.1))?;
/// assert_eq!(lqr.gain().shape(), (1, 2));
/// assert!(lqr.closed_loop_poles().iter().all(|p| p.norm() < 1.0));
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    solution: DareSolution,
}

impl Lqr {
    /// The gain `K` (`m x n`) of the feedback `u = -K x`.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::dlqr; use nalgebra::DMatrix;
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// let lqr = dlqr(&one, &one, &one, &one)?;
    /// // k = x / (1 + x) with x the golden ratio
    /// let x = (1.0 + 5f64.sqrt()) / 2.0;
    /// assert!((lqr.gain()[(0, 0)] - x / (1.0 + x)).abs() < 1e-14);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn gain(&self) -> &DMatrix<f64> {
        self.solution.gain()
    }

    /// The stabilizing solution `X` of the Riccati equation.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::dlqr; use nalgebra::DMatrix;
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// let x = dlqr(&one, &one, &one, &one)?.riccati()[(0, 0)];
    /// assert!((x - (1.0 + 5f64.sqrt()) / 2.0).abs() < 1e-14);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn riccati(&self) -> &DMatrix<f64> {
        self.solution.x()
    }

    /// Eigenvalues of `A - B K`, by decreasing modulus.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::dlqr; use nalgebra::DMatrix;
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// let p = dlqr(&one, &one, &one, &one)?.closed_loop_poles().to_vec();
    /// // 1 - k = 1 / (1 + x) = (3 - sqrt 5) / 2
    /// assert!((p[0].re - (3.0 - 5f64.sqrt()) / 2.0).abs() < 1e-14);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn closed_loop_poles(&self) -> Vec<Complex<f64>> {
        self.solution.closed_loop_poles().to_vec()
    }

    /// Relative residual of the Riccati equation (see [`DareSolution::residual`]).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::dlqr; use nalgebra::DMatrix;
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// assert!(dlqr(&one, &one, &one, &one)?.residual() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn residual(&self) -> f64 {
        self.solution.residual()
    }

    /// The full Riccati solution record (iterations, refinements).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::control::dlqr; use nalgebra::DMatrix;
    /// let one = DMatrix::from_element(1, 1, 1.0);
    /// assert!(dlqr(&one, &one, &one, &one)?.dare().iterations() >= 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn dare(&self) -> &DareSolution {
        &self.solution
    }
}

impl From<DareSolution> for Lqr {
    /// An LQR design from a Riccati solution computed with custom [`Dare`] settings.
    fn from(solution: DareSolution) -> Self {
        Self { solution }
    }
}

/// Discrete LQR gain for the cost `sum x'Qx + u'Ru`.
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
pub fn dlqr(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Lqr> {
    Ok(Dare::default().solve(a, b, q, r)?.into())
}

/// Discrete LQR gain for the cost `sum x'Qx + 2x'Su + u'Ru` (MATLAB's `N`).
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
/// let x = lqr.riccati()[(0, 0)];
/// assert!((lqr.gain()[(0, 0)] - (x + 0.5) / (1.0 + x)).abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn dlqr_cross(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: &DMatrix<f64>,
) -> Result<Lqr> {
    Ok(Dare::default().solve_cross(a, b, q, r, s)?.into())
}
