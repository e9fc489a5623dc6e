//! Linear time-invariant systems in state-space form.
//!
//! ```text
//! continuous:  x' = A x + B u,        y = C x + D u
//! discrete:    x[k+1] = A x[k] + B u[k],  y[k] = C x[k] + D u[k]   (sampling time ts)
//! ```

use nalgebra::DMatrix;

use crate::{Result, check};

/// A linear time-invariant system `(A, B, C, D)`, continuous (`ts == None`)
/// or discrete with sampling time `ts`.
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
    /// let err = StateSpace::new(
    ///     DMatrix::zeros(2, 2),
    ///     DMatrix::zeros(3, 1), // wrong: B must have 2 rows
    ///     DMatrix::zeros(1, 2),
    ///     DMatrix::zeros(1, 1),
    /// )
    /// .unwrap_err();
    /// assert!(matches!(err, Error::Shape { what: "B", .. }));
    /// ```
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<Self> {
        let n = check::square("A", &a)?;
        let m = b.ncols();
        let p = c.nrows();
        check::shape("B", &b, n, m)?;
        check::shape("C", &c, p, n)?;
        check::shape("D", &d, p, m)?;
        for (what, mat) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            check::finite(what, mat)?;
        }
        Ok(Self { a, b, c, d, ts: None })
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
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(3, 3), DMatrix::zeros(3, 1),
    ///                           DMatrix::zeros(2, 3), DMatrix::zeros(2, 1))?;
    /// assert_eq!(sys.n_states(), 3);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of inputs `m`.
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(3, 3), DMatrix::zeros(3, 1),
    ///                           DMatrix::zeros(2, 3), DMatrix::zeros(2, 1))?;
    /// assert_eq!(sys.n_inputs(), 1);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }

    /// Number of outputs `p`.
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(3, 3), DMatrix::zeros(3, 1),
    ///                           DMatrix::zeros(2, 3), DMatrix::zeros(2, 1))?;
    /// assert_eq!(sys.n_outputs(), 2);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Whether the system is discrete (has a sampling time).
    ///
    /// ```
    /// # use lumped_model::StateSpace; use nalgebra::DMatrix;
    /// let sys = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::zeros(1, 1),
    ///                           DMatrix::zeros(1, 1), DMatrix::zeros(1, 1))?;
    /// assert!(!sys.is_discrete());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn is_discrete(&self) -> bool {
        self.ts.is_some()
    }
}
