//! A plain runtime second-order model (in progress).

/// A second-order model held as plain matrices (in progress).
#[derive(Debug, Clone)]
pub struct SecondOrderSystem;
