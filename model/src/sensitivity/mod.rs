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
//!
//! # Examples
//!
//! ```
//! use lumped_model::sensitivity;
//!
//! // a 400 kg body on a spring k: omega = sqrt(k / m), d omega / dk = 1 / (2 sqrt(k m))
//! # use lumped_model::design::doc_support::Body;
//! let body = Body::default(); // k = 20 kN/m
//! let s = sensitivity::modes_of(&body, "k")?;
//! let want = 1.0 / (2.0 * (body.k * 400.0).sqrt());
//! assert!((s.angular_frequencies()[0] - want).abs() < 1e-15);
//! # Ok::<(), lumped_model::Error>(())
//! ```

mod modal;
mod quadrature;
mod spectral;

pub use modal::{ModeSensitivity, REPEATED_TOLERANCE, modes, modes_of};
pub use quadrature::{MAX_LEVEL, SpectralRule};
#[doc(hidden)]
pub use spectral::{LowRankCounts, LowRankSpectral};
pub use spectral::{
    SpectralGradient, SpectralNode, SpectralOutput, spectral_gradient, spectral_gradients,
};
