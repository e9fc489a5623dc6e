//! Linear time-invariant systems in state-space form.
//!
//! ```text
//! continuous:  x' = A x + B u,        y = C x + D u
//! discrete:    x[k+1] = A x[k] + B u[k],  y[k] = C x[k] + D u[k]   (sampling time ts)
//! ```

mod discretize;
pub(crate) mod frequency_response;
mod hinf;
mod interconnect;
mod margins;
pub(crate) mod names;
mod norms;
mod second_order_form;
mod transform;
mod zeros;

pub use discretize::Discretization;
pub use frequency_response::FrequencyResponse;
pub use interconnect::{
    FeedbackSign, connect, feedback, feedback_names, parallel, series, series_names,
};
pub use margins::Margins;
pub(crate) use names::Names;

use nalgebra::{Complex, DMatrix};

use crate::linalg::{Order, eigenvalues, solve};
use crate::second_order::owned_names;
use crate::{Result, check};

/// A linear time-invariant system `(A, B, C, D)`, continuous (`ts == None`)
/// or discrete with sampling time `ts`:
///
/// ```text
/// continuous:  x' = A x + B u,               y = C x + D u
/// discrete:    x[k+1] = A x[k] + B u[k],     y[k] = C x[k] + D u[k]
/// ```
///
/// with `n` states, `m` inputs and `p` outputs (`A` is `n x n`, `B` `n x m`,
/// `C` `p x n`, `D` `p x m`).
///
/// The fields are public for reading and building; every analysis re-checks
/// shapes and finiteness, so a system edited in place into an inconsistent
/// state gives an error, never a panic.
///
/// Every state, input and output carries a name ([`state_names`](Self::state_names),
/// [`input_names`](Self::input_names), [`output_names`](Self::output_names)),
/// unique within its list. [`StateSpace::new`] gives `x0, x1, ...`,
/// `u0, u1, ...`, `y0, y1, ...`; the realizations of a second-order model
/// use the model's names; [`with_names`](Self::with_names) and its
/// siblings set them. Every transformation keeps or derives them, and
/// [`select_names`](Self::select_names), [`state_feedback_on`](Self::state_feedback_on)
/// and [`connect`](crate::connect) address signals by name.
///
/// # Examples
///
/// ```
/// use lumped_model::StateSpace;
/// use nalgebra::DMatrix;
///
/// // x'' = u  as  x = [position; velocity]
/// let sys = StateSpace::new(
///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
///     DMatrix::zeros(1, 1),
/// )?;
/// assert_eq!((sys.n_states(), sys.n_inputs(), sys.n_outputs()), (2, 1, 1));
/// assert!(sys.ts.is_none());
/// assert_eq!(sys.state_names(), ["x0", "x1"]);
///
/// let named = sys.with_names(["position", "velocity"], ["force"], ["position"])?;
/// assert_eq!(named.input_names(), ["force"]);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix, `n x n`.
    pub a: DMatrix<f64>,
    /// Input matrix, `n x m`.
    pub b: DMatrix<f64>,
    /// Output matrix, `p x n`.
    pub c: DMatrix<f64>,
    /// Feedthrough matrix, `p x m`.
    pub d: DMatrix<f64>,
    /// Sampling time in seconds for a discrete system, `None` for a continuous one.
    pub ts: Option<f64>,
    /// Names of the states, inputs and outputs.
    names: Names,
}

