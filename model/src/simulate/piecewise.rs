//! Exact simulation of a model with end-stops: piecewise-linear, one linear
//! regime per set of stops in contact.
//!
//! A regime (which stops touch, and on which side) is a linear model: each
//! stop in contact adds its spring and damper on its deflection and a
//! constant force (its clearance times its stiffness). Its physical
//! realization `x' = A x + B e`, `x = [q; q']`, `e = [w; w'; u; 1]`, is
//! sampled exactly for an input linear between samples (`w'` constant over a
//! sample), as [`lsim_continuous`](super::lsim_continuous) with
//! [`InputHold::Linear`](super::InputHold::Linear): one product a sample
//! with the stacked matrix `[x[k+1]; y[k]] = S [x[k]; r[k]; r[k+1]; 1]`, `r`
//! the input record, built when the regime is first entered and kept.
//!
//! After each step the switching functions of every stop are tested at both
//! ends of the step: an open stop switches when its penetration `p` turns
//! positive, a stop in contact when its force `k p + c p'` falls to zero. A
//! sign change at the end of the step, or an interior maximum of the cubic
//! Hermite interpolant of a switching function that exceeds zero (confirmed
//! on the exact solution), locates an event in the step. Its time is found
//! by safeguarded Newton iteration on the exact solution inside the step,
//! the block exponential of `[[A, c0, c1], [0, 0, 0], [0, 1, 0]] t`
//! (`c0 + c1 t` the input term), to `1e-12` of the step; the step restarts
//! there in the new regime, exactly, with the same exponential.
//!
//! [`piecewise_loop`] runs the same steps with a discrete controller in the
//! loop: the measured outputs read at each sample, the controller's force
//! held over the sample (a constant input of the step, so still exact).

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector};

use super::kernel::{Block, Blocked, LANES};
use super::response;
use crate::linalg::eigen;
use crate::linalg::expm::expm;
use crate::second_order::checked::CheckedModel;
use crate::state_space::names::position;
use crate::{EndStop, Error, Result, SecondOrderModel, StateSpace, check};

/// Most switching events (contacts, releases and the silent passage of a
/// released stop back into its clearance) within one sample; beyond, the
/// stop chatters and the simulation fails with [`Error::Unsupported`].
///
/// ```
/// assert_eq!(lumped_model::simulate::MAX_EVENTS_PER_SAMPLE, 32);
/// ```
pub const MAX_EVENTS_PER_SAMPLE: usize = 32;

/// Relative tolerance of an event time, as a fraction of the step.
const EVENT_TOLERANCE: f64 = 1e-12;

/// Largest `|lambda| ts` of a regime's poles: a step must resolve every
/// regime (a quarter of a period of its fastest mode at most), or a whole
/// contact could fall between two samples unseen.
const FASTEST: f64 = std::f64::consts::FRAC_PI_2;

/// What happened at a [`ContactEvent`].
///
/// ```
/// use lumped_model::simulate::ContactKind;
/// assert_ne!(ContactKind::Contact, ContactKind::Release);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ContactKind {
    /// The stop starts pushing: the penetration turns positive (or, after a
    /// damped release, the force `k p + c p'` turns positive again).
    Contact,
    /// The stop lets go: its force `k p + c p'` falls to zero.
    Release,
}

/// Which side of its clearance a stop acts on.
///
/// ```
/// use lumped_model::simulate::StopSide;
/// assert_ne!(StopSide::Upper, StopSide::Lower);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StopSide {
    /// Beyond `d = upper`: the stop pushes the deflection down.
    Upper,
    /// Below `d = -lower`: the stop pushes the deflection up.
    Lower,
}

impl StopSide {
    fn sign(self) -> f64 {
        match self {
            Self::Upper => 1.0,
            Self::Lower => -1.0,
        }
    }
}

/// A contact or release of an end-stop, located on the exact solution.
///
/// ```
/// use lumped_model::simulate::{ContactEvent, ContactKind, StopSide};
/// let e = ContactEvent { time: 0.25, element: "stop".into(), kind: ContactKind::Contact, side: StopSide::Upper };
/// assert_eq!(e.kind, ContactKind::Contact);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ContactEvent {
    /// Time of the event (s).
    pub time: f64,
    /// Name of the stop ([`EndStop::name`]).
    pub element: String,
    /// Contact or release.
    pub kind: ContactKind,
    /// The side of the clearance.
    pub side: StopSide,
}

/// What one stop did over a [`piecewise`] simulation.
///
/// ```
/// use lumped_model::simulate::StopSummary;
/// let s = StopSummary { name: "stop".into(), contacts: 0, peak_penetration: 0.0, peak_force: 0.0 };
/// assert_eq!(s.contacts, 0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StopSummary {
    /// Name of the stop.
    pub name: String,
    /// Number of [`ContactKind::Contact`] events (impacts), both sides.
    pub contacts: usize,
    /// Largest penetration beyond the clearance at the samples and events
    /// (m; zero if the stop never passed its clearance).
    pub peak_penetration: f64,
    /// Largest contact force at the samples and events (N; zero without contact).
    pub peak_force: f64,
}

/// The response of a model with end-stops ([`piecewise`]).
///
/// # Examples
///
/// ```
/// use lumped_model::{EndStop, SecondOrderSystem, simulate};
/// use nalgebra::DMatrix;
///
/// // a unit mass on a unit spring, a 0.2 N force step, a stop 0.3 beyond rest
/// let sys = SecondOrderSystem::new(DMatrix::identity(1, 1), DMatrix::zeros(1, 1), DMatrix::identity(1, 1))?
///     .with_force_inputs(["f"], DMatrix::identity(1, 1))?
///     .with_end_stops([EndStop::symmetric("stop", vec![1.0], vec![], 1.0e3, 5.0, 0.3)])?;
/// let r = simulate::piecewise(&sys, 0.01, &DMatrix::from_element(1, 1000, 0.2))?;
/// // free, x = 0.2 (1 - cos t) would peak at 0.4; it meets the stop at t = 2 pi / 3
/// let first = &r.events()[0];
/// assert!((first.time - 2.0 * std::f64::consts::FRAC_PI_3).abs() < 1e-12);
/// // at 0.17 m/s into a 1000 N/m stop: about 5 mm of penetration
/// let peak = r.output("q0")?.iter().fold(0.0_f64, |m, x| m.max(*x));
/// assert!(peak > 0.3 && peak < 0.31, "{peak}");
/// assert!(r.stops()[0].peak_force > 4.0);
/// assert_eq!(r.contact_force("stop")?.len(), r.len());
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseResponse {
    time: DVector<f64>,
    states: DMatrix<f64>,
    output_names: Vec<String>,
    /// Output-major: output `i` is `outputs[i N .. (i + 1) N]`.
    outputs: Vec<f64>,
    stop_names: Vec<String>,
    /// Stop-major, as `outputs`.
    forces: Vec<f64>,
    events: Vec<ContactEvent>,
    summaries: Vec<StopSummary>,
    input_names: Vec<String>,
    /// Sample-major: sample `k` is `inputs[k m .. (k + 1) m]`.
    inputs: Vec<f64>,
}

