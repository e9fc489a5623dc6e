//! Modal analysis: undamped modes of `M q'' + K q = 0` and damped modes
//! (eigenvalues with natural frequency and damping ratio) of a state matrix.
//!
//! * [`undamped`] / [`undamped_of`]: Cholesky `M = L L'`, a
//!   rank-revealing factor of `K` (rigid-body modes, [`RigidMode`]), the
//!   symmetric eigenproblem of `L^-1 K L^-T` or, for graded models, one-sided
//!   Jacobi on `L^-1 F`; mass-normalized shapes, kinetic-energy shares of the
//!   coordinates ([`UndampedModes`]).
//! * [`damped`], [`damped_discrete`], [`damped_of`]: eigenvalues from the
//!   real Schur form, reported like MATLAB's `damp` ([`DampedMode`]).

mod damped;
mod stiffness;
mod undamped;

pub use damped::{DampedMode, damped, damped_discrete, damped_of};
pub use undamped::{RIGID_BODY_TOLERANCE, RigidMode, UndampedModes, undamped, undamped_of};