impl StateSpace {
    /// A continuous-time system, after checking shapes and finiteness.
    ///
    /// # Errors
    ///
    /// [`Error::Shape`](crate::Error::Shape) when the four shapes disagree,
    /// [`Error::NonFinite`](crate::Error::NonFinite) on NaN or infinity.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, StateSpace};
    /// use nalgebra::DMatrix;
    ///
    /// // x' = -x + u, y = x
    /// let sys = StateSpace::new(
    ///     DMatrix::from_element(1, 1, -1.0),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// assert_eq!(sys.n_states(), 1);
    ///
    /// let wrong = StateSpace::new(
    ///     DMatrix::zeros(2, 2),
    ///     DMatrix::zeros(3, 1), // B must have 2 rows
    ///     DMatrix::zeros(1, 2),
    ///     DMatrix::zeros(1, 1),
    /// );
    /// assert!(matches!(wrong, Err(Error::Shape { what: "B", .. })));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<Self> {
        let sys = Self::unchecked(a, b, c, d);
        sys.checked()?;
        Ok(sys)
    }

    /// A continuous system with the names `names`, the matrices and the
    /// names checked once (as [`new`](Self::new) followed by `named`,
    /// without generating the default names first).
    pub(crate) fn new_named(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        names: Names,
    ) -> Result<Self> {
        let empty = Names {
            states: Vec::new(),
            inputs: Vec::new(),
            outputs: Vec::new(),
        };
        Self {
            a,
            b,
            c,
            d,
            ts: None,
            names: empty,
        }
        .named(names)
    }

    /// A continuous system with default names, without any check (for
    /// copies of matrices whose shapes are fixed by their types).
    pub(crate) fn unchecked(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Self {
        let names = Names::generated(a.nrows(), b.ncols(), c.nrows());
        Self {
            a,
            b,
            c,
            d,
            ts: None,
            names,
        }
    }

    /// A discrete-time system with sampling time `ts` (seconds).
    ///
    /// # Errors
    ///
    /// As [`StateSpace::new`], and
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) unless `ts` is
    /// positive and finite.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new_discrete(
    ///     DMatrix::from_element(1, 1, 0.5),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::zeros(1, 1),
    ///     0.01,
    /// )?;
    /// assert_eq!(sys.ts, Some(0.01));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new_discrete(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        ts: f64,
    ) -> Result<Self> {
        check::sampling_time(ts)?;
        let mut sys = Self::new(a, b, c, d)?;
        sys.ts = Some(ts);
        Ok(sys)
    }

    /// Number of states `n`.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs `m`.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs `p`.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Whether the system is discrete (has a sampling time).
    pub fn is_discrete(&self) -> bool {
        self.ts.is_some()
    }

    /// Re-checks shapes, finiteness, the sampling time and the lengths of the
    /// name lists, for systems whose public fields may have been edited after
    /// construction.
    pub(crate) fn checked(&self) -> Result<()> {
        let n = check::square("A", &self.a)?;
        let m = self.b.ncols();
        let p = self.c.nrows();
        check::shape("B", &self.b, n, m)?;
        check::shape("C", &self.c, p, n)?;
        check::shape("D", &self.d, p, m)?;
        for (what, mat) in [
            ("A", &self.a),
            ("B", &self.b),
            ("C", &self.c),
            ("D", &self.d),
        ] {
            check::finite(what, mat)?;
        }
        if let Some(ts) = self.ts {
            check::sampling_time(ts)?;
        }
        // Names are private and unique by construction (`named`): only their
        // lengths can go stale, when the public matrices are edited.
        names::length("state_names", &self.names.states, n)?;
        names::length("input_names", &self.names.inputs, m)?;
        names::length("output_names", &self.names.outputs, p)
    }

    /// Names of the states, in order.
    pub fn state_names(&self) -> &[String] {
        &self.names.states
    }

    /// Names of the inputs, in order.
    pub fn input_names(&self) -> &[String] {
        &self.names.inputs
    }

    /// Names of the outputs, in order.
    pub fn output_names(&self) -> &[String] {
        &self.names.outputs
    }

    /// The same system with new names for its states, inputs and outputs.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) naming the
    /// list (`"state_names"`, `"input_names"`, `"output_names"`) when its
    /// length differs from the number of signals or a name repeats; the
    /// shape and finiteness errors of [`StateSpace::new`] if the public
    /// fields were edited into an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::zeros(1, 1),
    ///                           DMatrix::zeros(1, 1), DMatrix::zeros(1, 1))?
    ///     .with_names(["z"], ["f"], ["z"])?;
    /// assert_eq!((sys.state_names()[0].as_str(), sys.input_names()[0].as_str()), ("z", "f"));
    /// assert!(sys.clone().with_names(["a", "b"], ["f"], ["z"]).is_err()); // one state only
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_names<S, I, O>(self, states: S, inputs: I, outputs: O) -> Result<Self>
    where
        S: IntoIterator,
        S::Item: Into<String>,
        I: IntoIterator,
        I::Item: Into<String>,
        O: IntoIterator,
        O::Item: Into<String>,
    {
        self.named(Names {
            states: owned_names(states),
            inputs: owned_names(inputs),
            outputs: owned_names(outputs),
        })
    }

    /// The same system with new state names.
    ///
    /// # Errors
    ///
    /// As [`with_names`](Self::with_names).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(2, 2), DMatrix::zeros(2, 1),
    ///                           DMatrix::zeros(1, 2), DMatrix::zeros(1, 1))?
    ///     .with_state_names(["q", "q'"])?;
    /// assert_eq!(sys.state_names(), ["q", "q'"]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_state_names<S>(self, names: S) -> Result<Self>
    where
        S: IntoIterator,
        S::Item: Into<String>,
    {
        let mut all = self.names.clone();
        all.states = owned_names(names);
        self.named(all)
    }

    /// The same system with new input names.
    ///
    /// # Errors
    ///
    /// As [`with_names`](Self::with_names).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::zeros(1, 2),
    ///                           DMatrix::zeros(1, 1), DMatrix::zeros(1, 2))?
    ///     .with_input_names(["w", "u"])?;
    /// assert_eq!(sys.input_index("u")?, 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_input_names<S>(self, names: S) -> Result<Self>
    where
        S: IntoIterator,
        S::Item: Into<String>,
    {
        let mut all = self.names.clone();
        all.inputs = owned_names(names);
        self.named(all)
    }

    /// The same system with new output names.
    ///
    /// # Errors
    ///
    /// As [`with_names`](Self::with_names).
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::zeros(1, 1),
    ///                           DMatrix::zeros(1, 1), DMatrix::zeros(1, 1))?
    ///     .with_output_names(["travel"])?;
    /// assert_eq!(sys.output_index("travel")?, 0);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_output_names<S>(self, names: S) -> Result<Self>
    where
        S: IntoIterator,
        S::Item: Into<String>,
    {
        let mut all = self.names.clone();
        all.outputs = owned_names(names);
        self.named(all)
    }

    /// The position of the state called `name`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`](crate::Error::UnknownName) with `kind: "state"`,
    /// listing the state names, when there is none of that name.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(2, 2), DMatrix::zeros(2, 1),
    ///                           DMatrix::zeros(1, 2), DMatrix::zeros(1, 1))?;
    /// assert_eq!(sys.state_index("x1")?, 1);
    /// assert!(sys.state_index("x2").is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn state_index(&self, name: &str) -> Result<usize> {
        names::position("state", &self.names.states, name)
    }

    /// The position of the input called `name`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`](crate::Error::UnknownName) with `kind: "input"`,
    /// listing the input names, when there is none of that name.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::{Error, StateSpace}; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::zeros(1, 2),
    ///                           DMatrix::zeros(1, 1), DMatrix::zeros(1, 2))?;
    /// let err = sys.input_index("force").unwrap_err();
    /// assert!(matches!(err, Error::UnknownName { kind: "input", ref known, .. } if known == &["u0", "u1"]));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn input_index(&self, name: &str) -> Result<usize> {
        names::position("input", &self.names.inputs, name)
    }

    /// The position of the output called `name`.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`](crate::Error::UnknownName) with `kind: "output"`,
    /// listing the output names, when there is none of that name.
    ///
    /// # Examples
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::zeros(1, 1),
    ///                           DMatrix::zeros(2, 1), DMatrix::zeros(2, 1))?;
    /// assert_eq!(sys.output_index("y1")?, 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn output_index(&self, name: &str) -> Result<usize> {
        names::position("output", &self.names.outputs, name)
    }

    /// The system with the names `names`, checked against the matrices.
    pub(crate) fn named(mut self, names: Names) -> Result<Self> {
        names::check("state_names", &names.states, self.a.nrows())?;
        names::check("input_names", &names.inputs, self.b.ncols())?;
        names::check("output_names", &names.outputs, self.c.nrows())?;
        self.names = names;
        self.checked()?;
        Ok(self)
    }

    /// The names of the system, to hand on to a derived one.
    pub(crate) fn names(&self) -> &Names {
        &self.names
    }

    /// The poles: eigenvalues of `A`, in the s-plane for a continuous system
    /// and in the z-plane for a discrete one.
    ///
    /// Computed from the real Schur form of the balanced `A` (Parlett–Reinsch
    /// balancing, then Francis double-shift QR), so a complex pair comes from
    /// one 2x2 block and its two members are exact conjugates.
    ///
    /// Order: ascending real part, then ascending imaginary part (so a pair
    /// appears as `re - i im, re + i im`); the order is deterministic but
    /// poles whose real parts differ only by rounding may appear either way.
    ///
    /// # Errors
    ///
    /// [`Error::NoConvergence`](crate::Error::NoConvergence) if the QR iteration does not converge (it is
    /// retried once after an orthogonal similarity before giving up; the
    /// reported residual is NaN because nalgebra does not expose it),
    /// [`Error::Unsupported`](crate::Error::Unsupported) when a pole's modulus
    /// overflows `f64` (entries near `f64::MAX`), and the shape and finiteness errors of [`StateSpace::new`] if the public fields
    /// were edited into an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// // x'' + 2 x' + 5 x = u: poles -1 ± 2i.
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -5.0, -2.0]),
    ///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// let poles = sys.poles()?;
    /// assert!((poles[0].re + 1.0).abs() < 1e-14 && (poles[0].im + 2.0).abs() < 1e-14);
    /// assert_eq!(poles[1], poles[0].conj());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn poles(&self) -> Result<Vec<Complex<f64>>> {
        self.checked()?;
        eigenvalues(&self.a, Order::AscendingReal)
    }

    /// The steady-state gain: `D - C A^-1 B` for a continuous system,
    /// `D + C (I - A)^-1 B` for a discrete one (the transfer matrix at
    /// `s = 0`, respectively `z = 1`).
    ///
    /// Evaluated as [`StateSpace::frequency_response`] at `omega = 0` (for a
    /// discrete system on `I - A`, formed exactly), with the same test of
    /// singularity: each pivot against the size of its own
    /// row, so that widely spread poles (`-1e-8` beside `-1e8`, whose `A` has
    /// a condition number of `1e16`) give their gain, to the accuracy of the
    /// balanced Hessenberg form.
    ///
    /// # Errors
    ///
    /// [`Error::Singular`](crate::Error::Singular) with `what: "A"` (continuous) or `what: "I - A"`
    /// (discrete) when there is a pole at `s = 0` / `z = 1` to working
    /// precision, and the shape and finiteness errors of [`StateSpace::new`]
    /// for an invalid system;
    /// [`Error::Unsupported`](crate::Error::Unsupported) when the gain
    /// overflows `f64`.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// // m x'' + c x' + k x = u: static compliance 1 / k.
    /// let (m, c, k) = (2.0, 3.0, 400.0);
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
    ///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// assert!((sys.dc_gain()?[(0, 0)] - 1.0 / k).abs() < 1e-16);
    ///
    /// // poles at -1e-8 and -1e8: G(0) = diag(1e8, 1e-8)
    /// let stiff = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[-1e-8, 0.0, 0.0, -1e8]),
    ///     DMatrix::identity(2, 2),
    ///     DMatrix::identity(2, 2),
    ///     DMatrix::zeros(2, 2),
    /// )?;
    /// let g = stiff.dc_gain()?;
    /// assert!((g[(0, 0)] / 1e8 - 1.0).abs() < 1e-15 && (g[(1, 1)] / 1e-8 - 1.0).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn dc_gain(&self) -> Result<DMatrix<f64>> {
        self.checked()?;
        // the transfer at s = 0, or at z - 1 = 0 (the discrete form is of
        // A - I); s = 0 is real, the elimination never forms an imaginary part
        let form = self.hessenberg_form();
        let gain = match form.transfer(Complex::new(0.0, 0.0), &mut form.workspace()) {
            Some(g) => g.map(|z| z.re),
            // singular, or a gain that overflows: the dense solve says which
            None if self.is_discrete() => {
                let n = self.n_states();
                let i_minus_a = DMatrix::<f64>::identity(n, n) - &self.a;
                &self.d + &self.c * solve("I - A", &i_minus_a, &self.b)?
            }
            None => &self.d - &self.c * solve("A", &self.a, &self.b)?,
        };
        check::overflow("the DC gain", gain)
    }
}

