//! Road excitation: the ISO 8608 roughness classes, profile synthesis
//! reproducible from a seed, and which displacement inputs of a model meet
//! the road with which delay.
//!
//! Conventions: spatial frequency `n` in cycles/m, one-sided PSDs
//! (`σ² = ∫₀^∞ Gd(n) dn`), a vehicle at speed `V` sees the temporal
//! frequency `f = n V` (Hz) and the temporal PSD `G(f) = Gd(f/V) / V`.
//!
//! # Examples
//!
//! ```
//! use lumped_model::road::{Iso8608, RoadInput};
//!
//! // a class-C road at 10 m/s under two wheels 2.5 m apart
//! let road = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("front", 0.0).wheel_at("rear", 2.5);
//! // G(1 Hz) = Gd(n = 0.1 cycle/m) / V = 256e-6 / 10 m²/Hz
//! assert!((road.temporal_psd(1.0)? - 2.56e-5).abs() < 1e-18);
//! assert_eq!(road.delay(&road.wheels()[1]), 0.25); // s
//! # Ok::<(), lumped_model::Error>(())
//! ```

mod input;
mod iso8608;
mod profile;

pub use input::{RoadEvent, RoadEvents, RoadInput, Wheel};
pub use iso8608::Iso8608;
pub use profile::Profile;
