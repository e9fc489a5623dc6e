//! Road excitation: the ISO 8608 roughness classes, profile synthesis
//! reproducible from a seed, and which displacement inputs of a model meet
//! the road with which delay.
//!
//! Conventions: spatial frequency `n` in cycles/m, one-sided PSDs
//! (`σ² = ∫₀^∞ Gd(n) dn`), a vehicle at speed `V` sees the temporal
//! frequency `f = n V` (Hz) and the temporal PSD `G(f) = Gd(f/V) / V`.

mod input;
mod iso8608;
mod profile;

pub use input::{RoadEvent, RoadEvents, RoadInput, Wheel};
pub use iso8608::Iso8608;
pub use profile::Profile;
