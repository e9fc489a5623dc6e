//! Modal analysis: undamped modes of `M q'' + K q = 0` and damped modes
//! (eigenvalues with natural frequency and damping ratio) of a state matrix.
//!
//! * [`undamped`] / [`undamped_of`]: Cholesky `M = L L'`, a
//!   rank-revealing factor of `K` (rigid-body modes, [`RigidMode`]), the
//!   symmetric eigenproblem of `L^-1 K L^-T` or, for graded models, one-sided
//!   Jacobi on `L^-1 F`; mass-normalized shapes, kinetic-energy shares of the
//!   coordinates ([`UndampedModes`]).
//! * [`damped`], [`damped_discrete`], [`damped_of`]: eigenvalues from the
//!   real Schur form, reported like MATLAB's `damp` ([`DampedMode`]); for
//!   a system, with each mode's shape and dominant states ([`DampedModes`]).
//!
//! # Examples
//!
//! ```
//! use lumped_model::{SecondOrderSystem, modal};
//! use nalgebra::DMatrix;
//!
//! // a quarter car: a 400 kg body on 20 kN/m over a 40 kg wheel on a 200 kN/m tyre
//! let m = DMatrix::from_row_slice(2, 2, &[400.0, 0.0, 0.0, 40.0]);
//! let k = DMatrix::from_row_slice(2, 2, &[20e3, -20e3, -20e3, 220e3]);
//! let car = SecondOrderSystem::new(m, DMatrix::zeros(2, 2), k)?
//!     .with_coordinate_names(["body", "wheel"])?;
//! let modes = modal::undamped_of(&car)?;
//! // det(K - w² M) = 0: w⁴ - 5550 w² + 250000 = 0
//! let body = ((5550.0 - (5550.0f64.powi(2) - 1e6).sqrt()) / 2.0).sqrt();
//! assert!((modes.angular_frequencies()[0] - body).abs() < 1e-9);
//! // the table: frequency in Hz and dominant coordinates of each mode
//! assert!(modes.to_string().lines().nth(1).unwrap().contains("body"));
//! # Ok::<(), lumped_model::Error>(())
//! ```

mod damped;
mod damped_shapes;
mod stiffness;
mod undamped;

pub use damped::{DampedMode, damped, damped_discrete, damped_of};
pub use damped_shapes::DampedModes;
pub use undamped::{RIGID_BODY_TOLERANCE, RigidMode, UndampedModes, undamped, undamped_of};
