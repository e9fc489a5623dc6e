//! Time responses: discrete `lsim`, continuous responses by exact
//! discretization, and step responses.
//!
//! A discrete system is run as `x[k+1] = A x[k] + B u[k]`,
//! `y[k] = C x[k] + D u[k]` for `k = 0 .. N-1` at times `t_k = k ts`.
//! A continuous system is sampled at a step `h` and run the same way:
//!
//! * [`InputHold::Zoh`]: the input is held constant between samples; the
//!   zero-order-hold discretization `[[A, B], [0, 0]] h` is exact for such
//!   an input, so the samples are the exact continuous response;
//! * [`InputHold::Linear`]: the input varies linearly between samples
//!   (first-order hold, the rule of MATLAB's `lsim` with `'foh'`); exact for a
//!   piecewise-linear input.
//!
//! Inputs are given as an `m x N` matrix, one column per sample, as in
//! python-control's `forced_response`. The inner loop does not allocate: it
//! is one product per step with `[A B; C D]`, blocked for the vector units
//! (see `recursion.rs`). Memory is bounded before it is allocated: a response
//! that would need more than 4 GiB is an [`Error::TooLarge`].
//!
//! As MATLAB's `lsim` and `step` return the states only when asked, a caller
//! that needs only the outputs says so ([`lsim_outputs`],
//! [`lsim_continuous_outputs`], [`StepSettings::without_states`]): the
//! response's [`states`](Response::states) are then `n x 0`, and the
//! recursion is advanced many samples per product, at `O(p n)` a sample
//! instead of `O(n^2)` (see `outputs.rs`); the outputs agree with those of
//! the full record to rounding.
//!
//! # Examples
//!
//! ```
//! use lumped_model::{StateSpace, simulate::{self, StepSettings}};
//! use nalgebra::DMatrix;
//!
//! // x' = -2 x + 2 u: unit DC gain, time constant 0.5 s
//! let sys = StateSpace::new(
//!     DMatrix::from_element(1, 1, -2.0),
//!     DMatrix::from_element(1, 1, 2.0),
//!     DMatrix::from_element(1, 1, 1.0),
//!     DMatrix::zeros(1, 1),
//! )?;
//! let r = simulate::step(&sys, &StepSettings::new(0, 0.5).with_time_step(0.01))?;
//! assert!((r.outputs()[(0, 50)] - (1.0 - (-1.0_f64).exp())).abs() < 1e-12);
//! # Ok::<(), lumped_model::Error>(())
//! ```

mod fixed;
mod kernel;
mod outputs;
mod piecewise;
mod recursion;
mod response;
mod sampling;
mod step;
mod step_outputs;

use nalgebra::{DMatrix, DVector};

use crate::{Error, Result, StateSpace, check};
pub use piecewise::{
    ContactEvent, ContactKind, MAX_EVENTS_PER_SAMPLE, PiecewiseResponse, StopSide, StopSummary,
    piecewise, piecewise_loop,
};
use recursion::{InputKind, Record, Recursion};
use response::InputRecord;
pub use response::Response;
pub(crate) use sampling::Sampled;
pub use step::{StepSettings, step};

/// How a continuous system sees its input between two samples.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, simulate::{self, InputHold}};
/// use nalgebra::DMatrix;
///
/// // an integrator x' = u fed the ramp u = t: x = t^2 / 2
/// let sys = StateSpace::new(
///     DMatrix::zeros(1, 1),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
/// )?;
/// let u = DMatrix::from_fn(1, 11, |_, k| k as f64 * 0.1);
/// let linear = simulate::lsim_continuous(&sys, &u, 0.1, None, InputHold::Linear)?;
/// assert!((linear.outputs()[(0, 10)] - 0.5).abs() < 1e-12); // exact for a ramp
/// let held = simulate::lsim_continuous(&sys, &u, 0.1, None, InputHold::Zoh)?;
/// assert!((held.outputs()[(0, 10)] - 0.45).abs() < 1e-12); // lags by half a step
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InputHold {
    /// Constant over each step (zero-order hold).
    #[default]
    Zoh,
    /// Linear between consecutive samples (first-order hold).
    Linear,
}

