//! Observer-based regulators (MATLAB's `reg`, and `lqg` with integral
//! action): a state-feedback gain `K` and an estimator gain `L` combined
//! into one named controller [`StateSpace`].
//!
//! The plant `x[k+1] = A x + B u + ...`, `y = C x + D u + ...` (or
//! `x' = ...`) has among its inputs the *controls* `u` that the controller
//! drives and among its outputs the *measured* `y` it reads (any other input
//! is a disturbance, any other output unmeasured; `Bu`, `Cy`, `Dyu` are
//! the corresponding blocks). The controller is
//!
//! ```text
//! discrete:    xh[k+1] = A xh + Bu u + L (y - Cy xh - Dyu u)      (predictor)
//!              xi[k+1] = xi + ts (r - y_i)
//! continuous:  xh'     = A xh + Bu u + L (y - Cy xh - Dyu u)
//!              xi'     = r - y_i
//!              u       = -K xh - Ki xi
//! ```
//!
//! with `y_i` the integrated outputs (a subset of the measured ones) and `r`
//! their references: MATLAB's `lqg(sys, QXU, QWV, QI)` conventions, the
//! integrator of the tracking error `e = r - y` by forward Euler in discrete
//! time (MATLAB's `lqi`). With `Bt = Bu - L Dyu` its matrices are
//!
//! ```text
//! Ac = [ A - L Cy - Bt K   -Bt Ki ]   Bc = [ 0       L       ]   Cc = [ -K  -Ki ]   Dc = 0
//!      [ 0                  I     ]        [ ts I   -ts S    ]
//! ```
//!
//! (continuous: `0` for `I` in `Ac`, `I` and `-S` for `ts I` and `-ts S`),
//! `S` selecting the integrated outputs from the measured ones. The
//! controller has no feedthrough, so closing the loop never forms an
//! algebraic loop. Its output is the control `u` itself, the minus sign
//! included: MATLAB connects `reg`'s controller with positive feedback
//! (`feedback(sys, rsys, +1)`); [`connect`](crate::connect) by names adds
//! no sign. By the separation principle the closed loop has the
//! poles `eig(A - Bu K) ∪ eig(A - L Cy)` (with integral action the first set
//! is `eig(Aa - Ba [K Ki])` of the augmented plant
//! `Aa = [A 0; -ts C_i I]`, `Ba = [Bu; -ts D_i]`).
//!
//! [`augment_integral`](super::augment_integral) integrates `+y` (the seed
//! paper's `[A 0; Ts C I]`); a gain `[K Kaug]` designed on it gives the same
//! controller with `Ki = -Kaug`.

use nalgebra::DMatrix;

use crate::state_space::Names;
use crate::state_space::names::first_duplicate;
use crate::{Error, Result, StateSpace, check};

/// Builder of an observer-based regulator (see the module notes of
/// `control::regulator` for the equations and sign conventions).
///
/// The controller's inputs are the references `ref(<output>)` of the
/// integrated outputs, then the measured outputs, named as in the plant; its
/// outputs are the controls, named as the plant's inputs; its states are
/// `est(<state>)`, then `int(<output>)`. So
/// [`connect`](crate::connect) closes the loop by names.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, connect, control::{Regulator, dlqe, dlqr}};
/// use nalgebra::DMatrix;
///
/// // a sampled double integrator, position measured
/// let plant = StateSpace::new_discrete(
///     DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]),
///     DMatrix::from_row_slice(2, 1, &[0.005, 0.1]),
///     DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
///     DMatrix::zeros(1, 1),
///     0.1,
/// )?
/// .with_names(["p", "v"], ["force"], ["position"])?;
/// let k = dlqr(&plant.a, &plant.b, &DMatrix::identity(2, 2), &DMatrix::from_element(1, 1, 0.1))?;
/// let kf = dlqe(&plant.a, &plant.b, &plant.c, &DMatrix::from_element(1, 1, 1.0),
///               &DMatrix::from_element(1, 1, 0.01))?;
/// let controller = Regulator::new(&plant, k.gain(), kf.gain()).build()?;
/// assert_eq!(controller.input_names(), ["position"]);
/// assert_eq!(controller.output_names(), ["force"]);
/// assert_eq!(controller.state_names(), ["est(p)", "est(v)"]);
///
/// // closed by names: the poles are those of the regulator and of the estimator
/// let closed = connect(&[&plant, &controller], &[], &["position"])?;
/// let mut want = k.closed_loop_poles().to_vec();
/// want.extend_from_slice(kf.closed_loop_poles());
/// let got = closed.poles()?;
/// for p in &want {
///     assert!(got.iter().any(|g| (g - p).norm() < 1e-10));
/// }
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Regulator<'a> {
    plant: &'a StateSpace,
    k: &'a DMatrix<f64>,
    l: &'a DMatrix<f64>,
    measured: Option<Vec<String>>,
    controls: Option<Vec<String>>,
    integral: Option<(Vec<String>, DMatrix<f64>)>,
}