impl PiecewiseResponse {
    /// Sample times `k ts` (s).
    pub fn time(&self) -> &DVector<f64> {
        &self.time
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are no samples (never: a record has at least one).
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The states `x = [q; q']` at every sample, `2n x N`.
    pub fn states(&self) -> &DMatrix<f64> {
        &self.states
    }

    /// The names of the outputs, in the model's order.
    pub fn output_names(&self) -> &[String] {
        &self.output_names
    }

    /// The output `name` at every sample.
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] (`kind: "output"`) listing the outputs.
    ///
    /// ```
    /// # use lumped_model::{SecondOrderSystem, simulate}; use nalgebra::DMatrix;
    /// # let sys = SecondOrderSystem::new(DMatrix::identity(1, 1), DMatrix::zeros(1, 1), DMatrix::identity(1, 1))?
    /// #     .with_force_inputs(["f"], DMatrix::identity(1, 1))?;
    /// let r = simulate::piecewise(&sys, 0.1, &DMatrix::zeros(1, 2))?;
    /// assert_eq!(r.output("q0")?, [0.0, 0.0]);
    /// assert!(r.output("x").is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn output(&self, name: &str) -> Result<&[f64]> {
        let n = self.len();
        let i = position("output", &self.output_names, name)?;
        Ok(&self.outputs[i * n..(i + 1) * n])
    }

    /// The contact force of the stop `name` at every sample (N, zero while open).
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] (`kind: "end-stop"`) listing the stops.
    ///
    /// ```
    /// # use lumped_model::{EndStop, SecondOrderSystem, simulate}; use nalgebra::DMatrix;
    /// # let sys = SecondOrderSystem::new(DMatrix::identity(1, 1), DMatrix::zeros(1, 1), DMatrix::identity(1, 1))?
    /// #     .with_force_inputs(["f"], DMatrix::identity(1, 1))?
    /// #     .with_end_stops([EndStop::symmetric("stop", vec![1.0], vec![], 100.0, 0.0, 0.5)])?;
    /// let r = simulate::piecewise(&sys, 0.1, &DMatrix::zeros(1, 3))?;
    /// assert_eq!(r.contact_force("stop")?, [0.0, 0.0, 0.0]);
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn contact_force(&self, name: &str) -> Result<&[f64]> {
        let n = self.len();
        let i = position("end-stop", &self.stop_names, name)?;
        Ok(&self.forces[i * n..(i + 1) * n])
    }

    /// Every contact and release, in time order.
    pub fn events(&self) -> &[ContactEvent] {
        &self.events
    }

    /// The input `name` at every sample: the record given, and for
    /// [`piecewise_loop`] the forces the controller computed (held from
    /// each sample to the next).
    ///
    /// # Errors
    ///
    /// [`Error::UnknownName`] (`kind: "input"`) listing the inputs.
    ///
    /// ```
    /// # use lumped_model::{SecondOrderSystem, simulate}; use nalgebra::DMatrix;
    /// # let sys = SecondOrderSystem::new(DMatrix::identity(1, 1), DMatrix::zeros(1, 1), DMatrix::identity(1, 1))?
    /// #     .with_force_inputs(["f"], DMatrix::identity(1, 1))?;
    /// let r = simulate::piecewise(&sys, 0.1, &DMatrix::from_row_slice(1, 2, &[1.0, 2.0]))?;
    /// assert_eq!(r.input("f")?, [1.0, 2.0]);
    /// assert!(r.input("g").is_err());
    /// # Ok::<(), lumped_model::Error>(())
    /// ```
    pub fn input(&self, name: &str) -> Result<Vec<f64>> {
        let m = self.input_names.len();
        let i = position("input", &self.input_names, name)?;
        Ok(self.inputs.iter().skip(i).step_by(m).copied().collect())
    }

    /// One summary per stop, in the model's order.
    pub fn stops(&self) -> &[StopSummary] {
        &self.summaries
    }
}

/// The state of one stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum StopState {
    /// Within the clearance.
    Open,
    /// Past the clearance on a side without pushing (after a damped release:
    /// `k p + c p' <= 0` with `p > 0`).
    Inside(StopSide),
    /// Pushing on a side.
    Contact(StopSide),
}

impl StopState {
    fn code(self) -> u8 {
        match self {
            Self::Open | Self::Inside(_) => 0,
            Self::Contact(StopSide::Upper) => 1,
            Self::Contact(StopSide::Lower) => 2,
        }
    }
}

/// A stop as the simulation uses it.
struct Stop {
    g: Vec<f64>,
    h: Vec<f64>,
    /// The nonzero entries of `g` and `h`, `(index, coefficient)`: a stop's
    /// deflection is read at both ends of every step.
    g_nz: Vec<(usize, f64)>,
    h_nz: Vec<(usize, f64)>,
    k: f64,
    c: f64,
    upper: f64,
    lower: f64,
}

impl Stop {
    fn new(spec: &EndStop) -> Self {
        let nonzero = |v: &[f64]| -> Vec<(usize, f64)> {
            v.iter()
                .copied()
                .enumerate()
                .filter(|(_, c)| *c != 0.0)
                .collect()
        };
        Self {
            g: spec.q.clone(),
            h: spec.w.clone(),
            g_nz: nonzero(&spec.q),
            h_nz: nonzero(&spec.w),
            k: spec.k,
            c: spec.c,
            upper: spec.upper,
            lower: spec.lower,
        }
    }

    fn gap(&self, side: StopSide) -> f64 {
        match side {
            StopSide::Upper => self.upper,
            StopSide::Lower => self.lower,
        }
    }
}

/// One linear regime.
struct Regime {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    stacked: Blocked,
    /// Per stop: `g' q'' = acc_x . x + acc_e . e`.
    acc_x: Vec<Vec<f64>>,
    acc_e: Vec<Vec<f64>>,
}

/// The switching function a stop watches, and what a zero crossing does.
#[derive(Debug, Clone, Copy)]
enum Watch {
    /// `p` turns positive: contact.
    Penetration(StopSide),
    /// `k p + c p'` turns positive (from `Inside`): contact.
    Force(StopSide),
    /// `p` turns negative (from `Inside`): back within the clearance, silently.
    Clear(StopSide),
    /// `k p + c p'` turns negative: release.
    Release(StopSide),
}

/// An event located in a step: the stop, what it watched, the time in the
/// step and the exact state there.
type Located = (usize, Watch, f64, Vec<f64>);

/// The kinematics of a point inside a step.
struct Point<'a> {
    x: &'a [f64],
    /// `e(t) = [w; w'; u; 1]`.
    e: &'a [f64],
}

