//! Step responses.

use nalgebra::DVector;

use super::{
    InputHold, InputRecord, Record, Response, recorded_states, response, run_continuous,
    run_discrete,
};
use crate::{Error, Result, StateSpace, check};

/// What a step response applies and for how long.
///
/// A step of `amplitude` on input `input` from `t = 0`, recorded over
/// `duration` seconds (`N = round(duration / h) + 1` samples, `t = 0` and
/// `t = duration` included). `h` is the sampling time of a discrete system;
/// a continuous one needs [`with_time_step`](Self::with_time_step) and is
/// sampled exactly (zero-order hold is exact for a step).
///
/// # Examples
///
/// ```
/// use lumped_model::simulate::StepSettings;
///
/// let settings = StepSettings::new(0, 2.0).with_amplitude(0.1).with_time_step(1e-3);
/// assert_eq!(settings.amplitude(), 0.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSettings {
    input: usize,
    duration: f64,
    amplitude: f64,
    time_step: Option<f64>,
    record: Record,
}

impl StepSettings {
    /// A unit step on input `input`, recorded for `duration` seconds.
    ///
    /// ```
    /// # use lumped_model::simulate::StepSettings;
    /// assert_eq!(StepSettings::new(1, 5.0).input(), 1);
    /// ```
    pub fn new(input: usize, duration: f64) -> Self {
        Self {
            input,
            duration,
            amplitude: 1.0,
            time_step: None,
            record: Record::States,
        }
    }

    /// Sets the step amplitude (default 1).
    ///
    /// ```
    /// # use lumped_model::simulate::StepSettings;
    /// assert_eq!(StepSettings::new(0, 1.0).with_amplitude(-2.0).amplitude(), -2.0);
    /// ```
    pub fn with_amplitude(mut self, amplitude: f64) -> Self {
        self.amplitude = amplitude;
        self
    }

    /// Sets the simulation step for a continuous system (ignored by a discrete one).
    ///
    /// ```
    /// # use lumped_model::simulate::StepSettings;
    /// assert_eq!(StepSettings::new(0, 1.0).with_time_step(0.01).time_step(), Some(0.01));
    /// ```
    pub fn with_time_step(mut self, h: f64) -> Self {
        self.time_step = Some(h);
        self
    }

    /// Records the outputs only: the response's [`states`](Response::states)
    /// are `n x 0`, its outputs those of the full record to rounding, and a
    /// long step costs `O(p n)` a sample instead of `O(n^2)`
    /// (the module documentation of [`simulate`](super) says how).
    ///
    /// ```
    /// # use lumped_model::simulate::StepSettings;
    /// assert!(!StepSettings::new(0, 1.0).without_states().records_states());
    /// ```
    pub fn without_states(mut self) -> Self {
        self.record = Record::OutputsOnly;
        self
    }

    /// Whether the response records the states (the default).
    ///
    /// ```
    /// # use lumped_model::simulate::StepSettings;
    /// assert!(StepSettings::new(0, 1.0).records_states());
    /// ```
    pub fn records_states(&self) -> bool {
        self.record == Record::States
    }

    /// The stepped input.
    pub fn input(&self) -> usize {
        self.input
    }

    /// The step amplitude.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// The recorded duration in seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The simulation step for a continuous system, if set.
    pub fn time_step(&self) -> Option<f64> {
        self.time_step
    }
}

/// Step response from rest: input `settings.input()` jumps to
/// `settings.amplitude()` at `t = 0`, the other inputs stay zero.
///
/// # Errors
///
/// [`Error::InvalidArgument`] for an input index out of range, a non-finite
/// amplitude, a duration that is negative or not finite, a continuous system
/// without a time step; [`Error::TooLarge`] when the response would need more
/// than 4 GiB (`(n + m + p + 1) N` numbers of 8 bytes), checked before
/// anything is allocated; the errors of [`lsim`](super::lsim) /
/// [`lsim_continuous`](super::lsim_continuous).
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, simulate::{self, StepSettings}};
/// use nalgebra::DMatrix;
///
/// // x' = -2 x + 2 u: unit DC gain, time constant 0.5 s
/// let sys = StateSpace::new(
///     DMatrix::from_element(1, 1, -2.0),
///     DMatrix::from_element(1, 1, 2.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
/// )?;
/// let r = simulate::step(&sys, &StepSettings::new(0, 0.5).with_amplitude(3.0).with_time_step(0.01))?;
/// assert_eq!(r.len(), 51);
/// assert!((r.outputs()[(0, 50)] - 3.0 * (1.0 - (-1.0_f64).exp())).abs() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn step(sys: &StateSpace, settings: &StepSettings) -> Result<Response> {
    let (h, samples) = settings.sampling(sys)?;
    // Checked by `sampling`: the input index is in range, the amplitude
    // finite and `h` a valid step, so the record needs no further check; it
    // is built once and moves into the response.
    let (input, amplitude) = (settings.input, settings.amplitude);
    // The record is one column at every sample: kept as that column, and
    // formed only if the caller reads the response's input.
    let mut column = nalgebra::DMatrix::zeros(sys.n_inputs(), 1);
    column[input] = amplitude;
    let u = InputRecord::constant(column, samples);
    let x0 = DVector::zeros(sys.n_states());
    match sys.ts {
        Some(ts) => run_discrete(sys, ts, u, &x0, settings.record),
        None => run_continuous(sys, h, InputHold::Zoh, u, &x0, settings.record),
    }
}

impl StepSettings {
    /// Checks the settings against `sys`; returns the time step and the number of samples.
    fn sampling(&self, sys: &StateSpace) -> Result<(f64, usize)> {
        sys.checked()?;
        if self.input >= sys.n_inputs() {
            return Err(Error::InvalidArgument {
                name: "input",
                reason: format!(
                    "input {} out of range for {} inputs",
                    self.input,
                    sys.n_inputs()
                ),
            });
        }
        if !self.amplitude.is_finite() {
            return Err(Error::InvalidArgument {
                name: "amplitude",
                reason: "must be finite".to_owned(),
            });
        }
        if !(self.duration.is_finite() && self.duration >= 0.0) {
            return Err(Error::InvalidArgument {
                name: "duration",
                reason: format!("must be non-negative and finite, got {}", self.duration),
            });
        }
        let h = match (sys.ts, self.time_step) {
            (Some(ts), _) => ts,
            (None, Some(h)) => h,
            (None, None) => {
                return Err(Error::InvalidArgument {
                    name: "time_step",
                    reason: "a continuous system needs a simulation step".to_owned(),
                });
            }
        };
        check::sampling_time(h)?;
        let samples = (self.duration / h).round() + 1.0;
        // A whole number >= 1 (or +inf, which saturates and fails the budget).
        response::budget(
            recorded_states(sys, self.record),
            sys.n_inputs(),
            sys.n_outputs(),
            samples as u128,
        )?;
        // Within the budget, so at most 2^29: the conversion is exact.
        Ok((h, samples as usize))
    }
}
