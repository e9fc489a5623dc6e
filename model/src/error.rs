//! The one error type of `lumped`.
//!
//! Every fallible operation returns [`Result`]; library code never panics on
//! bad numbers. Variants carry the context a user needs to find the cause:
//! which matrix, which shape, the residual, the iteration count.

/// Result alias used throughout `lumped`.
///
/// ```
/// fn half(ts: f64) -> lumped_model::Result<f64> {
///     if ts > 0.0 {
///         Ok(ts / 2.0)
///     } else {
///         Err(lumped_model::Error::InvalidArgument { name: "ts", reason: "must be positive".into() })
///     }
/// }
/// assert!(half(-1.0).is_err());
/// ```
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// Everything that can go wrong in `lumped`.
///
/// # Examples
///
/// ```
/// use lumped_model::{Error, StateSpace};
/// use nalgebra::DMatrix;
///
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, f64::NAN]);
/// let b = DMatrix::zeros(2, 1);
/// let c = DMatrix::zeros(1, 2);
/// let d = DMatrix::zeros(1, 1);
/// let err = StateSpace::new(a, b, c, d).unwrap_err();
/// assert!(matches!(err, Error::NonFinite { what: "A", row: 1, col: 1 }));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A matrix does not have the shape the operation needs.
    #[error("{what}: expected {expected}, got {rows}x{cols}")]
    Shape {
        /// Which matrix (`"A"`, `"B"`, `"Q"`, ...).
        what: &'static str,
        /// The shape that was expected, in words (`"2x2"`, `"square"`, `"4 rows"`).
        expected: String,
        /// Rows of the matrix received.
        rows: usize,
        /// Columns of the matrix received.
        cols: usize,
    },
    /// A matrix or scalar holds NaN or an infinity.
    #[error("{what}: non-finite entry at ({row}, {col})")]
    NonFinite {
        /// Which matrix or argument.
        what: &'static str,
        /// Row of the first offending entry.
        row: usize,
        /// Column of the first offending entry.
        col: usize,
    },
    /// A matrix that must be symmetric is not.
    #[error("{what}: not symmetric (largest asymmetry {asymmetry:e})")]
    NotSymmetric {
        /// Which matrix.
        what: &'static str,
        /// Largest `|X[i][j] - X[j][i]|` found.
        asymmetry: f64,
    },
    /// A matrix that must be positive definite is not (for instance a mass matrix).
    #[error("{what}: not positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
    },
    /// A matrix that must be invertible is singular to working precision.
    #[error("{what}: singular to working precision")]
    Singular {
        /// Which matrix (`"M"`, `"R + B'XB"`, `"I - A"`, ...).
        what: &'static str,
    },
    /// A physical parameter is out of its admissible range.
    #[error("parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name as declared.
        name: String,
        /// The value received.
        value: f64,
        /// What is wrong with it (`"must be positive"`, `"must be finite"`).
        reason: &'static str,
    },
    /// An argument other than a matrix is out of range (a sampling time, an index, a band).
    #[error("argument `{name}`: {reason}")]
    InvalidArgument {
        /// Argument name.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The pair (A, B) is not controllable (or not stabilizable) where the operation needs it.
    #[error("uncontrollable: {reason}")]
    Uncontrollable {
        /// Which mode or eigenvalue cannot be reached.
        reason: String,
    },
    /// The Riccati equation has no stabilizing solution.
    #[error("no stabilizing solution of the Riccati equation: {reason}")]
    NoStabilizingSolution {
        /// Why (eigenvalues on the unit circle, breakdown, unstable closed loop).
        reason: String,
    },
    /// An iteration did not reach its tolerance.
    #[error("{algorithm}: no convergence after {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        /// Which algorithm.
        algorithm: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// Residual reached when it stopped.
        residual: f64,
    },
    /// A result would need more memory than may be allocated for it.
    ///
    /// Raised before anything is allocated: a simulation of `n` states, `m`
    /// inputs and `p` outputs over `N` samples stores `(n + m + p + 1) N`
    /// numbers of 8 bytes.
    #[error("{what}: needs {bytes} bytes, more than the {limit} bytes allowed ({reason})")]
    TooLarge {
        /// What would be allocated (`"simulation response"`).
        what: &'static str,
        /// Bytes it would need.
        bytes: u128,
        /// Bytes it may use.
        limit: u128,
        /// Where the size comes from (states, samples) and how to reduce it.
        reason: String,
    },
    /// An output or realization would need a derivative of an input (not proper).
    #[error("not proper: {reason}")]
    NotProper {
        /// Every output that needs the rate `w'` (empty when the refusal is
        /// not about outputs).
        outputs: Vec<String>,
        /// Which output and why, and where such outputs are available.
        reason: String,
    },
    /// A request that is well formed but outside what the algorithm supports.
    #[error("unsupported: {reason}")]
    Unsupported {
        /// What is not supported, and what is.
        reason: String,
    },
    /// A system that must be asymptotically stable (for a covariance, an H2
    /// norm) has a pole on or beyond the stability boundary.
    #[error("unstable: pole {pole} is not {region}")]
    Unstable {
        /// The offending pole (the one of largest real part, or modulus).
        pole: nalgebra::Complex<f64>,
        /// `"in the open left half-plane"` or `"inside the unit circle"`.
        region: &'static str,
    },
    /// A frequency response asked at frequencies where the system has a pole
    /// (on the imaginary axis, or on the unit circle), to working
    /// precision. Every other frequency of the list is regular: the same
    /// call without the `indices` succeeds.
    #[error(
        "{what} is singular to working precision (a pole on the axis) at omega = {omega:?} rad/s (indices {indices:?}); the other {regular} frequencies are regular"
    )]
    SingularFrequencies {
        /// The matrix that is singular (`"sI - A"`, `"K - w^2 M + j w C"`).
        what: &'static str,
        /// The positions of the singular frequencies in the list asked for.
        indices: Vec<usize>,
        /// Those frequencies (rad/s).
        omega: Vec<f64>,
        /// How many frequencies of the list are regular.
        regular: usize,
    },
    /// A quantity asked for is infinite (a continuous system with
    /// feedthrough has infinite output variance under white noise).
    #[error("{quantity} is infinite: {reason}")]
    Infinite {
        /// What was asked for (`"covariance"`, `"H2 norm"`).
        quantity: &'static str,
        /// Why it is infinite.
        reason: String,
    },
    /// Two signals of an interconnection carry the same name where one is needed.
    #[error("name clash on `{name}`: {reason}")]
    NameClash {
        /// The name used twice.
        name: String,
        /// Where it occurs.
        reason: String,
    },
    /// An interconnection whose direct feedthrough paths form an ill-posed
    /// algebraic loop (`I - D_loop` singular to working precision).
    #[error(
        "ill-posed algebraic loop through the signals {}",
        quoted_list(signals)
    )]
    AlgebraicLoop {
        /// The signals on the loop(s), in the order of the systems.
        signals: Vec<String>,
    },
    /// A name (coordinate, state, input, output, parameter) that the model or system does not have.
    #[error("unknown {kind} `{name}` (known: {})", quoted_list(known))]
    UnknownName {
        /// `"coordinate"`, `"state"`, `"input"`, `"output"`, `"parameter"`.
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// The names of that kind that do exist, in order.
        known: Vec<String>,
    },
    /// A sampling rate too low for the operation (a weighting's band, a road's bandwidth).
    #[error("sampling rate {fs} Hz below the minimum {minimum} Hz: {reason}")]
    SamplingRateTooLow {
        /// The sampling rate received (Hz).
        fs: f64,
        /// The lowest rate accepted (Hz).
        minimum: f64,
        /// Why that minimum.
        reason: &'static str,
    },
    /// A named input that exists but is of the wrong kind for the operation
    /// (a road wheel naming a force input).
    #[error("input `{name}`: {reason}")]
    WrongInputKind {
        /// The input name.
        name: String,
        /// What kind was expected.
        reason: &'static str,
    },
    /// A design optimisation request that cannot be solved as given
    /// ([`design::Problem::solve`](crate::design::Problem::solve)).
    #[error("design: {0}")]
    Design(crate::design::DesignError),
}

/// `` `a`, `b`, `c` `` (or `none` for an empty list), for error messages.
fn quoted_list(names: &[String]) -> String {
    if names.is_empty() {
        return "none".to_owned();
    }
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    quoted.join(", ")
}