/// The length of an input record with `rows` rows (laid out as `layout`),
/// or the shape or finiteness error naming it.
fn checked_record(
    what: &'static str,
    record: &DMatrix<f64>,
    rows: usize,
    layout: &str,
) -> Result<usize> {
    if record.nrows() != rows || record.ncols() == 0 {
        return Err(Error::Shape {
            what,
            expected: format!("{rows} rows ({layout}) and at least one column"),
            rows: record.nrows(),
            cols: record.ncols(),
        });
    }
    check::finite(what, record)?;
    Ok(record.ncols())
}

/// Simulates `model` with its end-stops exactly ([`SecondOrderModel::end_stops`]),
/// from rest (`q = q' = 0`), for the input record `inputs` (one row per
/// input, the displacement inputs then the forces as
/// [`proper_input_names`](SecondOrderModel::proper_input_names) orders them;
/// one column per sample at `t_k = k ts`), linear between samples.
///
/// Between events the solution is exact (the block exponential of each
/// regime, built when first entered: at most `3^s` of them for `s` stops);
/// contacts and releases are located on the exact solution to `1e-12` of
/// the step and the step restarts there. Outputs are sampled in the regime
/// in force at each sample; the rate `w'` of an output at sample `k` is that
/// of the step starting there (at the last sample, of the step ending there).
/// A model without stops gives the response of
/// [`lsim_continuous`](super::lsim_continuous) with linear hold, to rounding.
///
/// An event is found if its switching function changes sign over a step, or
/// if the cubic Hermite interpolant of the function through the values and
/// slopes at the ends of the step rises above zero inside it (a graze). A
/// graze shallower than that interpolant's error, of order
/// `(omega ts)^4 / 384` of the deflection's amplitude for a mode `omega`,
/// can be missed.
///
/// # Errors
///
/// [`Error::InvalidArgument`] for `ts` not positive and finite or for a bad
/// stop (as [`SecondOrderSystem::with_end_stops`](crate::SecondOrderSystem::with_end_stops)),
/// [`Error::Shape`] (`"inputs"`) unless `inputs` has one row per input and
/// at least one column, [`Error::NonFinite`] for `inputs`,
/// [`Error::TooLarge`] for a record beyond the memory budget, the errors of
/// [`SecondOrderModel::physical`] for the model, [`Error::Unsupported`] when
/// more than [`MAX_EVENTS_PER_SAMPLE`] events fall in one sample (a stop
/// chattering) or the response overflows.
///
/// # Examples
///
/// A mass on a spring, pushed by a constant force, meets a stop:
///
/// ```
/// use lumped_model::{EndStop, SecondOrderSystem, simulate::{self, ContactKind}};
/// use nalgebra::DMatrix;
///
/// // x'' + x = f, stop beyond x = 0.5 (stiffness 100, no damping)
/// let sys = SecondOrderSystem::new(DMatrix::identity(1, 1), DMatrix::zeros(1, 1), DMatrix::identity(1, 1))?
///     .with_force_inputs(["f"], DMatrix::identity(1, 1))?
///     .with_end_stops([EndStop::symmetric("stop", vec![1.0], vec![], 100.0, 0.0, 0.5)])?;
/// let r = simulate::piecewise(&sys, 0.01, &DMatrix::from_element(1, 300, 1.0))?;
/// // free: x = 1 - cos t reaches 0.5 at t = pi/3
/// let first = &r.events()[0];
/// assert_eq!(first.kind, ContactKind::Contact);
/// assert!((first.time - std::f64::consts::FRAC_PI_3).abs() < 1e-12);
/// // it bounces off: the stop lets go again, and x stays below 0.5 + 0.1
/// assert_eq!(r.events()[1].kind, ContactKind::Release);
/// assert!(r.output("q0")?.iter().all(|x| *x < 0.6));
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn piecewise<S: SecondOrderModel + ?Sized>(
    model: &S,
    ts: f64,
    inputs: &DMatrix<f64>,
) -> Result<PiecewiseResponse> {
    check::sampling_time(ts)?;
    let base = CheckedModel::new(model)?;
    let specs = model.end_stops();
    let (n, n_w, n_u) = (base.n(), base.kw.ncols(), base.fu.ncols());
    crate::second_order::check_end_stops(&specs, n, n_w)?;
    let n_in = n_w + n_u;
    let len = checked_record("inputs", inputs, n_in, "displacement inputs, then forces")?;
    let p = base.out.n_outputs();
    response::budget(2 * n, n_in, p + specs.len(), len as u128)?;
    let stops: Vec<Stop> = specs.iter().map(Stop::new).collect();
    let mut sim = Simulation {
        base: &base,
        stops: &stops,
        names: &specs,
        h: ts,
        regimes: Vec::new(),
        index: HashMap::new(),
        max_events: MAX_EVENTS_PER_SAMPLE,
        input_names: model.proper_input_names(),
    };
    sim.run(inputs)
}

