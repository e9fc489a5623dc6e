//! Riccati equations, Lyapunov equations and control design (digital, and
//! continuous LQR).
//!
//! Notation of the discrete designs (the continuous [`care`] and [`lqr`]
//! read `x' = A x + B u` and the cost `integral x'Qx + u'Ru dt`): a discrete plant
//! `x[k+1] = A x[k] + B u[k]` with `n` states and `m` inputs, state feedback
//! `u[k] = -K x[k]` (the sign convention of MATLAB and python-control), the
//! closed loop `A - B K`, and the quadratic cost
//!
//! ```text
//! J = sum_k  x[k]' Q x[k] + 2 x[k]' S u[k] + u[k]' R u[k]
//! ```
//!
//! * [`dare`], [`dare_cross`] and the configurable [`Dare`] solve the discrete
//!   algebraic Riccati equation (structure-preserving doubling followed by
//!   Newton refinement, residual checked);
//! * [`dlqr`] and [`dlqr_cross`] give the optimal gain as an [`Lqr`];
//! * [`place`] and [`Place`] assign the closed-loop poles (one input: unique
//!   gain by orthogonal deflation; several: robust KNV0 / Tits–Yang eigenvector
//!   choice) with no Ackermann formula and no controllability matrix;
//! * [`augment_integral`] and [`augment_integral_names`] add discrete
//!   integrators of chosen outputs;
//! * [`care`] and [`lqr`] solve the continuous Riccati equation and give
//!   the continuous LQR gain as a [`CareSolution`] (Cayley transform to a
//!   DARE, doubling, Newton-Kleinman refinement);
//! * [`lyap`] and [`dlyap`] solve the continuous and discrete Lyapunov
//!   equations (Bartels-Stewart on the real Schur form), [`lyap_factor`] and
//!   [`dlyap_factor`] the triangular factor of a stable one with `Q = B B'`
//!   (Hammarling's method);
//! * [`staircase`], [`is_controllable`] and [`is_stabilizable`] decide
//!   controllability by an orthogonal staircase reduction.

mod care;
mod controllability;
mod integral;
mod kalman;
mod lqr;
mod place;
mod regulator;
mod riccati;
mod sda;
mod sign;
mod stein;

pub use care::{CareSolution, care, lqr};
pub use controllability::{Staircase, is_controllable, is_stabilizable, staircase};
pub use integral::{augment_integral, augment_integral_names};
pub use kalman::{KalmanSolution, dlqe, lqe};
pub use lqr::{Lqr, dlqr, dlqr_cross};
pub use place::{Place, PlaceMethod, Placement, place};
pub use regulator::Regulator;
pub use riccati::{Dare, DareSolution, dare, dare_cross};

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
