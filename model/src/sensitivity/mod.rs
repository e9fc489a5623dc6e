//! Sensitivities: exact derivatives of analysis results with respect to a
//! model parameter, built on the model's exact matrix derivatives
//! ([`ModelDerivative`](crate::ModelDerivative), which `lumped::model!`
//! generates from its symbolic matrices).
//!
//! * [`modes`] / [`modes_of`]: natural frequencies and mode shapes
//!   ([`ModeSensitivity`]);
//! * [`spectral_gradient`]: weighted mean squares of an output under random
//!   excitation (the comfort objectives), by one adjoint solve per frequency
//!   ([`SpectralGradient`]); [`spectral_gradients`] for several outputs on
//!   one factorization per frequency ([`SpectralOutput`]).

mod modal;
mod quadrature;
mod spectral;

pub use modal::{ModeSensitivity, REPEATED_TOLERANCE, modes, modes_of};
pub use quadrature::{MAX_LEVEL, SpectralRule};
pub use spectral::{
    SpectralGradient, SpectralNode, SpectralOutput, spectral_gradient, spectral_gradients,
};