/// Simulates `model` with its end-stops exactly, as [`piecewise`], in a
/// sampled-data loop with the discrete `controller`: at each sample
/// `t_k = k ts` the controller reads the model's outputs `measured` (`y[k]`,
/// sampled in the regime in force), gives `u[k] = C z[k] + D y[k]` and
/// steps `z[k+1] = A z[k] + B y[k]`; `u[k]` drives the force inputs
/// `controls` and is held constant until the next sample (zero-order hold,
/// as a DAC does). From rest, controller state zero.
///
/// The connection is by order: controller input `i` reads the output
/// `measured[i]`, controller output `j` drives the force input
/// `controls[j]` (the controller's own signal names are not used, so any
/// controller whose sizes match can be closed around any outputs).
/// `disturbances` holds the other inputs, one row each in the order of
/// [`proper_input_names`](SecondOrderModel::proper_input_names) with the
/// controls left out, linear between samples as in [`piecewise`].
///
/// Within a sample the held force is an input like any other, so the
/// simulation is exact between events and every event is located as in
/// [`piecewise`]; a model without stops gives the response of the
/// ZOH-discretized loop to rounding. [`PiecewiseResponse::input`] returns
/// the forces the controller computed.
///
/// # Errors
///
/// Those of [`piecewise`] (with `"disturbances"` for the record's shape);
/// [`Error::InvalidArgument`] with `name: "controller"` unless the
/// controller is discrete with sampling time `ts` (to `1e-9` relative) or
/// if a measured output depends directly on a control while the
/// controller has feedthrough (an algebraic loop), with `name: "measured"`
/// or `"controls"` for a count other than the controller's inputs or
/// outputs or for a name repeated; [`Error::UnknownName`] with
/// `kind: "output"` for a measured name the model lacks and
/// `kind: "force input"` for a control that is not a force input.
///
/// # Examples
///
/// A unit mass on a unit spring under a 0.2 N force with a stop at 0.3,
/// and a proportional controller `u = -2 x` measured on `q0`: the stiffer
/// loop settles at `0.2 / 3` and never reaches the stop.
///
/// ```
/// use lumped_model::{EndStop, SecondOrderSystem, StateSpace, simulate};
/// use nalgebra::DMatrix;
///
/// let sys = SecondOrderSystem::new(DMatrix::identity(1, 1), DMatrix::from_element(1, 1, 1.0), DMatrix::identity(1, 1))?
///     .with_force_inputs(["f", "u"], DMatrix::from_row_slice(1, 2, &[1.0, 1.0]))?
///     .with_end_stops([EndStop::symmetric("stop", vec![1.0], vec![], 1.0e3, 5.0, 0.3)])?;
/// // a static gain: no state
/// let gain = StateSpace::new_discrete(DMatrix::zeros(0, 0), DMatrix::zeros(0, 1), DMatrix::zeros(1, 0), DMatrix::from_element(1, 1, -2.0), 0.01)?;
/// let r = simulate::piecewise_loop(&sys, 0.01, &DMatrix::from_element(1, 4000, 0.2), &gain, &["q0"], &["u"])?;
/// assert!(r.events().is_empty());
/// let x = r.output("q0")?;
/// assert!((x[3999] - 0.2 / 3.0).abs() < 1e-6);
/// assert!((r.input("u")?[3999] + 0.4 / 3.0).abs() < 1e-6);
/// // the controller's sampling time must be the step
/// assert!(simulate::piecewise_loop(&sys, 0.02, &DMatrix::from_element(1, 10, 0.2), &gain, &["q0"], &["u"]).is_err());
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn piecewise_loop<S: SecondOrderModel + ?Sized>(
    model: &S,
    ts: f64,
    disturbances: &DMatrix<f64>,
    controller: &StateSpace,
    measured: &[&str],
    controls: &[&str],
) -> Result<PiecewiseResponse> {
    check::sampling_time(ts)?;
    match controller.ts {
        Some(t) if (t - ts).abs() <= 1e-9 * ts => {}
        other => {
            return Err(Error::InvalidArgument {
                name: "controller",
                reason: format!(
                    "must be discrete with the simulation step ts = {ts} s (has {})",
                    other.map_or("none: continuous".to_owned(), |t| format!("ts = {t} s"))
                ),
            });
        }
    }
    let base = CheckedModel::new(model)?;
    let specs = model.end_stops();
    let (n, n_w, n_u) = (base.n(), base.kw.ncols(), base.fu.ncols());
    crate::second_order::check_end_stops(&specs, n, n_w)?;
    let n_in = n_w + n_u;
    let names = model.proper_input_names();
    let distinct = |list: &[&str]| (1..list.len()).all(|i| !list[..i].contains(&list[i]));
    if measured.len() != controller.n_inputs() || !distinct(measured) {
        return Err(Error::InvalidArgument {
            name: "measured",
            reason: format!(
                "{} distinct outputs, one per controller input (got {:?})",
                controller.n_inputs(),
                measured
            ),
        });
    }
    if controls.len() != controller.n_outputs() || !distinct(controls) {
        return Err(Error::InvalidArgument {
            name: "controls",
            reason: format!(
                "{} distinct force inputs, one per controller output (got {:?})",
                controller.n_outputs(),
                controls
            ),
        });
    }
    let measured_idx = measured
        .iter()
        .map(|m| position("output", &base.output_names, m))
        .collect::<Result<Vec<usize>>>()?;
    let controls_idx = controls
        .iter()
        .map(|c| position("force input", &names[n_w..], c).map(|j| n_w + j))
        .collect::<Result<Vec<usize>>>()?;
    // direct feedthrough of the controls to the measured outputs
    let out = &base.out;
    let feed = &out.u + &out.a * base.solve(&base.fu);
    let direct = measured_idx
        .iter()
        .any(|&o| controls_idx.iter().any(|&j| feed[(o, j - n_w)] != 0.0));
    if direct && controller.d.iter().any(|v| *v != 0.0) {
        return Err(Error::InvalidArgument {
            name: "controller",
            reason: "a measured output depends directly on a control and the controller has feedthrough: an algebraic loop; measure a displacement or velocity, or give the controller a delay".to_owned(),
        });
    }
    let rows = n_in - controls.len();
    let len = checked_record(
        "disturbances",
        disturbances,
        rows,
        "the inputs other than the controls, displacements then forces",
    )?;
    let p = out.n_outputs();
    response::budget(2 * n, n_in, p + specs.len(), len as u128)?;
    let free: Vec<usize> = (0..n_in).filter(|i| !controls_idx.contains(i)).collect();
    let mut record = vec_zeros(n_in.saturating_mul(len))?;
    for k in 0..len {
        for (r, &row) in free.iter().enumerate() {
            record[k * n_in + row] = disturbances[(r, k)];
        }
    }
    let control = Control {
        a: controller.a.clone(),
        b: controller.b.clone(),
        c: controller.c.clone(),
        d: controller.d.clone(),
        z: DVector::zeros(controller.n_states()),
        y: DVector::zeros(measured.len()),
        measured: measured_idx,
        controls: controls_idx,
    };
    let stops: Vec<Stop> = specs.iter().map(Stop::new).collect();
    let mut sim = Simulation {
        base: &base,
        stops: &stops,
        names: &specs,
        h: ts,
        regimes: Vec::new(),
        index: HashMap::new(),
        max_events: MAX_EVENTS_PER_SAMPLE,
        input_names: names,
    };
    sim.run_loop(record, len, Some(control))
}

/// The model, its stops and the regimes built so far.
struct Simulation<'a> {
    base: &'a CheckedModel,
    stops: &'a [Stop],
    names: &'a [EndStop],
    h: f64,
    regimes: Vec<Regime>,
    index: HashMap<Vec<u8>, usize>,
    /// Most events within one sample ([`MAX_EVENTS_PER_SAMPLE`]).
    max_events: usize,
    /// Names of the input record's rows.
    input_names: Vec<String>,
}

/// The discrete controller of [`piecewise_loop`] as the simulation runs it.
struct Control {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    /// Controller state.
    z: DVector<f64>,
    /// Measured outputs at the current sample.
    y: DVector<f64>,
    /// Output index (in the model's order) of each controller input.
    measured: Vec<usize>,
    /// Row of the input record (displacements then forces) each controller
    /// output drives.
    controls: Vec<usize>,
}

/// The data of one step: `e(t) = e0 + t e1`.
struct StepInput {
    e0: Vec<f64>,
    e1: Vec<f64>,
}

