//! The result of every Riccati solver: the stabilizing solution `X`, the
//! regulator gain `K`, the closed-loop poles and what the solver did.

use std::sync::OnceLock;

use nalgebra::{Complex, DMatrix};

use crate::linalg::{Order, eigenvalues};

/// The stabilizing solution of an algebraic Riccati equation and the
/// regulator it defines, as returned by [`dare`](super::dare),
/// [`dare_cross`](super::dare_cross), [`Dare`](super::Dare),
/// [`dlqr`](super::dlqr), [`dlqr_cross`](super::dlqr_cross),
/// [`care`](super::care) and [`lqr`](super::lqr).
///
/// The gain follows MATLAB and python-control: the feedback is `u = -K x`
/// and the closed loop `A - B K`, with
///
/// * discrete: `K = (R + B'XB)^-1 (B'XA + S')`, every closed-loop pole
///   strictly inside the unit circle;
/// * continuous: `K = R^-1 B'X`, every closed-loop pole in the open left
///   half-plane.
///
/// The estimators [`dlqe`](super::dlqe) and [`lqe`](super::lqe) keep one of
/// these for their dual problem inside a
/// [`KalmanSolution`](super::KalmanSolution).
///
/// # Examples
///
/// ```
/// use lumped_model::control::{care, dare};
/// use nalgebra::DMatrix;
///
/// let one = DMatrix::from_element(1, 1, 1.0);
/// // x[k+1] = x[k] + u[k], cost x^2 + u^2: X = (1 + sqrt 5) / 2, K = X / (1 + X)
/// let d = dare(&one, &one, &one, &one)?;
/// let x = (1.0 + 5f64.sqrt()) / 2.0;
/// assert!((d.x()[(0, 0)] - x).abs() < 1e-14);
/// assert!((d.gain()[(0, 0)] - x / (1.0 + x)).abs() < 1e-14);
/// assert!(d.closed_loop_poles()[0].norm() < 1.0);
/// assert!(d.residual() < 1e-15);
///
/// // x' = x + u, cost x^2 + u^2: X = K = 1 + sqrt 2, pole -sqrt 2
/// let c = care(&one, &one, &one, &one)?;
/// assert!((c.gain()[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 1e-14);
/// assert!((c.closed_loop_poles()[0].re + 2f64.sqrt()).abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RiccatiSolution {
    pub(super) x: DMatrix<f64>,
    pub(super) gain: DMatrix<f64>,
    pub(super) poles: Poles,
    pub(super) residual: f64,
    pub(super) iterations: usize,
    pub(super) refinements: usize,
}

impl RiccatiSolution {
    /// The stabilizing solution `X` (symmetric, `n x n`).
    pub fn x(&self) -> &DMatrix<f64> {
        &self.x
    }

    /// The regulator gain `K` (`m x n`) of the feedback `u = -K x`.
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }

    /// Eigenvalues of `A - B K`: by decreasing modulus (discrete), by
    /// ascending real part (continuous).
    ///
    /// A discrete solver whose stability test did not need them (see
    /// [`Dare`](super::Dare)) computes them on the first call, once; the
    /// solution keeps `A - B K` for that.
    pub fn closed_loop_poles(&self) -> &[Complex<f64>] {
        self.poles.values()
    }

    /// Relative residual `||F(X)||_F` over the sum of the Frobenius norms of
    /// the terms of `F(X)`, with `F(X)` the left side minus the right side of
    /// the equation solved.
    pub fn residual(&self) -> f64 {
        self.residual
    }

    /// Doubling steps that produced the unrefined solution (for a CARE,
    /// those of its Cayley-transformed DARE; 0 when the matrix sign
    /// function produced it).
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Newton refinement steps kept after the doubling (Hewer steps for a
    /// DARE, Newton-Kleinman steps for a CARE).
    pub fn refinements(&self) -> usize {
        self.refinements
    }
}

/// The closed-loop poles of a [`RiccatiSolution`]: known when the solver
/// computed them, else computed from the kept closed-loop matrix on the
/// first request.
#[derive(Debug, Clone)]
pub(super) struct Poles {
    /// `A - B K` and the order of its eigenvalues, when they are not known yet.
    closed_loop: Option<(DMatrix<f64>, Order)>,
    values: OnceLock<Vec<Complex<f64>>>,
}

impl Poles {
    /// Poles the solver computed.
    pub(super) fn known(values: Vec<Complex<f64>>) -> Self {
        Self {
            closed_loop: None,
            values: OnceLock::from(values),
        }
    }

    /// The eigenvalues of the closed loop `ac`, in `order`, on request. The
    /// solver has proved `ac` finite and stable, so the eigenvalues exist
    /// and are bounded; should the QR iteration and its retry not converge
    /// (never observed), the list is empty.
    pub(super) fn on_request(ac: DMatrix<f64>, order: Order) -> Self {
        Self {
            closed_loop: Some((ac, order)),
            values: OnceLock::new(),
        }
    }

    fn values(&self) -> &[Complex<f64>] {
        self.values.get_or_init(|| {
            self.closed_loop
                .as_ref()
                .and_then(|(ac, order)| eigenvalues(ac, *order).ok())
                .unwrap_or_default()
        })
    }
}

impl PartialEq for Poles {
    /// Equal when the poles are (computing them if need be).
    fn eq(&self, other: &Self) -> bool {
        self.values() == other.values()
    }
}