/// Its sizes, whether it is continuous or sampled (with `ts`), and the
/// names of its states, inputs and outputs, the first eight of a longer list
/// followed by `… (N in all)`.
///
/// # Examples
///
/// ```
/// use lumped_model::StateSpace;
/// use nalgebra::DMatrix;
///
/// let sys = StateSpace::new(
///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
///     DMatrix::zeros(1, 1),
/// )?
/// .with_names(["position", "velocity"], ["force"], ["position"])?;
/// let text = sys.to_string();
/// assert!(text.starts_with("continuous state space: 2 states, 1 input, 1 output"));
/// assert!(text.contains("states:  position, velocity"));
///
/// let many = StateSpace::new(
///     DMatrix::identity(10, 10) * 0.5,
///     DMatrix::zeros(10, 1),
///     DMatrix::zeros(1, 10),
///     DMatrix::zeros(1, 1),
/// )?;
/// let mut sampled = many.clone();
/// sampled.ts = Some(0.01);
/// let text = sampled.to_string();
/// assert!(text.starts_with("sampled state space (ts = 0.01000 s): 10 states"));
/// assert!(text.contains("x0, x1, x2, x3, x4, x5, x6, x7, … (10 in all)"));
/// # Ok::<(), lumped_model::Error>(())
/// ```
impl std::fmt::Display for StateSpace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::display::count;
        match self.ts {
            Some(ts) => write!(
                f,
                "sampled state space (ts = {} s)",
                crate::display::sig4(ts)
            )?,
            None => write!(f, "continuous state space")?,
        }
        writeln!(
            f,
            ": {}, {}, {}",
            count(self.n_states(), "state", "states"),
            count(self.n_inputs(), "input", "inputs"),
            count(self.n_outputs(), "output", "outputs"),
        )?;
        writeln!(
            f,
            "  states:  {}",
            crate::display::names(self.state_names())
        )?;
        writeln!(
            f,
            "  inputs:  {}",
            crate::display::names(self.input_names())
        )?;
        writeln!(
            f,
            "  outputs: {}",
            crate::display::names(self.output_names())
        )
    }
}
