//! Ride comfort by ISO 2631-1: frequency weightings (as ISO 8041 defines
//! them), exposure values, what they mean for comfort and health, ISO 8041
//! test signals, and the exact weighted response of a model to a random road.
//!
//! Conventions: accelerations in m/s², frequencies in Hz unless named
//! `omega` (rad/s), power spectral densities one-sided
//! (`σ² = ∫₀^∞ S(f) df`). The guide page `lumped::guide::comfort` has the
//! equations with their sources and a worked example.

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
