//! Digital controllers designed at compile time, and a `no_std` controller
//! to run them.
//!
//! The design steps are `const fn`s on fixed-size nalgebra matrices, so a
//! design is a chain of `const` items evaluated by the compiler:
//!
//! * [`zoh`]: the zero-order-hold discretization ([`FixedDiscrete`]), as
//!   accurate as the run-time `StateSpace::discretize`;
//! * [`select`], [`augment_integral`], [`index_of`]: the signals a design
//!   uses and the integrators it adds;
//! * [`dlqr`]: the discrete LQR gain (structure-preserving doubling), a
//!   compile error when there is no stabilizing solution;
//! * [`closed_loop`], [`is_stable_discrete`]: the loop and a certificate of
//!   its stability, for `const _: () = assert!(...)`;
//! * [`integral_state_feedback`], [`observer_controller`]: the controller
//!   a gain gives, run by [`Controller`] in `f64` or `f32`.
//!
//! The crate is `#![no_std]` and allocates nothing; the facade re-exports
//! it as `lumped::fixed` and its guide page is `lumped::guide::fixed`.
//!
//! # Examples
//!
//! ```
//! use lumped_fixed::{Controller, FixedDiscrete, Form, augment_integral, closed_loop, dlqr,
//!     integral_state_feedback, is_stable_discrete, zoh};
//! use nalgebra::SMatrix;
//!
//! // a mass of 2 kg on a spring of 8 N/m pushed by u; integral action on its position
//! const PLANT: FixedDiscrete<2, 1, 1> = zoh(
//!     &SMatrix::<f64, 2, 2>::new(0.0, 1.0, -4.0, 0.0),
//!     &SMatrix::<f64, 2, 1>::new(0.0, 0.5),
//!     &SMatrix::<f64, 1, 2>::new(1.0, 0.0),
//!     &SMatrix::<f64, 1, 1>::new(0.0),
//!     0.01,
//! );
//! const AUG: FixedDiscrete<3, 1, 2> = augment_integral(&PLANT, [0]);
//! const Q: SMatrix<f64, 3, 3> = SMatrix::<f64, 3, 3>::new(
//!     100.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1000.0,
//! );
//! const K: SMatrix<f64, 1, 3> = dlqr(&AUG.a, &AUG.b, &Q, &SMatrix::<f64, 1, 1>::new(0.01));
//! const _: () = assert!(is_stable_discrete(&closed_loop(&AUG.a, &AUG.b, &K)));
//! const DESIGN: FixedDiscrete<1, 2, 1> = integral_state_feedback::<2, 1, 3, 1, 2>(&AUG, &K);
//! let mut controller = Controller::<1, 2, 1, f32>::from_design(&DESIGN, Form::Shift);
//! let u = controller.step(&[0.01, 0.0]); // measured position and velocity
//! assert!(u[0] < 0.0);
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod controller;
mod dare;
mod design;
mod mat;
#[doc(hidden)]
pub mod pade;
mod stable;
mod zoh;

pub use controller::{Controller, Form, Scalar};
pub use dare::{DARE_RESIDUAL_LIMIT, dlqr};
pub use design::{
    augment_integral, closed_loop, identity, index_of, integral_state_feedback,
    observer_controller, output_weight, select, transpose,
};
pub use stable::is_stable_discrete;
pub use zoh::{FixedDiscrete, zoh};
