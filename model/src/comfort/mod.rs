//! Ride comfort by ISO 2631-1: frequency weightings (as ISO 8041 defines
//! them), exposure values, what they mean for comfort and health, ISO 8041
//! test signals, and the exact weighted response of a model to a random road.
//!
//! Conventions: accelerations in m/s², frequencies in Hz unless named
//! `omega` (rad/s), power spectral densities one-sided
//! (`σ² = ∫₀^∞ S(f) df`). The guide page `lumped::guide::comfort` has the
//! equations with their sources and a worked example.
//!
//! # Examples
//!
//! ```
//! use lumped_model::comfort::{ComfortReaction, Weighting, ride_rms};
//! use lumped_model::road::{Iso8608, RoadInput};
//! use lumped_model::{OutputMap, SecondOrderSystem};
//! use nalgebra::DMatrix;
//!
//! // a 400 kg body on a spring and damper, its acceleration as output
//! let (m, c, k) = (400.0, 1500.0, 20_000.0);
//! let one = |v| DMatrix::from_element(1, 1, v);
//! let mut acc = OutputMap::zeros(1, 1, 1, 0);
//! acc.a[(0, 0)] = 1.0;
//! let car = SecondOrderSystem::new(one(m), one(c), one(k))?
//!     .with_displacement_inputs(["road"], one(-k), one(-c))?
//!     .with_outputs(["acc"], acc)?;
//! let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
//! let a_w = ride_rms(&car, &road, "acc", Some(Weighting::Wk))?; // m/s²
//! println!("{a_w:.3} m/s²: {:?}", ComfortReaction::for_rms(a_w)?);
//! assert!(a_w > 0.1 && a_w < 2.0);
//! # Ok::<(), lumped_model::Error>(())
//! ```

mod exposure;
mod filter;
mod guidance;
mod iso8041;
mod spectral;
mod weighting;

pub use exposure::{
    AdditionalMethods, CREST_FACTOR_LIMIT, Exposure, MTVV_RATIO_LIMIT, RunningRms, VDV_RATIO_LIMIT,
};
pub use guidance::{
    AxisFactors, CAUTION_RMS_8H_LOWER, CAUTION_RMS_8H_UPPER, CAUTION_VDV_LOWER, CAUTION_VDV_UPPER,
    ComfortReaction, DailyExposure, EU_ACTION_A8, EU_ACTION_VDV, EU_LIMIT_A8, EU_LIMIT_VDV,
    EuLevel, HealthGuidance, HealthZone,
};
pub use iso8041::{SawtoothBurst, ToneBurst};
pub use spectral::{RideChannel, RideSystem, WheelColumns, ride_psd, ride_rms};
pub use weighting::Weighting;