/// Checks the system, the input record and the initial state, and that the
/// response fits in memory; returns the initial state.
fn checked_start(
    sys: &StateSpace,
    u: &DMatrix<f64>,
    x0: Option<&DVector<f64>>,
    record: Record,
) -> Result<DVector<f64>> {
    sys.checked()?;
    if u.nrows() != sys.n_inputs() || u.ncols() == 0 {
        return Err(Error::Shape {
            what: "u",
            expected: format!(
                "{} rows (one per input) and at least one column",
                sys.n_inputs()
            ),
            rows: u.nrows(),
            cols: u.ncols(),
        });
    }
    check::finite("u", u)?;
    response::budget(
        recorded_states(sys, record),
        sys.n_inputs(),
        sys.n_outputs(),
        u.ncols() as u128,
    )?;
    match x0 {
        None => Ok(DVector::zeros(sys.n_states())),
        Some(x0) => {
            if x0.len() != sys.n_states() {
                return Err(Error::Shape {
                    what: "x0",
                    expected: format!("{}x1", sys.n_states()),
                    rows: x0.len(),
                    cols: 1,
                });
            }
            if let Some(row) = x0.iter().position(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    what: "x0",
                    row,
                    col: 0,
                });
            }
            Ok(x0.clone())
        }
    }
}

/// The number of states a response stores per sample.
fn recorded_states(sys: &StateSpace, record: Record) -> usize {
    match record {
        Record::States => sys.n_states(),
        Record::OutputsOnly => 0,
    }
}

/// Response of a discrete system to the input `u` (`m x N`, column `k` is
/// `u[k]`) from the initial state `x0` (zero when `None`).
///
/// # Errors
///
/// [`Error::Unsupported`] for a continuous system (use [`lsim_continuous`]),
/// [`Error::Shape`] with `"u"` unless `u` has one row per input and at least
/// one column, or with `"x0"`, [`Error::NonFinite`] for `u` or `x0`,
/// [`Error::TooLarge`] when the response (states, outputs, input and time at
/// every sample) would need more than 4 GiB, and the shape and finiteness
/// errors of [`StateSpace::new`] for a system whose fields were edited.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, simulate};
/// use nalgebra::DMatrix;
///
/// // an accumulator: y[k] = sum of u[0..k]
/// let sys = StateSpace::new_discrete(
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
///     1.0,
/// )?;
/// let u = DMatrix::from_row_slice(1, 4, &[1.0, 2.0, 3.0, 4.0]);
/// let r = simulate::lsim(&sys, &u, None)?;
/// assert_eq!(r.output_at(0), Some(vec![0.0, 1.0, 3.0, 6.0]));
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn lsim(sys: &StateSpace, u: &DMatrix<f64>, x0: Option<&DVector<f64>>) -> Result<Response> {
    lsim_recorded(sys, u, x0, Record::States)
}

/// [`lsim`] or [`lsim_outputs`], by what is recorded.
fn lsim_recorded(
    sys: &StateSpace,
    u: &DMatrix<f64>,
    x0: Option<&DVector<f64>>,
    record: Record,
) -> Result<Response> {
    let Some(ts) = sys.ts else {
        return Err(Error::Unsupported {
            reason: "lsim runs discrete systems; sample a continuous one with lsim_continuous"
                .to_owned(),
        });
    };
    let x0 = checked_start(sys, u, x0, record)?;
    run_discrete(sys, ts, InputRecord::Samples(u.clone()), &x0, record)
}

/// The outputs of [`lsim`] without the states: the response's
/// [`states`](Response::states) are `n x 0`, its outputs those of [`lsim`]
/// to rounding, at `O(p n)` a sample instead of `O(n^2)` for a long record.
///
/// # Errors
///
/// As [`lsim`], including [`Error::Unsupported`] when a state or an output
/// overflows f64; the memory bound counts no states. The states are formed
/// only every few samples (and the last one): a state that exceeds f64 for
/// a few samples and comes back (a transient of a nilpotent part beyond
/// `1e308`), which [`lsim`] refuses, is not seen, and the finite outputs are
/// returned.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, simulate};
/// use nalgebra::DMatrix;
///
/// // the accumulator of `lsim`'s example
/// let sys = StateSpace::new_discrete(
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
///     1.0,
/// )?;
/// let u = DMatrix::from_row_slice(1, 4, &[1.0, 2.0, 3.0, 4.0]);
/// let r = simulate::lsim_outputs(&sys, &u, None)?;
/// assert_eq!(r.output_at(0), Some(vec![0.0, 1.0, 3.0, 6.0]));
/// assert_eq!(r.states().shape(), (1, 0));
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn lsim_outputs(
    sys: &StateSpace,
    u: &DMatrix<f64>,
    x0: Option<&DVector<f64>>,
) -> Result<Response> {
    lsim_recorded(sys, u, x0, Record::OutputsOnly)
}