impl Simulation<'_> {
    fn n2(&self) -> usize {
        2 * self.base.n()
    }

    /// The regime of the stop states, built on first use.
    fn regime(&mut self, states: &[StopState]) -> Result<usize> {
        let key: Vec<u8> = states.iter().map(|s| s.code()).collect();
        if let Some(&i) = self.index.get(&key) {
            return Ok(i);
        }
        let regime = self.build(states)?;
        self.regimes.push(regime);
        let i = self.regimes.len() - 1;
        self.index.insert(key, i);
        Ok(i)
    }

    fn build(&self, states: &[StopState]) -> Result<Regime> {
        let base = self.base;
        let (n, n_w, n_u) = (base.n(), base.kw.ncols(), base.fu.ncols());
        let (mut k, mut c, mut kw, mut cw) = (
            base.k.clone(),
            base.c.clone(),
            base.kw.clone(),
            base.cw.clone(),
        );
        let mut f0 = DMatrix::zeros(n, 1);
        for (stop, state) in self.stops.iter().zip(states) {
            let StopState::Contact(side) = *state else {
                continue;
            };
            let g = DVector::from_column_slice(&stop.g);
            let hv = DVector::from_column_slice(&stop.h);
            k += stop.k * &g * g.transpose();
            c += stop.c * &g * g.transpose();
            kw += stop.k * &g * hv.transpose();
            cw += stop.c * &g * hv.transpose();
            let offset = side.sign() * stop.k * stop.gap(side);
            for i in 0..n {
                f0[(i, 0)] += offset * stop.g[i];
            }
        }
        let me = 2 * n_w + n_u + 1;
        let mut rhs = DMatrix::zeros(n, me);
        rhs.view_mut((0, 0), (n, n_w)).copy_from(&(-&kw));
        rhs.view_mut((0, n_w), (n, n_w)).copy_from(&(-&cw));
        rhs.view_mut((0, 2 * n_w), (n, n_u)).copy_from(&base.fu);
        rhs.view_mut((0, me - 1), (n, 1)).copy_from(&f0);
        let mk = base.solve(&k);
        let mc = base.solve(&c);
        let mb = base.solve(&rhs);
        let n2 = 2 * n;
        let mut a = DMatrix::zeros(n2, n2);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&mk));
        a.view_mut((n, n), (n, n)).copy_from(&(-&mc));
        let mut b = DMatrix::zeros(n2, me);
        b.view_mut((n, 0), (n, me)).copy_from(&mb);
        if !self.stops.is_empty() {
            let poles = eigen::eigenvalues(&a, eigen::Order::DecreasingModulus)?;
            let fastest = eigen::spectral_radius(&poles);
            if fastest * self.h > FASTEST {
                return Err(Error::InvalidArgument {
                    name: "ts",
                    reason: format!(
                        "the step {} s does not resolve a regime of the end-stops: its fastest pole has modulus {fastest:.4e} rad/s, more than pi/2 per step; sample at ts <= {:.3e} s",
                        self.h,
                        FASTEST / fastest
                    ),
                });
            }
        }
        let out = &base.out;
        let p = out.n_outputs();
        let mut c_out = DMatrix::zeros(p, n2);
        c_out
            .view_mut((0, 0), (p, n))
            .copy_from(&(&out.q - &out.a * &mk));
        c_out
            .view_mut((0, n), (p, n))
            .copy_from(&(&out.v - &out.a * &mc));
        let mut d_out = &out.a * &mb;
        for i in 0..p {
            for j in 0..n_w {
                d_out[(i, j)] += out.w[(i, j)];
                d_out[(i, n_w + j)] += out.wd[(i, j)];
            }
            for j in 0..n_u {
                d_out[(i, 2 * n_w + j)] += out.u[(i, j)];
            }
        }
        // exact first-order-hold sampling: exp([[A, B, 0], [0, 0, I/h], [0, 0, 0]] h)
        let h = self.h;
        let size = n2 + 2 * me;
        let mut g = DMatrix::zeros(size, size);
        g.view_mut((0, 0), (n2, n2)).copy_from(&(&a * h));
        g.view_mut((0, n2), (n2, me)).copy_from(&(&b * h));
        g.view_mut((n2, n2 + me), (me, me)).fill_with_identity();
        let e = expm(&g)?;
        let phi = e.view((0, 0), (n2, n2));
        let g0 = e.view((0, n2), (n2, me));
        let g1 = e.view((0, n2 + me), (n2, me));
        let n_in = n_w + n_u;
        let cols = n2 + 2 * n_in + 1;
        let entry = |i: usize, j: usize| -> f64 {
            if i < n2 {
                if j < n2 {
                    return phi[(i, j)];
                }
                let jj = j - n2;
                if jj < n_in {
                    // r[k]
                    return if jj < n_w {
                        g0[(i, jj)] - g0[(i, n_w + jj)] / h - g1[(i, jj)]
                    } else {
                        let u = jj - n_w;
                        g0[(i, 2 * n_w + u)] - g1[(i, 2 * n_w + u)]
                    };
                }
                let jj = jj - n_in;
                if jj < n_in {
                    // r[k + 1]
                    return if jj < n_w {
                        g0[(i, n_w + jj)] / h + g1[(i, jj)]
                    } else {
                        g1[(i, 2 * n_w + jj - n_w)]
                    };
                }
                return g0[(i, me - 1)];
            }
            let o = i - n2;
            if j < n2 {
                return c_out[(o, j)];
            }
            let jj = j - n2;
            if jj < n_in {
                return if jj < n_w {
                    d_out[(o, jj)] - d_out[(o, n_w + jj)] / h
                } else {
                    d_out[(o, 2 * n_w + jj - n_w)]
                };
            }
            let jj = jj - n_in;
            if jj < n_in {
                return if jj < n_w {
                    d_out[(o, n_w + jj)] / h
                } else {
                    0.0
                };
            }
            d_out[(o, me - 1)]
        };
        let stacked = Blocked::new(n2 + p, cols, entry);
        if !stacked.all_finite() {
            return Err(Error::Unsupported {
                reason: "the sampled regime of an end-stop overflows f64".to_owned(),
            });
        }
        let mut acc_x = Vec::with_capacity(self.stops.len());
        let mut acc_e = Vec::with_capacity(self.stops.len());
        for stop in self.stops {
            let ax = (0..n2)
                .map(|j| (0..n).map(|i| stop.g[i] * a[(n + i, j)]).sum())
                .collect();
            let ae = (0..me)
                .map(|j| (0..n).map(|i| stop.g[i] * b[(n + i, j)]).sum())
                .collect();
            acc_x.push(ax);
            acc_e.push(ae);
        }
        Ok(Regime {
            a,
            b,
            stacked,
            acc_x,
            acc_e,
        })
    }

    /// The exact state at `t + dt` from `x` at `t` within a step, in regime `r`.
    fn advance(&self, r: usize, x: &[f64], t: f64, dt: f64, input: &StepInput) -> Result<Vec<f64>> {
        let reg = &self.regimes[r];
        let n2 = self.n2();
        let et: Vec<f64> = input
            .e0
            .iter()
            .zip(&input.e1)
            .map(|(a, b)| a + t * b)
            .collect();
        let c0 = &reg.b * DVector::from_column_slice(&et);
        let c1 = &reg.b * DVector::from_column_slice(&input.e1);
        let mut g = DMatrix::zeros(n2 + 2, n2 + 2);
        g.view_mut((0, 0), (n2, n2)).copy_from(&(&reg.a * dt));
        for i in 0..n2 {
            g[(i, n2)] = c0[i] * dt;
            g[(i, n2 + 1)] = c1[i] * dt;
        }
        g[(n2 + 1, n2)] = dt;
        let e = expm(&g)?;
        Ok((0..n2)
            .map(|i| (0..n2).map(|j| e[(i, j)] * x[j]).sum::<f64>() + e[(i, n2)])
            .collect())
    }

    /// The switching functions a stop in `state` watches.
    fn watches(&self, stop: &Stop, state: StopState) -> [Option<Watch>; 2] {
        match state {
            StopState::Open => [
                stop.upper
                    .is_finite()
                    .then_some(Watch::Penetration(StopSide::Upper)),
                stop.lower
                    .is_finite()
                    .then_some(Watch::Penetration(StopSide::Lower)),
            ],
            StopState::Inside(side) => [Some(Watch::Force(side)), Some(Watch::Clear(side))],
            StopState::Contact(side) => [Some(Watch::Release(side)), None],
        }
    }

    /// `(p, p', p'')` of stop `i` on `side` at a point, `p''` only if asked.
    fn kinematics(&self, r: usize, i: usize, side: StopSide, at: &Point, acc: bool) -> [f64; 3] {
        let stop = &self.stops[i];
        let n = self.base.n();
        let n_w = stop.h.len();
        let (q, v) = at.x.split_at(n);
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let sparse = |a: &[(usize, f64)], b: &[f64]| a.iter().map(|(j, c)| c * b[*j]).sum::<f64>();
        let (w, wd) = at.e[..2 * n_w].split_at(n_w);
        let d = sparse(&stop.g_nz, q) + sparse(&stop.h_nz, w);
        let dv = sparse(&stop.g_nz, v) + sparse(&stop.h_nz, wd);
        let sign = side.sign();
        let da = if acc {
            let reg = &self.regimes[r];
            dot(&reg.acc_x[i], at.x) + dot(&reg.acc_e[i], at.e)
        } else {
            0.0
        };
        [sign * d - stop.gap(side), sign * dv, sign * da]
    }

    /// A switching function and its rate at a point.
    fn switching(&self, r: usize, i: usize, watch: Watch, at: &Point) -> (f64, f64) {
        let stop = &self.stops[i];
        match watch {
            Watch::Penetration(side) => {
                let [p, pv, _] = self.kinematics(r, i, side, at, false);
                (p, pv)
            }
            Watch::Clear(side) => {
                let [p, pv, _] = self.kinematics(r, i, side, at, false);
                (-p, -pv)
            }
            Watch::Force(side) | Watch::Release(side) => {
                let [p, pv, pa] = self.kinematics(r, i, side, at, true);
                let f = stop.k * p + stop.c * pv;
                let fv = stop.k * pv + stop.c * pa;
                if matches!(watch, Watch::Force(_)) {
                    (f, fv)
                } else {
                    (-f, -fv)
                }
            }
        }
    }

    /// The contact force and penetration of stop `i` at a point.
    fn force(&self, r: usize, i: usize, state: StopState, at: &Point) -> (f64, f64) {
        let stop = &self.stops[i];
        let (pu, pl) = (
            self.kinematics(r, i, StopSide::Upper, at, false),
            self.kinematics(r, i, StopSide::Lower, at, false),
        );
        let pen = pu[0].max(pl[0]).max(0.0);
        match state {
            StopState::Contact(side) => {
                let [p, pv, _] = if side == StopSide::Upper { pu } else { pl };
                ((stop.k * p + stop.c * pv).max(0.0), pen)
            }
            _ => (0.0, pen),
        }
    }

    fn run(&mut self, inputs: &DMatrix<f64>) -> Result<PiecewiseResponse> {
        self.run_loop(inputs.as_slice().to_vec(), inputs.ncols(), None)
    }

    /// The simulation over `record` (`n_in x len`, column-major), with the
    /// forces `control.controls` (rows of `record`, zero there on entry)
    /// written at each sample from the controller and held over the sample.
    fn run_loop(
        &mut self,
        mut record: Vec<f64>,
        len: usize,
        mut control: Option<Control>,
    ) -> Result<PiecewiseResponse> {
        let base = self.base;
        let (n, n_w, n_u) = (base.n(), base.kw.ncols(), base.fu.ncols());
        let n2 = 2 * n;
        let n_in = n_w + n_u;
        let p = base.out.n_outputs();
        let s = self.stops.len();
        let h = self.h;
        macro_rules! column {
            ($k:expr) => {
                &record[$k * n_in..($k + 1) * n_in]
            };
        }

        let mut x_data = response::reserved(n2.saturating_mul(len))?;
        let mut y_data = vec_zeros(p.saturating_mul(len))?;
        let mut f_data = vec_zeros(s.saturating_mul(len))?;
        let mut events = Vec::new();
        let mut summaries: Vec<StopSummary> = self
            .names
            .iter()
            .map(|stop| StopSummary {
                name: stop.name.clone(),
                contacts: 0,
                peak_penetration: 0.0,
                peak_force: 0.0,
            })
            .collect();

        // initial stop states from the initial deflections (the state is at rest)
        let mut x = vec![0.0; n2];
        let mut states = vec![StopState::Open; s];
        {
            let e = step_input(
                column!(0),
                column!(if len > 1 { 1 } else { 0 }),
                n_w,
                n_u,
                h,
            );
            let at = Point { x: &x, e: &e.e0 };
            for (i, stop) in self.stops.iter().enumerate() {
                for side in [StopSide::Upper, StopSide::Lower] {
                    if !stop.gap(side).is_finite() {
                        continue;
                    }
                    let [pp, pv, _] = self.kinematics(0, i, side, &at, false);
                    if pp > 0.0 {
                        states[i] = if stop.k * pp + stop.c * pv > 0.0 {
                            StopState::Contact(side)
                        } else {
                            StopState::Inside(side)
                        };
                    }
                }
            }
        }
        let mut r = self.regime(&states)?;
        let mut next = vec![0.0; n_in];
        let mut x_end = vec![0.0; n2];
        let mut input = step_input(column!(0), column!(0), n_w, n_u, h);
        let mut scratch = [input.e0.clone(), input.e0.clone()];
        let mut z = vec![0.0; n2 + 2 * n_in + 1];
        z[n2 + 2 * n_in] = 1.0;
        let mut out: Vec<Block> = vec![[0.0; LANES]; self.regimes[r].stacked.row_blocks()];
        let mut init = out.clone();
        for k in 0..len {
            if k + 1 < len {
                next.copy_from_slice(column!(k + 1));
            } else if k > 0 {
                // the last sample: the rate of the step ending there
                for ((v, a), b) in next.iter_mut().zip(column!(k)).zip(column!(k - 1)) {
                    *v = 2.0 * a - b;
                }
            } else {
                next.copy_from_slice(column!(k));
            }
            z[..n2].copy_from_slice(&x);
            z[n2..n2 + n_in].copy_from_slice(column!(k));
            z[n2 + n_in..n2 + 2 * n_in].copy_from_slice(&next);
            let stacked = &self.regimes[r].stacked;
            if init.len() != stacked.row_blocks() {
                init = vec![[0.0; LANES]; stacked.row_blocks()];
                out = init.clone();
            }
            stacked.mul_add(&z, &init, &mut out);
            if let Some(ctrl) = control.as_mut() {
                // y[k] does not depend on the held forces (checked): read it,
                // update the controller, hold its output over the sample
                let flat = out.as_flattened();
                for (y, &o) in ctrl.y.iter_mut().zip(&ctrl.measured) {
                    *y = flat[n2 + o];
                }
                let u = &ctrl.c * &ctrl.z + &ctrl.d * &ctrl.y;
                ctrl.z = &ctrl.a * &ctrl.z + &ctrl.b * &ctrl.y;
                for (j, &row) in ctrl.controls.iter().enumerate() {
                    record[k * n_in + row] = u[j];
                    next[row] = u[j];
                    z[n2 + row] = u[j];
                    z[n2 + n_in + row] = u[j];
                }
                stacked.mul_add(&z, &init, &mut out);
            }
            let flat = out.as_flattened();
            x_data.extend_from_slice(&x);
            for (o, y) in flat[n2..n2 + p].iter().enumerate() {
                y_data[o * len + k] = *y;
            }
            fill_step_input(&mut input, column!(k), &next, n_w, n_u, h);
            let at = Point {
                x: &x,
                e: &input.e0,
            };
            for i in 0..s {
                let (f, pen) = self.force(r, i, states[i], &at);
                f_data[i * len + k] = f;
                let summary = &mut summaries[i];
                summary.peak_force = summary.peak_force.max(f);
                summary.peak_penetration = summary.peak_penetration.max(pen);
            }
            if k + 1 == len {
                break;
            }
            x_end.copy_from_slice(&flat[..n2]);
            let mut found = if s > 0 {
                self.first_event(r, &states, &x, 0.0, &x_end, &input, &mut scratch)?
            } else {
                None
            };
            if found.is_some() {
                let mut count = 0;
                while let Some((i, watch, te, xe)) = found.take() {
                    count += 1;
                    if count > self.max_events {
                        return Err(Error::Unsupported {
                            reason: format!(
                                "the end-stops switch more than {} times within the sample at t = {} s (`{}` chatters); sample more finely or give the stop damping",
                                self.max_events,
                                k as f64 * h,
                                self.names[i].name,
                            ),
                        });
                    }
                    let stop = &self.stops[i];
                    let (new_state, kind, side) = match watch {
                        Watch::Penetration(side) | Watch::Force(side) => {
                            (StopState::Contact(side), Some(ContactKind::Contact), side)
                        }
                        Watch::Clear(side) => (StopState::Open, None, side),
                        Watch::Release(side) => {
                            let e = input_at(&input, te);
                            let [pp, _, _] =
                                self.kinematics(r, i, side, &Point { x: &xe, e: &e }, false);
                            let state = if stop.c > 0.0 && pp > 0.0 {
                                StopState::Inside(side)
                            } else {
                                StopState::Open
                            };
                            (state, Some(ContactKind::Release), side)
                        }
                    };
                    states[i] = new_state;
                    if let Some(kind) = kind {
                        events.push(ContactEvent {
                            time: k as f64 * h + te,
                            element: self.names[i].name.clone(),
                            kind,
                            side,
                        });
                        if kind == ContactKind::Contact {
                            summaries[i].contacts += 1;
                        }
                    }
                    r = self.regime(&states)?;
                    let e = input_at(&input, te);
                    let at = Point { x: &xe, e: &e };
                    for j in 0..s {
                        let (f, pen) = self.force(r, j, states[j], &at);
                        let summary = &mut summaries[j];
                        summary.peak_force = summary.peak_force.max(f);
                        summary.peak_penetration = summary.peak_penetration.max(pen);
                    }
                    x_end = if h - te > 0.0 {
                        self.advance(r, &xe, te, h - te, &input)?
                    } else {
                        xe.clone()
                    };
                    found = self.first_event(r, &states, &xe, te, &x_end, &input, &mut scratch)?;
                }
            }
            std::mem::swap(&mut x, &mut x_end);
        }
        let time = DVector::from_vec(response::filled(len, |k| k as f64 * h)?);
        let states_m = DMatrix::from_vec(n2, len, x_data);
        if !(check::all_finite_values(states_m.as_slice()) && check::all_finite_values(&y_data)) {
            return Err(Error::Unsupported {
                reason:
                    "the response overflows f64 (the system grows without bound over the record)"
                        .to_owned(),
            });
        }
        Ok(PiecewiseResponse {
            time,
            states: states_m,
            output_names: base.output_names.clone(),
            outputs: y_data,
            stop_names: self.names.iter().map(|s| s.name.clone()).collect(),
            forces: f_data,
            events,
            summaries,
            input_names: self.input_names.clone(),
            inputs: record,
        })
    }

    /// The earliest event in `[t, h]` of the step from `xa` (at `t`) to `xb`
    /// (at `h`) in regime `r`: the stop, what it watched, the time in the
    /// step and the exact state there (just past the switch).
    #[allow(clippy::too_many_arguments)]
    fn first_event(
        &self,
        r: usize,
        states: &[StopState],
        xa: &[f64],
        t: f64,
        xb: &[f64],
        input: &StepInput,
        scratch: &mut [Vec<f64>; 2],
    ) -> Result<Option<Located>> {
        let h = self.h;
        let [ea, eb] = scratch;
        for (j, (a, b)) in input.e0.iter().zip(&input.e1).enumerate() {
            ea[j] = a + t * b;
            eb[j] = a + h * b;
        }
        let pa = Point { x: xa, e: ea };
        let pb = Point { x: xb, e: eb };
        let span = h - t;
        let mut best: Option<Located> = None;
        for (i, stop) in self.stops.iter().enumerate() {
            for watch in self.watches(stop, states[i]).into_iter().flatten() {
                let (fa, da) = self.switching(r, i, watch, &pa);
                let (fb, db) = self.switching(r, i, watch, &pb);
                let bracket = if fb > 0.0 {
                    Some((h, xb.to_vec(), fb))
                } else if fa <= 0.0 && da > 0.0 && db < 0.0 && span > 0.0 {
                    // a graze: the interior maximum of the cubic Hermite interpolant
                    match hermite_max(fa, fb, da * span, db * span) {
                        Some((theta, value)) if value > 0.0 => {
                            let tm = t + theta * span;
                            let xm = self.advance(r, xa, t, tm - t, input)?;
                            let em = input_at(input, tm);
                            let (fm, _) = self.switching(r, i, watch, &Point { x: &xm, e: &em });
                            (fm > 0.0).then_some((tm, xm, fm))
                        }
                        _ => None,
                    }
                } else {
                    None
                };
                let Some((hi, x_hi, f_hi)) = bracket else {
                    continue;
                };
                if best.as_ref().is_some_and(|b| b.2 <= t) {
                    continue;
                }
                let (te, xe) = self.locate(r, i, watch, xa, t, fa, hi, x_hi, f_hi, input)?;
                if best.as_ref().is_none_or(|b| te < b.2) {
                    best = Some((i, watch, te, xe));
                }
            }
        }
        Ok(best)
    }

    /// The zero of a switching function in `[lo, hi]` (negative at `lo`,
    /// positive at `hi`) by safeguarded Newton iteration on the exact
    /// solution; returns a time within the tolerance past the zero and the
    /// state there.
    #[allow(clippy::too_many_arguments)]
    fn locate(
        &self,
        r: usize,
        i: usize,
        watch: Watch,
        xa: &[f64],
        ta: f64,
        fa: f64,
        hi: f64,
        x_hi: Vec<f64>,
        f_hi: f64,
        input: &StepInput,
    ) -> Result<(f64, Vec<f64>)> {
        if fa > 0.0 {
            return Ok((ta, xa.to_vec()));
        }
        let tol = EVENT_TOLERANCE * self.h;
        let (mut lo, mut hi, mut x_hi) = (ta, hi, x_hi);
        let (mut f_lo, mut f_hi) = (fa, f_hi);
        let mut next = lo + (hi - lo) * (-f_lo / (f_hi - f_lo));
        for _ in 0..200 {
            if hi - lo <= tol {
                break;
            }
            let tc = if next > lo && next < hi && next.is_finite() {
                next
            } else {
                0.5 * (lo + hi)
            };
            let xc = self.advance(r, xa, ta, tc - ta, input)?;
            let ec = input_at(input, tc);
            let (fc, dc) = self.switching(r, i, watch, &Point { x: &xc, e: &ec });
            let newton = tc - fc / dc;
            if fc > 0.0 {
                hi = tc;
                x_hi = xc;
                f_hi = fc;
            } else {
                lo = tc;
                f_lo = fc;
            }
            next = if dc != 0.0 && newton.is_finite() {
                if (newton - tc).abs() <= 0.5 * tol {
                    // converged: step just past the zero toward the other end
                    if fc > 0.0 {
                        newton - 0.5 * tol
                    } else {
                        newton + 0.5 * tol
                    }
                } else {
                    newton
                }
            } else {
                lo + (hi - lo) * (-f_lo / (f_hi - f_lo))
            };
        }
        Ok((hi, x_hi))
    }
}

