//! Structural transformations of a [`StateSpace`]: subsystems, state
//! feedback, changes of state coordinates, new outputs.
//!
//! Each returns a new system with the same sampling time as the original,
//! and keeps or derives the signal names: a subsystem keeps the names of the
//! signals it keeps, feedback keeps every name, a change of coordinates
//! names the new states `z0, z1, ...`, new outputs are `y0, y1, ...`.

use nalgebra::DMatrix;

use super::names::{self, Names};
use crate::linalg::solve;
use crate::{Error, Result, StateSpace, check};

impl StateSpace {
    /// The subsystem from the inputs `inputs` to the outputs `outputs`
    /// (indices into `u` and `y`, in the order given; repeats are allowed).
    ///
    /// `A` is kept; `B` keeps the chosen columns, `C` the chosen rows and
    /// `D` the chosen rows and columns. The chosen signals keep their names;
    /// the second, third, ... copy of a repeated one is named `name#2`,
    /// `name#3`, ....
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] with `name: "inputs"` or `"outputs"` when
    /// an index is out of range; the shape and finiteness errors of
    /// [`StateSpace::new`] if the public fields were edited into an invalid
    /// system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -1.0]),
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 2.0]),
    ///     DMatrix::identity(2, 2),
    ///     DMatrix::zeros(2, 2),
    /// )?;
    /// let siso = sys.select(&[1], &[0])?; // second input to first output
    /// assert_eq!((siso.n_inputs(), siso.n_outputs()), (1, 1));
    /// assert!((siso.b[(1, 0)] - 2.0).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn select(&self, inputs: &[usize], outputs: &[usize]) -> Result<StateSpace> {
        self.checked()?;
        check::indices("inputs", inputs, self.n_inputs())?;
        check::indices("outputs", outputs, self.n_outputs())?;
        let b = self.b.select_columns(inputs);
        let c = self.c.select_rows(outputs);
        let d = self.d.select_rows(outputs).select_columns(inputs);
        let names = Names {
            states: self.names().states.clone(),
            inputs: names::picked(&self.names().inputs, inputs),
            outputs: names::picked(&self.names().outputs, outputs),
        };
        self.rebuilt(self.a.clone(), b, c, d, names)
    }

    /// [`select`](Self::select) by name: the subsystem from the inputs
    /// called `inputs` to the outputs called `outputs`, in the order given.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] with `kind: "input"` or `"output"`, listing the
    /// names the system has, when a name is not among them; otherwise as
    /// [`select`](Self::select).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -1.0]),
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 2.0]),
    ///     DMatrix::identity(2, 2),
    ///     DMatrix::zeros(2, 2),
    /// )?
    /// .with_names(["q", "v"], ["road", "force"], ["q", "v"])?;
    /// let siso = sys.select_names(&["force"], &["q"])?;
    /// assert_eq!(siso, sys.select(&[1], &[0])?);
    /// assert_eq!(siso.input_names(), ["force"]);
    /// assert!(sys.select_names(&["thrust"], &["q"]).is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn select_names(&self, inputs: &[&str], outputs: &[&str]) -> Result<StateSpace> {
        let i = names::positions("input", &self.names().inputs, inputs)?;
        let o = names::positions("output", &self.names().outputs, outputs)?;
        self.select(&i, &o)
    }

    /// The closed loop under the state feedback `u = -K x + v`, with the new
    /// input `v`: `(A - B K, B, C - D K, D)`. Every name is kept (`v` takes
    /// the names of `u`).
    ///
    /// # Errors
    ///
    /// [`Error::Shape`] with `what: "K"` unless `K` is `m x n`,
    /// [`Error::NonFinite`] when it holds NaN or an infinity; the shape and
    /// finiteness errors of [`StateSpace::new`] for an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// // x'' = u with u = -4 x - 2 x' + v: poles -1 ± i√3.
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
    ///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// let closed = sys.state_feedback(&DMatrix::from_row_slice(1, 2, &[4.0, 2.0]))?;
    /// let poles = closed.poles()?;
    /// assert!((poles[1].re + 1.0).abs() < 1e-14);
    /// assert!((poles[1].im - 3f64.sqrt()).abs() < 1e-14);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn state_feedback(&self, k: &DMatrix<f64>) -> Result<StateSpace> {
        self.checked()?;
        check::shape("K", k, self.n_inputs(), self.n_states())?;
        check::finite("K", k)?;
        let a = &self.a - &self.b * k;
        let c = &self.c - &self.d * k;
        self.rebuilt(a, self.b.clone(), c, self.d.clone(), self.names().clone())
    }

    /// State feedback on the named inputs only: `u_i = -K_i x + v_i` for the
    /// inputs called `inputs` (row `i` of `K` for the `i`-th name), every
    /// other input passing through untouched. The same as
    /// [`state_feedback`](Self::state_feedback) with the rows of `K` placed at
    /// the positions of those inputs and zeros elsewhere; every name is kept.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] with `kind: "input"` for a name the system does
    /// not have, [`Error::InvalidArgument`] with `name: "inputs"` for a
    /// repeated one, [`Error::Shape`] with `what: "K"` unless `K` is
    /// `inputs.len() x n`; otherwise as [`state_feedback`](Self::state_feedback).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// // x'' = u + w, with the feedback u = -4 x - 2 x' on the input `u` only
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 1.0]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 2),
    /// )?
    /// .with_input_names(["u", "w"])?;
    /// let closed = sys.state_feedback_on(&["u"], &DMatrix::from_row_slice(1, 2, &[4.0, 2.0]))?;
    /// assert_eq!(closed.a, DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -2.0]));
    /// assert_eq!(closed.input_names(), ["u", "w"]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn state_feedback_on(&self, inputs: &[&str], k: &DMatrix<f64>) -> Result<StateSpace> {
        self.checked()?;
        let rows = names::positions("input", &self.names().inputs, inputs)?;
        if let Some(dup) = names::first_duplicate(inputs) {
            return Err(Error::InvalidArgument {
                name: "inputs",
                reason: format!("input `{dup}` named twice"),
            });
        }
        check::shape("K", k, inputs.len(), self.n_states())?;
        let mut full = DMatrix::zeros(self.n_inputs(), self.n_states());
        for (i, &row) in rows.iter().enumerate() {
            full.row_mut(row).copy_from(&k.row(i));
        }
        self.state_feedback(&full)
    }

    /// [`state_feedback_on`](Self::state_feedback_on) with the fed-back
    /// inputs also as outputs, named as the inputs and appended after the
    /// system's own: output `u_i = -K_i x + v_i`, the control effort of the
    /// closed loop (what the actuator delivers), to simulate or analyse with
    /// the other outputs.
    ///
    /// # Errors
    ///
    /// As [`state_feedback_on`](Self::state_feedback_on), and
    /// [`Error::InvalidArgument`] with `name: "output_names"` when an input
    /// to expose has the name of an existing output.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0, 1.0]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 2),
    /// )?
    /// .with_names(["x", "v"], ["u", "w"], ["position"])?;
    /// let k = DMatrix::from_row_slice(1, 2, &[4.0, 2.0]);
    /// let closed = sys.state_feedback_on_with_inputs(&["u"], &k)?;
    /// assert_eq!(closed.output_names(), ["position", "u"]);
    /// assert_eq!(closed.c.row(1), DMatrix::from_row_slice(1, 2, &[-4.0, -2.0]).row(0));
    /// assert_eq!(closed.d.row(1), DMatrix::from_row_slice(1, 2, &[1.0, 0.0]).row(0));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn state_feedback_on_with_inputs(
        &self,
        inputs: &[&str],
        k: &DMatrix<f64>,
    ) -> Result<StateSpace> {
        let closed = self.state_feedback_on(inputs, k)?;
        let rows = names::positions("input", &self.names().inputs, inputs)?;
        let (p, n, m) = (closed.n_outputs(), closed.n_states(), closed.n_inputs());
        let extra = inputs.len();
        let mut c = DMatrix::zeros(p + extra, n);
        let mut d = DMatrix::zeros(p + extra, m);
        c.rows_mut(0, p).copy_from(&closed.c);
        d.rows_mut(0, p).copy_from(&closed.d);
        for (i, &row) in rows.iter().enumerate() {
            c.row_mut(p + i).copy_from(&(-k.row(i)));
            d[(p + i, row)] = 1.0;
        }
        let mut names = closed.names().clone();
        names.outputs.extend(inputs.iter().map(|s| (*s).to_owned()));
        if let Some(dup) = names::first_duplicate(&names.outputs) {
            return Err(Error::InvalidArgument {
                name: "output_names",
                reason: format!("input `{dup}` has the name of an output"),
            });
        }
        closed.rebuilt(closed.a.clone(), closed.b.clone(), c, d, names)
    }

    /// The same system in the state coordinates `z` with `x = T z`:
    /// `(T^-1 A T, T^-1 B, C T, D)`. Poles, zeros and the transfer matrix are
    /// unchanged, and so are the input and output names; the new states are
    /// named `z0, z1, ...` (each is a combination of the old ones).
    ///
    /// # Errors
    ///
    /// [`Error::Shape`] with `what: "T"` unless `T` is `n x n`,
    /// [`Error::NonFinite`] on NaN or infinity, [`Error::Singular`] with
    /// `what: "T"` when `T` is singular to working precision (reciprocal
    /// condition number below `n eps`); the shape and finiteness errors of
    /// [`StateSpace::new`] for an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]),
    ///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// // Swap the two states.
    /// let t = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]);
    /// let swapped = sys.similarity(&t)?;
    /// assert!((swapped.a[(1, 0)] - 1.0).abs() < 1e-15);
    /// assert!((swapped.c[(0, 1)] - 1.0).abs() < 1e-15);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn similarity(&self, t: &DMatrix<f64>) -> Result<StateSpace> {
        self.checked()?;
        let n = self.n_states();
        check::shape("T", t, n, n)?;
        check::finite("T", t)?;
        let a = solve("T", t, &(&self.a * t))?;
        let b = solve("T", t, &self.b)?;
        let c = &self.c * t;
        let names = Names {
            states: names::numbered("z", n),
            ..self.names().clone()
        };
        self.rebuilt(a, b, c, self.d.clone(), names)
    }

    /// The same dynamics `(A, B)` with new outputs `y = C x + D u`, named
    /// `y0, y1, ...` (rename them with
    /// [`with_output_names`](Self::with_output_names)); state and input
    /// names are kept.
    ///
    /// # Errors
    ///
    /// [`Error::Shape`] unless `c` is `q x n` and `d` is `q x m` for some
    /// `q`, [`Error::NonFinite`] on NaN or infinity; the shape and
    /// finiteness errors of [`StateSpace::new`] for an invalid system.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::StateSpace;
    /// use nalgebra::DMatrix;
    ///
    /// let sys = StateSpace::new(
    ///     DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]),
    ///     DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
    ///     DMatrix::zeros(1, 1),
    /// )?;
    /// // Observe position and velocity.
    /// let full = sys.with_outputs(DMatrix::identity(2, 2), DMatrix::zeros(2, 1))?;
    /// assert_eq!(full.n_outputs(), 2);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_outputs(&self, c: DMatrix<f64>, d: DMatrix<f64>) -> Result<StateSpace> {
        self.checked()?;
        check::shape("C", &c, c.nrows(), self.n_states())?;
        check::shape("D", &d, c.nrows(), self.n_inputs())?;
        let names = Names {
            outputs: names::numbered("y", c.nrows()),
            ..self.names().clone()
        };
        self.rebuilt(self.a.clone(), self.b.clone(), c, d, names)
    }

    /// A checked system with the sampling time of `self` and the names `names`.
    fn rebuilt(
        &self,
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        names: Names,
    ) -> Result<StateSpace> {
        let sys = match self.ts {
            Some(ts) => StateSpace::new_discrete(a, b, c, d, ts)?,
            None => StateSpace::new(a, b, c, d)?,
        };
        sys.named(names)
    }
}
