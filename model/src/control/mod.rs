//! Control design: Riccati and Lyapunov equations, linear-quadratic
//! regulators and estimators, pole placement, integral action.
//!
//! Every Riccati solver returns one [`RiccatiSolution`] (`x()`, `gain()`,
//! `closed_loop_poles()`, `residual()`, `iterations()`, `refinements()`).
//! The gain follows MATLAB and python-control: `u = -K x`, closed loop
//! `A - B K`. A discrete plant `x[k+1] = A x[k] + B u[k]` has the cost
//! `J = sum_k x'Qx + 2x'Su + u'Ru`; a continuous one `x' = A x + B u` the
//! cost `J = integral x'Qx + u'Ru dt`.
//!
//! * the equations: [`dare`], [`dare_cross`] and the configurable [`Dare`]
//!   (discrete), [`care`] (continuous);
//! * the regulators: [`dlqr`], [`dlqr_cross`] and [`lqr`], the same
//!   solutions stated as the regulator problem under MATLAB's names;
//! * the estimators: [`dlqe`] and [`lqe`] give a [`KalmanSolution`] (the
//!   dual regulator's solution with the estimator gains);
//!   [`Regulator`] joins a gain and an estimator into a controller;
//! * [`place`] and [`Place`] assign the closed-loop poles (one input: unique
//!   gain by orthogonal deflation; several: robust KNV0 / Tits–Yang eigenvector
//!   choice) with no Ackermann formula and no controllability matrix;
//! * [`augment_integral`] and [`augment_integral_names`] add discrete
//!   integrators of chosen outputs;
//! * [`lyap`] and [`dlyap`] solve the continuous and discrete Lyapunov
//!   equations (Bartels-Stewart on the real Schur form), [`lyap_factor`] and
//!   [`dlyap_factor`] the triangular factor of a stable one with `Q = B B'`
//!   (Hammarling's method);
//! * [`staircase`], [`is_controllable`] and [`is_stabilizable`] decide
//!   controllability by an orthogonal staircase reduction.
//!
//! # Examples
//!
//! ```
//! use lumped_model::control::dlqr;
//! use nalgebra::DMatrix;
//!
//! // a double integrator sampled at 0.1 s
//! let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
//! let b = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
//! let design = dlqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::from_element(1, 1, 0.1))?;
//! assert_eq!(design.gain().shape(), (1, 2));
//! assert!(design.closed_loop_poles().iter().all(|p| p.norm() < 1.0));
//! # Ok::<(), lumped_model::Error>(())
//! ```

mod care;
mod controllability;
mod integral;
mod kalman;
mod lqr;
mod lyapunov_certificate;
mod place;
mod regulator;
mod riccati;
mod sda;
mod sign;
mod solution;
mod stein;

pub use care::care;
pub use controllability::{Staircase, is_controllable, is_stabilizable, staircase};
pub use integral::{augment_integral, augment_integral_names};
pub use kalman::{KalmanSolution, dlqe, lqe};
pub use lqr::{dlqr, dlqr_cross, lqr};
pub use place::{Place, PlaceMethod, Placement, place};
pub use regulator::Regulator;
pub use riccati::{Dare, dare, dare_cross};
pub use solution::RiccatiSolution;

pub use crate::linalg::lyapunov::{dlyap, dlyap_factor, lyap, lyap_factor};

use nalgebra::Complex;

/// `a+bi` with enough digits to recognise a pole in an error message.
fn fmt_complex(z: Complex<f64>) -> String {
    if z.im == 0.0 {
        format!("{:.10}", z.re)
    } else {
        format!("{:.10}{:+.10}i", z.re, z.im)
    }
}