/// `e0` and `e1` of the step from the record column `now` to `next`.
fn step_input(now: &[f64], next: &[f64], n_w: usize, n_u: usize, h: f64) -> StepInput {
    let me = 2 * n_w + n_u + 1;
    let mut input = StepInput {
        e0: vec![0.0; me],
        e1: vec![0.0; me],
    };
    fill_step_input(&mut input, now, next, n_w, n_u, h);
    input
}

/// [`step_input`] into an existing one.
fn fill_step_input(
    input: &mut StepInput,
    now: &[f64],
    next: &[f64],
    n_w: usize,
    n_u: usize,
    h: f64,
) {
    let StepInput { e0, e1 } = input;
    let me = e0.len();
    for j in 0..n_w {
        let rate = (next[j] - now[j]) / h;
        e0[j] = now[j];
        e0[n_w + j] = rate;
        e1[j] = rate;
    }
    for j in 0..n_u {
        e0[2 * n_w + j] = now[n_w + j];
        e1[2 * n_w + j] = (next[n_w + j] - now[n_w + j]) / h;
    }
    e0[me - 1] = 1.0;
}

/// `e(t) = e0 + t e1`.
fn input_at(input: &StepInput, t: f64) -> Vec<f64> {
    input
        .e0
        .iter()
        .zip(&input.e1)
        .map(|(a, b)| a + t * b)
        .collect()
}

