//! The result of a simulation.

use std::sync::OnceLock;

use nalgebra::{DMatrix, DVector};

use crate::state_space::names::position;
use crate::{Error, Result, check};

/// A simulated response: time, input, states and outputs at every sample.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, simulate};
/// use nalgebra::DMatrix;
///
/// let sys = StateSpace::new_discrete(
///     DMatrix::from_element(1, 1, 0.5),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::zeros(1, 1),
///     0.1,
/// )?;
/// let r = simulate::lsim(&sys, &DMatrix::from_element(1, 3, 1.0), None)?;
/// assert_eq!(r.len(), 3);
/// assert_eq!(r.outputs().row(0).iter().copied().collect::<Vec<_>>(), [0.0, 1.0, 1.5]);
/// assert!((r.time()[2] - 0.2).abs() < 1e-15);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Clone)]
pub struct Response {
    pub(super) time: DVector<f64>,
    pub(super) input: InputRecord,
    pub(super) states: DMatrix<f64>,
    pub(super) outputs: DMatrix<f64>,
    /// The simulated system's output names (set by the simulation entry points).
    pub(super) output_names: Vec<String>,
}

impl Response {
    /// The response with the output names of `sys`.
    pub(super) fn named(mut self, sys: &crate::StateSpace) -> Self {
        self.output_names = sys.output_names().to_vec();
        self
    }

    /// Sample times `t_k = k h` in seconds, starting at 0.
    pub fn time(&self) -> &DVector<f64> {
        &self.time
    }

    /// The input, `m x N`.
    pub fn input(&self) -> &DMatrix<f64> {
        self.input.matrix()
    }

    /// The states `x[k]`, `n x N` (column `k` is the state at `t_k`, before input `u[k]` acts).
    pub fn states(&self) -> &DMatrix<f64> {
        &self.states
    }

    /// The outputs `y[k]`, `p x N`.
    pub fn outputs(&self) -> &DMatrix<f64> {
        &self.outputs
    }

    /// Output `index` as a vector over time, or `None` past the last output.
    ///
    /// ```
    /// # use lumped_model::{StateSpace, simulate}; use nalgebra::DMatrix;
    /// # let sys = StateSpace::new_discrete(DMatrix::from_element(1, 1, 0.5), DMatrix::from_element(1, 1, 1.0),
    /// #     DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 1), 0.1)?;
    /// let r = simulate::lsim(&sys, &DMatrix::from_element(1, 2, 1.0), None)?;
    /// assert_eq!(r.output_at(0), Some(vec![0.0, 1.0]));
    /// assert_eq!(r.output_at(1), None);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn output_at(&self, index: usize) -> Option<Vec<f64>> {
        (index < self.outputs.nrows()).then(|| self.outputs.row(index).iter().copied().collect())
    }

    /// The output named `name` (the simulated system's
    /// [`output_names`](crate::StateSpace::output_names)) as a vector over time.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] with `kind: "output"` and the known names for a
    /// name the system does not have.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, StateSpace, simulate};
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new_discrete(
    ///     DMatrix::from_element(1, 1, 0.5),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_column_slice(2, 1, &[1.0, -1.0]),
    ///     DMatrix::zeros(2, 1),
    ///     0.1,
    /// )?
    /// .with_output_names(["height", "travel"])?;
    /// let r = simulate::lsim(&sys, &DMatrix::from_element(1, 2, 1.0), None)?;
    /// assert_eq!(r.output("travel")?, [0.0, -1.0]);
    /// assert_eq!(r.output_names(), ["height", "travel"]);
    /// assert!(matches!(r.output("speed"), Err(Error::UnknownName { kind: "output", .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn output(&self, name: &str) -> Result<Vec<f64>> {
        let i = position("output", &self.output_names, name)?;
        Ok(self.outputs.row(i).iter().copied().collect())
    }

    /// The names of the outputs, in row order.
    pub fn output_names(&self) -> &[String] {
        &self.output_names
    }

    /// Number of samples `N`.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether the response has no samples (never: every simulation has at least one).
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

