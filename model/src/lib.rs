//! Runtime numerics of `lumped`: state space, second-order models, modal
//! analysis, discretization, Riccati equations and digital control,
//! simulation and step metrics.
//!
//! Use it through the facade crate `lumped`, which re-exports everything here
//! together with the `model!` compiler.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod check;
pub mod comfort;
pub mod control;
pub mod design;
mod display;
mod error;
mod fixed;
mod linalg;
pub mod metrics;
pub mod modal;
#[cfg(feature = "plot")]
pub mod plot;
pub mod road;
mod scale;
mod second_order;
pub mod sensitivity;
pub mod simulate;
mod state_space;
mod units;

pub use error::{Error, Result};
pub use linalg::expm::expm;
pub use second_order::{
    EndStop, FixedSecondOrder, FixedStateSpace, ModelDerivative, OutputMap, SecondOrderModel,
    SecondOrderSystem,
};
pub use state_space::{
    Discretization, FeedbackSign, FrequencyResponse, Margins, StateSpace, connect, feedback,
    feedback_names, parallel, series, series_names,
};

/// Items used by the code that `model!` generates. Not part of the public API.
#[doc(hidden)]
pub mod __private {
    pub use crate::linalg::const_solve::dynamic;
    pub use crate::second_order::{finite_matrices, unknown_parameter};
}