/// Runs a checked record `u` through a discrete system sampled at `ts`.
fn run_discrete(
    sys: &StateSpace,
    ts: f64,
    u: InputRecord,
    x0: &DVector<f64>,
    record: Record,
) -> Result<Response> {
    let recursion = Recursion {
        a: &sys.a,
        b0: &sys.b,
        b1: None,
        c: &sys.c,
        d: &sys.d,
        h: ts,
    };
    recursion.run(u, x0, record).map(|r| r.named(sys))
}

/// Response of a continuous system to the input samples `u` (`m x N`, column
/// `k` taken at `t_k = k h`), sampled exactly at the step `h` with the given
/// hold between samples.
///
/// # Errors
///
/// [`Error::Unsupported`] for a discrete system (use [`lsim`]),
/// [`Error::InvalidArgument`] unless `h` is positive and finite, the errors
/// of [`lsim`] for `u` and `x0`, and those of the matrix exponential.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, simulate::{self, InputHold}};
/// use nalgebra::DMatrix;
///
/// // x' = -x + u with u = 1: x(t) = 1 - exp(-t), exact at every sample
/// let sys = StateSpace::new(
///     DMatrix::from_element(1, 1, -1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
/// )?;
/// let r = simulate::lsim_continuous(&sys, &DMatrix::from_element(1, 11, 1.0), 0.1, None, InputHold::Zoh)?;
/// assert!((r.outputs()[(0, 10)] - (1.0 - (-1.0_f64).exp())).abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn lsim_continuous(
    sys: &StateSpace,
    u: &DMatrix<f64>,
    h: f64,
    x0: Option<&DVector<f64>>,
    hold: InputHold,
) -> Result<Response> {
    lsim_sampled(sys, u, h, x0, hold, Record::States)
}

/// [`lsim_continuous`] or [`lsim_continuous_outputs`], by what is recorded.
fn lsim_sampled(
    sys: &StateSpace,
    u: &DMatrix<f64>,
    h: f64,
    x0: Option<&DVector<f64>>,
    hold: InputHold,
    record: Record,
) -> Result<Response> {
    if sys.is_discrete() {
        return Err(Error::Unsupported {
            reason: "lsim_continuous samples continuous systems; run a discrete one with lsim"
                .to_owned(),
        });
    }
    check::sampling_time(h)?;
    let x0 = checked_start(sys, u, x0, record)?;
    run_continuous(sys, h, hold, InputRecord::Samples(u.clone()), &x0, record)
}

/// The outputs of [`lsim_continuous`] without the states: the response's
/// [`states`](Response::states) are `n x 0`, as [`lsim_outputs`].
///
/// # Errors
///
/// As [`lsim_continuous`]; the memory bound counts no states.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, simulate::{self, InputHold}};
/// use nalgebra::DMatrix;
///
/// // the integrator fed a ramp of `InputHold`'s example: y = t^2 / 2
/// let sys = StateSpace::new(
///     DMatrix::zeros(1, 1),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
/// )?;
/// let u = DMatrix::from_fn(1, 11, |_, k| k as f64 * 0.1);
/// let r = simulate::lsim_continuous_outputs(&sys, &u, 0.1, None, InputHold::Linear)?;
/// assert!((r.outputs()[(0, 10)] - 0.5).abs() < 1e-12);
/// assert_eq!(r.states().ncols(), 0);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn lsim_continuous_outputs(
    sys: &StateSpace,
    u: &DMatrix<f64>,
    h: f64,
    x0: Option<&DVector<f64>>,
    hold: InputHold,
) -> Result<Response> {
    lsim_sampled(sys, u, h, x0, hold, Record::OutputsOnly)
}

/// Runs a checked record `u` through a continuous system sampled exactly at
/// the checked step `h`.
fn run_continuous(
    sys: &StateSpace,
    h: f64,
    hold: InputHold,
    u: InputRecord,
    x0: &DVector<f64>,
    record: Record,
) -> Result<Response> {
    let sampled = Sampled::new(sys, h, hold)?;
    let recursion = Recursion {
        a: &sampled.phi,
        b0: &sampled.b0,
        b1: sampled.b1.as_ref(),
        c: &sys.c,
        d: &sys.d,
        h,
    };
    recursion.run(u, x0, record).map(|r| r.named(sys))
}