impl PartialEq for Response {
    fn eq(&self, other: &Self) -> bool {
        self.time == other.time
            && self.input() == other.input()
            && self.states == other.states
            && self.outputs == other.outputs
            && self.output_names == other.output_names
    }
}

impl std::fmt::Debug for Response {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Response")
            .field("time", &self.time)
            .field("input", self.input())
            .field("states", &self.states)
            .field("outputs", &self.outputs)
            .field("output_names", &self.output_names)
            .finish()
    }
}

/// The input record of a response.
///
/// A step's record is one column repeated over every sample: it is kept as
/// that column and formed only if [`Response::input`] asks for it, so that a
/// step writes only the records it computes. A response is written once to
/// memory the allocator has usually just handed back to the system, and
/// every byte of it then costs a page fault as well as a store (on the
/// two-input, two-output systems of the sweep, 10,001 samples without the
/// states, forming the record took the step from 5.0 to 26 ns a sample at 5
/// states and from 8.8 to 10.5 at 11).
#[derive(Clone)]
pub(super) enum InputRecord {
    /// The record as given, `m x N`.
    Samples(DMatrix<f64>),
    /// `len` copies of `column` (`m x 1`), formed on first use.
    Constant {
        column: DMatrix<f64>,
        len: usize,
        formed: OnceLock<DMatrix<f64>>,
    },
}

impl InputRecord {
    /// A record of `len` samples equal to `column` (`m x 1`).
    pub(super) fn constant(column: DMatrix<f64>, len: usize) -> Self {
        Self::Constant {
            column,
            len,
            formed: OnceLock::new(),
        }
    }

    /// The matrix the loops read (the column alone for a constant record),
    /// the number of samples and whether they vary.
    pub(super) fn parts(&self) -> (&DMatrix<f64>, usize, super::InputKind) {
        match self {
            Self::Samples(u) => (u, u.ncols(), super::InputKind::Samples),
            Self::Constant { column, len, .. } => (column, *len, super::InputKind::Constant),
        }
    }

    /// The whole record, `m x N`.
    fn matrix(&self) -> &DMatrix<f64> {
        match self {
            Self::Samples(u) => u,
            Self::Constant {
                column,
                len,
                formed,
            } => formed.get_or_init(|| {
                // Within the response budget checked before the run.
                let m = column.nrows();
                let data = (0..len * m).map(|i| column[i % m]).collect();
                DMatrix::from_vec(m, *len, data)
            }),
        }
    }
}

/// Fails with [`Error::TooLarge`] unless the response of `n` states, `m`
/// inputs and `p` outputs over `len` samples fits in [`check::MAX_RECORD_BYTES`].
pub(super) fn budget(n: usize, m: usize, p: usize, len: u128) -> Result<()> {
    let per_sample = (n + m + p + 1) as u128 * 8;
    let bytes = per_sample.saturating_mul(len);
    if bytes <= check::MAX_RECORD_BYTES {
        return Ok(());
    }
    Err(Error::TooLarge {
        what: "simulation response",
        bytes,
        limit: check::MAX_RECORD_BYTES,
        reason: format!(
            "{len} samples of {n} states, {m} inputs, {p} outputs and the time at 8 bytes each; \\
             shorten the record, sample it more coarsely or select fewer outputs"
        ),
    })
}

/// A zero `rows x cols` matrix, or [`Error::TooLarge`] if it cannot be allocated.
pub(super) fn zeroed(rows: usize, cols: usize) -> Result<DMatrix<f64>> {
    let data = filled(rows.saturating_mul(cols), |_| 0.0)?;
    Ok(DMatrix::from_vec(rows, cols, data))
}

/// `len` values `f(0), f(1), ...`, or [`Error::TooLarge`] if they cannot be allocated.
pub(super) fn filled(len: usize, f: impl Fn(usize) -> f64) -> Result<Vec<f64>> {
    let mut data = reserved(len)?;
    data.extend((0..len).map(f));
    Ok(data)
}

/// Room for `len` values of a response ([`check::reserved`]).
pub(super) fn reserved(len: usize) -> Result<Vec<f64>> {
    check::reserved("simulation response", len)
}