impl<'a> Regulator<'a> {
    /// A regulator of `plant` with the state-feedback gain `k` (`m_u x n`,
    /// `u = -K xh`) and the estimator gain `l` (`n x p_y`, the predictor
    /// gain of [`dlqe`](super::dlqe) or the gain of [`lqe`](super::lqe)).
    /// By default every plant input is a control and every output is
    /// measured.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{StateSpace, control::Regulator};
    /// use nalgebra::DMatrix;
    ///
    /// // x' = -x + u + w, y = [x; 2x]
    /// let plant = StateSpace::new(
    ///     DMatrix::from_element(1, 1, -1.0),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
    ///     DMatrix::from_row_slice(2, 1, &[1.0, 2.0]),
    ///     DMatrix::zeros(2, 2),
    /// )?
    /// .with_names(["x"], ["u", "w"], ["y", "z"])?;
    /// let (k, l) = (DMatrix::from_element(1, 1, 2.0), DMatrix::from_element(1, 1, 3.0));
    /// // every input a control, every output measured: K is 2 x 1, L 1 x 2
    /// let k2 = DMatrix::from_row_slice(2, 1, &[2.0, 0.0]);
    /// let l2 = DMatrix::from_row_slice(1, 2, &[3.0, 0.0]);
    /// let ctrl = Regulator::new(&plant, &k2, &l2).build()?;
    /// assert_eq!(ctrl.input_names(), ["y", "z"]);
    /// assert_eq!(ctrl.output_names(), ["u", "w"]);
    /// # let _ = (k, l);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn new(plant: &'a StateSpace, k: &'a DMatrix<f64>, l: &'a DMatrix<f64>) -> Self {
        Self {
            plant,
            k,
            l,
            measured: None,
            controls: None,
            integral: None,
        }
    }

    /// The plant outputs the controller reads, in the order of the columns
    /// of `L`.
    #[must_use]
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{StateSpace, control::Regulator};
    /// use nalgebra::DMatrix;
    ///
    /// // x' = -x + u + w, y = [x; 2x]
    /// let plant = StateSpace::new(
    ///     DMatrix::from_element(1, 1, -1.0),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
    ///     DMatrix::from_row_slice(2, 1, &[1.0, 2.0]),
    ///     DMatrix::zeros(2, 2),
    /// )?
    /// .with_names(["x"], ["u", "w"], ["y", "z"])?;
    /// let (k, l) = (DMatrix::from_element(1, 1, 2.0), DMatrix::from_element(1, 1, 3.0));
    /// let ctrl = Regulator::new(&plant, &k, &l).inputs(&["u"]).measured(&["z"]).build()?;
    /// assert_eq!(ctrl.input_names(), ["z"]);
    /// // xh' = -xh + u + 3 (z - 2 xh), u = -2 xh
    /// assert_eq!(ctrl.a[(0, 0)], -1.0 - 6.0 - 2.0);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn measured(mut self, outputs: &[&str]) -> Self {
        self.measured = Some(outputs.iter().map(|s| (*s).to_owned()).collect());
        self
    }

    /// The plant inputs the controller drives, in the order of the rows of
    /// `K`; the others are disturbances the estimator does not know.
    #[must_use]
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{StateSpace, control::Regulator};
    /// use nalgebra::DMatrix;
    ///
    /// // x' = -x + u + w, y = [x; 2x]
    /// let plant = StateSpace::new(
    ///     DMatrix::from_element(1, 1, -1.0),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
    ///     DMatrix::from_row_slice(2, 1, &[1.0, 2.0]),
    ///     DMatrix::zeros(2, 2),
    /// )?
    /// .with_names(["x"], ["u", "w"], ["y", "z"])?;
    /// let (k, l) = (DMatrix::from_element(1, 1, 2.0), DMatrix::from_element(1, 1, 3.0));
    /// let ctrl = Regulator::new(&plant, &k, &l).inputs(&["u"]).measured(&["y"]).build()?;
    /// assert_eq!(ctrl.output_names(), ["u"]);
    /// assert_eq!(ctrl.c[(0, 0)], -2.0);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn inputs(mut self, controls: &[&str]) -> Self {
        self.controls = Some(controls.iter().map(|s| (*s).to_owned()).collect());
        self
    }

    /// Integral action on the measured outputs `outputs`, with the gain `ki`
    /// (`m_u x n_i`) of `u = -K xh - Ki xi` and `xi` the integral of
    /// `r - y_i` (MATLAB's `lqi` sign; see the module notes for the gain of
    /// a design on [`augment_integral`](super::augment_integral)).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`] (`"outputs"`) for an empty or repeated
    /// list; [`Error::UnknownName`] (`kind: "output"`) for a name the plant
    /// does not have; [`Error::NonFinite`] (`"Ki"`). Whether the outputs are
    /// measured and the shape of `Ki` are checked by [`build`](Self::build).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, StateSpace, control::Regulator};
    /// use nalgebra::DMatrix;
    ///
    /// let plant = StateSpace::new_discrete(
    ///     DMatrix::from_element(1, 1, 0.9),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::zeros(1, 1),
    ///     0.01,
    /// )?
    /// .with_names(["x"], ["u"], ["travel"])?;
    /// let (k, l, ki) = (DMatrix::from_element(1, 1, 0.5), DMatrix::from_element(1, 1, 0.4),
    ///                   DMatrix::from_element(1, 1, -0.2));
    /// let ctrl = Regulator::new(&plant, &k, &l).with_integral(&["travel"], &ki)?.build()?;
    /// assert_eq!(ctrl.input_names(), ["ref(travel)", "travel"]);
    /// // xi[k+1] = xi + ts (r - travel)
    /// assert_eq!((ctrl.b[(1, 0)], ctrl.b[(1, 1)], ctrl.a[(1, 1)]), (0.01, -0.01, 1.0));
    /// assert!(matches!(
    ///     Regulator::new(&plant, &k, &l).with_integral(&["speed"], &ki),
    ///     Err(Error::UnknownName { kind: "output", .. })
    /// ));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn with_integral(mut self, outputs: &[&str], ki: &DMatrix<f64>) -> Result<Self> {
        if outputs.is_empty() {
            return Err(Error::InvalidArgument {
                name: "outputs",
                reason: "integral action needs at least one output".to_owned(),
            });
        }
        if let Some(dup) = first_duplicate(outputs) {
            return Err(Error::InvalidArgument {
                name: "outputs",
                reason: format!(
                    "`{dup}` listed twice (two integrators of one output are uncontrollable)"
                ),
            });
        }
        for name in outputs {
            self.plant.output_index(name)?;
        }
        check::finite("Ki", ki)?;
        self.integral = Some((
            outputs.iter().map(|s| (*s).to_owned()).collect(),
            ki.clone(),
        ));
        Ok(self)
    }

    /// The controller as a named [`StateSpace`] with the plant's sampling
    /// time (see [`Regulator`] for its signals and the module notes for its
    /// matrices).
    ///
    /// # Errors
    ///
    /// * [`Error::UnknownName`] for a measured output or control input the
    ///   plant does not have; [`Error::InvalidArgument`] (`"measured"`,
    ///   `"inputs"`) for an empty or repeated list, (`"outputs"`) for an
    ///   integrated output that is not measured;
    /// * [`Error::Shape`] when `K` is not `m_u x n`, `L` not `n x p_y` or
    ///   `Ki` not `m_u x n_i`, naming `"K"`, `"L"`, `"Ki"`;
    /// * [`Error::NonFinite`] (`"K"`, `"L"`);
    /// * the errors of [`StateSpace::new`] for an edited invalid plant.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_model::{Error, StateSpace, control::Regulator};
    /// use nalgebra::DMatrix;
    ///
    /// // x' = -x + u + w, y = x: K = 2, L = 3, integral gain -1 on y
    /// let plant = StateSpace::new(
    ///     DMatrix::from_element(1, 1, -1.0),
    ///     DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
    ///     DMatrix::from_element(1, 1, 1.0),
    ///     DMatrix::zeros(1, 2),
    /// )?
    /// .with_names(["x"], ["u", "w"], ["y"])?;
    /// let (k, l) = (DMatrix::from_element(1, 1, 2.0), DMatrix::from_element(1, 1, 3.0));
    /// let ctrl = Regulator::new(&plant, &k, &l)
    ///     .inputs(&["u"])
    ///     .with_integral(&["y"], &DMatrix::from_element(1, 1, -1.0))?
    ///     .build()?;
    /// assert_eq!(ctrl.input_names(), ["ref(y)", "y"]);
    /// assert_eq!(ctrl.state_names(), ["est(x)", "int(y)"]);
    /// // xh' = (-1 - 3 - 2) xh + 1 xi + 3 y,  xi' = r - y,  u = -2 xh + xi
    /// assert_eq!(ctrl.a, DMatrix::from_row_slice(2, 2, &[-6.0, 1.0, 0.0, 0.0]));
    /// assert_eq!(ctrl.b, DMatrix::from_row_slice(2, 2, &[0.0, 3.0, 1.0, -1.0]));
    /// assert_eq!(ctrl.c, DMatrix::from_row_slice(1, 2, &[-2.0, 1.0]));
    ///
    /// let wrong = DMatrix::zeros(1, 2);
    /// let err = Regulator::new(&plant, &wrong, &l).inputs(&["u"]).build().unwrap_err();
    /// assert!(matches!(err, Error::Shape { what: "K", rows: 1, cols: 2, .. }));
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn build(&self) -> Result<StateSpace> {
        let plant = self.plant;
        plant.checked()?;
        let all_inputs: Vec<&str> = plant.input_names().iter().map(String::as_str).collect();
        let all_outputs: Vec<&str> = plant.output_names().iter().map(String::as_str).collect();
        let controls = self
            .controls
            .as_ref()
            .map_or(all_inputs, |c| c.iter().map(String::as_str).collect());
        let measured = self
            .measured
            .as_ref()
            .map_or(all_outputs, |c| c.iter().map(String::as_str).collect());
        let iu = indices("inputs", &controls, |n| plant.input_index(n))?;
        let iy = indices("measured", &measured, |n| plant.output_index(n))?;
        let n = plant.n_states();
        let (mu, py) = (iu.len(), iy.len());
        check::shape("K", self.k, mu, n)?;
        check::shape("L", self.l, n, py)?;
        check::finite("K", self.k)?;
        check::finite("L", self.l)?;
        let (integrated, ki) = match &self.integral {
            Some((names, ki)) => {
                let pos = names
                    .iter()
                    .map(|name| {
                        measured.iter().position(|m| m == name).ok_or_else(|| {
                            Error::InvalidArgument {
                                name: "outputs",
                                reason: format!(
                                    "`{name}` is integrated but not measured (measured: {})",
                                    measured.join(", ")
                                ),
                            }
                        })
                    })
                    .collect::<Result<Vec<_>>>()?;
                check::shape("Ki", ki, mu, pos.len())?;
                (pos, ki.clone())
            }
            None => (Vec::new(), DMatrix::zeros(mu, 0)),
        };
        let ni = integrated.len();
        let bu = plant.b.select_columns(&iu);
        let cy = plant.c.select_rows(&iy);
        let dyu = plant.d.select_rows(&iy).select_columns(&iu);
        let bt = &bu - self.l * &dyu;
        let (step, keep) = match plant.ts {
            Some(ts) => (ts, 1.0),
            None => (1.0, 0.0),
        };
        let mut a = DMatrix::zeros(n + ni, n + ni);
        a.view_mut((0, 0), (n, n))
            .copy_from(&(&plant.a - self.l * &cy - &bt * self.k));
        a.view_mut((0, n), (n, ni)).copy_from(&(-&bt * &ki));
        for i in 0..ni {
            a[(n + i, n + i)] = keep;
        }
        let mut b = DMatrix::zeros(n + ni, ni + py);
        b.view_mut((0, ni), (n, py)).copy_from(self.l);
        for (i, &j) in integrated.iter().enumerate() {
            b[(n + i, i)] = step;
            b[(n + i, ni + j)] = -step;
        }
        let mut c = DMatrix::zeros(mu, n + ni);
        c.view_mut((0, 0), (mu, n)).copy_from(&(-self.k));
        c.view_mut((0, n), (mu, ni)).copy_from(&(-&ki));
        let d = DMatrix::zeros(mu, ni + py);
        let names = Names {
            states: plant
                .state_names()
                .iter()
                .map(|s| format!("est({s})"))
                .chain(integrated.iter().map(|&j| format!("int({})", measured[j])))
                .collect(),
            inputs: integrated
                .iter()
                .map(|&j| format!("ref({})", measured[j]))
                .chain(measured.iter().map(|s| (*s).to_owned()))
                .collect(),
            outputs: controls.iter().map(|s| (*s).to_owned()).collect(),
        };
        let sys = match plant.ts {
            Some(ts) => StateSpace::new_discrete(a, b, c, d, ts)?,
            None => StateSpace::new(a, b, c, d)?,
        };
        sys.named(names)
    }
}

/// The positions of `names` by `index`, failing on an empty or repeated list.
fn indices(
    what: &'static str,
    names: &[&str],
    index: impl Fn(&str) -> Result<usize>,
) -> Result<Vec<usize>> {
    if names.is_empty() {
        return Err(Error::InvalidArgument {
            name: what,
            reason: "the list is empty".to_owned(),
        });
    }
    if let Some(dup) = first_duplicate(names) {
        return Err(Error::InvalidArgument {
            name: what,
            reason: format!("`{dup}` listed twice"),
        });
    }
    names.iter().map(|n| index(n)).collect()
}