/// The interior maximum `(theta, value)` on `(0, 1)` of the cubic Hermite
/// interpolant with values `fa`, `fb` and slopes `da`, `db` (per unit theta).
fn hermite_max(fa: f64, fb: f64, da: f64, db: f64) -> Option<(f64, f64)> {
    // H(t) = fa + da t + c2 t^2 + c3 t^3
    let c2 = 3.0 * (fb - fa) - 2.0 * da - db;
    let c3 = 2.0 * (fa - fb) + da + db;
    let value = |t: f64| fa + t * (da + t * (c2 + t * c3));
    // H'(t) = da + 2 c2 t + 3 c3 t^2 = 0; da > 0 > db, so one root in (0, 1) is a maximum
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, da);
    let roots: Vec<f64> = if qa.abs() < 1e-300 {
        if qb == 0.0 { vec![] } else { vec![-qc / qb] }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            vec![]
        } else {
            let sq = disc.sqrt();
            vec![(-qb + sq) / (2.0 * qa), (-qb - sq) / (2.0 * qa)]
        }
    };
    roots
        .into_iter()
        .filter(|t| *t > 0.0 && *t < 1.0)
        .map(|t| (t, value(t)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// A zeroed buffer of `len` values, or [`Error::TooLarge`].
fn vec_zeros(len: usize) -> Result<Vec<f64>> {
    let mut v = response::reserved(len)?;
    v.resize(len, 0.0);
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SecondOrderSystem;

    #[test]
    fn events_beyond_the_bound_of_a_sample_are_an_error_not_a_hang() {
        // x'' + x = 1 against a stop at 0.5 of stiffness 99 (contact 0.33 s) sampled
        // at 0.5 s (pi/2 per step at 10 rad/s... just resolved): a contact and its
        // release fall in one sample; with a bound of one event a sample it fails
        let sys = SecondOrderSystem::new(
            DMatrix::identity(1, 1),
            DMatrix::zeros(1, 1),
            DMatrix::identity(1, 1),
        )
        .unwrap()
        .with_force_inputs(["f"], DMatrix::identity(1, 1))
        .unwrap()
        .with_end_stops([EndStop::symmetric(
            "stop",
            vec![1.0],
            vec![],
            99.0,
            0.0,
            0.5,
        )])
        .unwrap();
        let base = CheckedModel::new(&sys).unwrap();
        let specs = sys.end_stops();
        let stops: Vec<Stop> = specs.iter().map(Stop::new).collect();
        let inputs = DMatrix::from_element(1, 20, 1.0);
        let run = |max_events| {
            let mut sim = Simulation {
                base: &base,
                stops: &stops,
                names: &specs,
                h: 0.15,
                regimes: Vec::new(),
                index: HashMap::new(),
                max_events,
                input_names: vec!["f".into()],
            };
            sim.run(&inputs)
        };
        let fine = run(MAX_EVENTS_PER_SAMPLE).unwrap();
        // contact at pi/3 = 1.047 (sample 6), release 0.326 s later (sample 9): not one sample
        assert!(fine.events().len() >= 2);
        match run(0) {
            Err(Error::Unsupported { reason }) => assert!(reason.contains("chatters"), "{reason}"),
            other => panic!("{other:?}"),
        }
    }
}
