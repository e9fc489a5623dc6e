//! Continuous-to-discrete conversion (in progress).

/// How a continuous system is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Discretization {
    /// Zero-order hold on the inputs.
    Zoh,
    /// Bilinear (Tustin) transform.
    Tustin,
}
