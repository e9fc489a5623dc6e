//! The one conversion between the two frequency units of the API.
//!
//! The system side (frequency responses of state-space and second-order
//! models, angular frequencies of modes, spectral nodes, margins) takes and
//! returns `omega` in rad/s; the comfort side (ISO 2631 weightings, road
//! PSDs, ride spectra, frequencies of modes in Hz) takes `f_hz` in Hz.
//! Arguments are named by their unit, and every conversion goes through
//! these two functions.

use std::f64::consts::PI;

/// `omega = 2 pi f_hz` (rad/s from Hz).
pub(crate) fn omega_of_hz(f_hz: f64) -> f64 {
    2.0 * PI * f_hz
}

/// `f_hz = omega / (2 pi)` (Hz from rad/s).
pub(crate) fn hz_of_omega(omega: f64) -> f64 {
    omega / (2.0 * PI)
}
