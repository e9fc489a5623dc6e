//! Runtime numerics of `lumped`: state space, second-order models, modal
//! analysis, discretization, Riccati equations and digital control,
//! simulation and step metrics.
//!
//! Use it through the facade crate `lumped`, which re-exports everything here
//! together with the `model!` compiler.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod check;
pub mod control;
mod discretize;
mod error;
mod expm;
mod fixed;
mod linalg;
pub mod metrics;
pub mod modal;
mod realization;
mod second_order;
pub mod simulate;
mod state_space;
mod system;
mod transform;
mod zeros;

pub use discretize::Discretization;
pub use error::{Error, Result};
pub use expm::expm;
pub use fixed::{FixedSecondOrder, FixedStateSpace};
pub use second_order::{OutputMap, SecondOrderModel};
pub use state_space::StateSpace;
pub use system::SecondOrderSystem;
