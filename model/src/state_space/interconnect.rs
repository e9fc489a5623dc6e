//! Interconnection of systems: [`series`], [`parallel`] and [`feedback`] by
//! position (as MATLAB's functions of the same names), [`series_names`] and
//! [`feedback_names`] by matching signal names, and the general [`connect`]
//! by signal names (python-control's `interconnect`).
//!
//! All of them are one construction. The systems are stacked side by side
//! (block-diagonal `A`, `B`, `C`, `D`; the states in the order of the
//! systems) and wired by
//!
//! ```text
//! u_all = W y_all + E r        (W: internal connections, E: external inputs r)
//! z     = S y_all              (S: the outputs kept)
//! ```
//!
//! With `y_all = C x + D u_all` this gives `(I - D W) y_all = C x + D E r`.
//! When `I - D W` is invertible the interconnection is well posed, also when
//! feedthroughs form an algebraic loop (MATLAB's rule): with
//! `F = (I - D W)^-1`,
//!
//! ```text
//! A_c = A + B W F C     B_c = B (E + W F D E)     C_c = S F C     D_c = S F D E
//! ```
//!
//! When it is singular to working precision the loop is ill posed and the
//! construction fails with [`Error::AlgebraicLoop`] naming the outputs that
//! lie on a cycle of feedthrough paths.
//!
//! Names: the result's states are the states of the systems in order; the
//! state names of a system that shares one with another system are all
//! prefixed with the position of the system (`0.x0`, `1.x0`), those of the
//! other systems are kept. Should a prefixed name equal a kept one (states
//! `x`, `x` and `0.x`), the prefix is repeated until it does not (`0.0.x`,
//! `1.x`, `0.x`): the renaming never produces a duplicate.
//!
//! Sampling times: the systems must all be continuous or all discrete with
//! one sampling time. Two discrete sampling times count as one when they
//! differ by at most `1e-9` relative (`|ts_k - ts_0| <= 1e-9 max(ts_k, ts_0)`,
//! so that `0.1 + 0.2` meets `0.3`); the result carries the sampling time of
//! the first system (`first`, `a`, `plant`, `systems[0]`). Sampling times
//! further apart are refused with [`Error::InvalidArgument`] (`"systems"`).

use nalgebra::DMatrix;

use super::names::{self, Names};
use crate::linalg::solve;
use crate::second_order::owned_names;
use crate::{Error, Result, StateSpace};

/// The sign of the feedback in [`feedback`]: `u = r - H y` (negative, the
/// default of MATLAB and python-control) or `u = r + H y`.
///
/// # Examples
///
/// ```
/// use lumped_model::FeedbackSign;
/// assert_eq!(FeedbackSign::default(), FeedbackSign::Negative);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FeedbackSign {
    /// `u = r - H y`.
    #[default]
    Negative,
    /// `u = r + H y`.
    Positive,
}

/// The series connection `u -> first -> second -> y`: the outputs of
/// `first` drive the inputs of `second` in order (MATLAB's
/// `series(first, second)`, the product `second * first`).
///
/// States `[x_first; x_second]`; inputs named as those of `first`, outputs
/// as those of `second`.
///
/// # Errors
///
/// [`Error::InvalidArgument`] when `first` has not as many outputs as
/// `second` has inputs, or the two sampling times differ by more than `1e-9`
/// relative (the result has the sampling time of `first`); the shape and
/// finiteness errors of [`StateSpace::new`] for an edited invalid system.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, series};
/// use nalgebra::DMatrix;
///
/// let lag = |p: f64| StateSpace::new(
///     DMatrix::from_element(1, 1, -p),
///     DMatrix::from_element(1, 1, 1.0),
///     DMatrix::from_element(1, 1, p),
///     DMatrix::zeros(1, 1),
/// );
/// // two unit-gain lags in a row keep a unit static gain
/// let both = series(&lag(1.0)?, &lag(10.0)?)?;
/// assert_eq!(both.n_states(), 2);
/// assert!((both.dc_gain()?[(0, 0)] - 1.0).abs() < 1e-14);
/// assert_eq!(both.state_names(), ["0.x0", "1.x0"]);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn series(first: &StateSpace, second: &StateSpace) -> Result<StateSpace> {
    let p1 = first.n_outputs();
    agree(
        "second",
        "inputs",
        second.n_inputs(),
        "outputs of first",
        p1,
    )?;
    chain(first, second, (0..p1).collect())
}

/// The parallel connection `y = y_a + y_b` with a shared input `u`.
///
/// States `[x_a; x_b]`; inputs and outputs named as those of `a`.
///
/// # Errors
///
/// [`Error::InvalidArgument`] unless `a` and `b` have as many inputs and as
/// many outputs and the same sampling time (to `1e-9` relative; the result
/// has that of `a`); the shape and finiteness errors
/// of [`StateSpace::new`] for an edited invalid system.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, parallel};
/// use nalgebra::DMatrix;
///
/// let gain = |k: f64| StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 1),
///                                     DMatrix::zeros(1, 0), DMatrix::from_element(1, 1, k));
/// let sum = parallel(&gain(2.0)?, &gain(3.0)?)?;
/// assert_eq!(sum.d[(0, 0)], 5.0);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn parallel(a: &StateSpace, b: &StateSpace) -> Result<StateSpace> {
    let stack = Stack::new(&[a, b])?;
    let (m, p) = (a.n_inputs(), a.n_outputs());
    agree("b", "inputs", b.n_inputs(), "inputs of a", m)?;
    agree("b", "outputs", b.n_outputs(), "outputs of a", p)?;
    let w = DMatrix::zeros(stack.m(), stack.p());
    let mut e = DMatrix::zeros(2 * m, m);
    let mut s = DMatrix::zeros(p, 2 * p);
    for (block_m, block_p) in [(0, 0), (m, p)] {
        e.view_mut((block_m, 0), (m, m)).fill_with_identity();
        s.view_mut((0, block_p), (p, p)).fill_with_identity();
    }
    stack.close(
        &Wiring { w, e, s },
        a.input_names().to_vec(),
        a.output_names().to_vec(),
    )
}

/// The feedback loop of `plant` (`G`) and `controller` (`H`):
/// `u = r -/+ H y` with `y` the outputs of the plant, which drive the inputs
/// of the controller in order (MATLAB's `feedback(G, H)`).
///
/// States `[x_plant; x_controller]`; inputs `r` named as the plant's inputs,
/// outputs as the plant's outputs. A loop through the feedthroughs of both
/// is accepted when `I -/+ D_H D_G` is invertible.
///
/// # Errors
///
/// [`Error::InvalidArgument`] unless the controller has as many inputs as
/// the plant has outputs and as many outputs as the plant has inputs, and
/// both have the same sampling time (to `1e-9` relative; the result has that
/// of `plant`); [`Error::AlgebraicLoop`] for an
/// ill-posed loop; the shape and finiteness errors of [`StateSpace::new`]
/// for an edited invalid system.
///
/// # Examples
///
/// ```
/// use lumped_model::{FeedbackSign, StateSpace, feedback};
/// use nalgebra::DMatrix;
///
/// // x' = u, y = x under u = r - 2 y: the pole moves to -2
/// let plant = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::from_element(1, 1, 1.0),
///                             DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 1))?;
/// let gain = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 1),
///                            DMatrix::zeros(1, 0), DMatrix::from_element(1, 1, 2.0))?;
/// let closed = feedback(&plant, &gain, FeedbackSign::Negative)?;
/// assert_eq!(closed.a[(0, 0)], -2.0);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn feedback(
    plant: &StateSpace,
    controller: &StateSpace,
    sign: FeedbackSign,
) -> Result<StateSpace> {
    let (m, p) = (plant.n_inputs(), plant.n_outputs());
    agree(
        "controller",
        "inputs",
        controller.n_inputs(),
        "plant outputs",
        p,
    )?;
    agree(
        "controller",
        "outputs",
        controller.n_outputs(),
        "plant inputs",
        m,
    )?;
    closed_loop(plant, controller, sign, (0..m).collect(), (0..p).collect())
}

/// [`series`] by names: every input of `second` is driven by the output of
/// `first` of the same name (outputs of `first` that `second` does not read
/// are dropped).
///
/// States `[x_first; x_second]`; inputs named as those of `first`, outputs
/// as those of `second`.
///
/// # Errors
///
/// [`Error::UnknownName`] with `kind: "output"`, listing the outputs of
/// `first`, for an input of `second` that `first` does not output;
/// [`Error::InvalidArgument`] when the sampling times differ by more than
/// `1e-9` relative (the result has that of `first`); the shape and
/// finiteness errors of [`StateSpace::new`] for an edited invalid system.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, series_names};
/// use nalgebra::DMatrix;
///
/// // a sensor reading the second output of a plant, whatever its position
/// let plant = StateSpace::new(DMatrix::from_element(1, 1, -1.0), DMatrix::from_element(1, 1, 1.0),
///                             DMatrix::from_column_slice(2, 1, &[1.0, 2.0]), DMatrix::zeros(2, 1))?
///     .with_names(["x"], ["u"], ["position", "travel"])?;
/// let sensor = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 1),
///                              DMatrix::zeros(1, 0), DMatrix::from_element(1, 1, 10.0))?
///     .with_names(Vec::<String>::new(), ["travel"], ["reading"])?;
/// let chain = series_names(&plant, &sensor)?;
/// assert_eq!(chain.c[(0, 0)], 20.0);
/// assert_eq!(chain.output_names(), ["reading"]);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn series_names(first: &StateSpace, second: &StateSpace) -> Result<StateSpace> {
    let read = second
        .input_names()
        .iter()
        .map(|name| first.output_index(name))
        .collect::<Result<Vec<_>>>()?;
    chain(first, second, read)
}

/// [`feedback`] by names: every input of `controller` reads the plant
/// output of the same name, and every output of `controller` is fed back
/// (`u = r -/+ y_controller`) into the plant input of the same name; plant
/// inputs the controller does not drive pass `r` through.
///
/// A controller designed on one model so closes around another model that
/// shares the signal names, whatever their positions. States
/// `[x_plant; x_controller]`; inputs and outputs named as the plant's.
///
/// # Errors
///
/// [`Error::UnknownName`] with `kind: "output"` for a controller input that
/// the plant does not output, `kind: "input"` for a controller output that
/// is not a plant input (each listing the plant's names);
/// [`Error::AlgebraicLoop`] for an ill-posed loop; [`Error::InvalidArgument`]
/// when the sampling times differ by more than `1e-9` relative (the result
/// has that of `plant`); the shape and finiteness errors of
/// [`StateSpace::new`] for an edited invalid system.
///
/// # Examples
///
/// ```
/// use lumped_model::{FeedbackSign, StateSpace, feedback_names};
/// use nalgebra::DMatrix;
///
/// // x' = u + w, y = x; the controller u = -2 y leaves the disturbance w open
/// let plant = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
///                             DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 2))?
///     .with_names(["x"], ["w", "u"], ["y"])?;
/// let gain = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 1),
///                            DMatrix::zeros(1, 0), DMatrix::from_element(1, 1, 2.0))?
///     .with_names(Vec::<String>::new(), ["y"], ["u"])?;
/// let closed = feedback_names(&plant, &gain, FeedbackSign::Negative)?;
/// assert_eq!(closed.a[(0, 0)], -2.0);
/// assert_eq!(closed.input_names(), ["w", "u"]);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn feedback_names(
    plant: &StateSpace,
    controller: &StateSpace,
    sign: FeedbackSign,
) -> Result<StateSpace> {
    let drive = controller
        .output_names()
        .iter()
        .map(|name| plant.input_index(name))
        .collect::<Result<Vec<_>>>()?;
    let read = controller
        .input_names()
        .iter()
        .map(|name| plant.output_index(name))
        .collect::<Result<Vec<_>>>()?;
    closed_loop(plant, controller, sign, drive, read)
}

/// `first` then `second`, input `i` of `second` reading output `read[i]` of `first`.
fn chain(first: &StateSpace, second: &StateSpace, read: Vec<usize>) -> Result<StateSpace> {
    let stack = Stack::new(&[first, second])?;
    let (m1, p1, p2) = (first.n_inputs(), first.n_outputs(), second.n_outputs());
    let mut w = DMatrix::zeros(stack.m(), stack.p());
    for (i, &out) in read.iter().enumerate() {
        w[(m1 + i, out)] = 1.0;
    }
    let mut e = DMatrix::zeros(stack.m(), m1);
    e.view_mut((0, 0), (m1, m1)).fill_with_identity();
    let mut s = DMatrix::zeros(p2, stack.p());
    s.view_mut((0, p1), (p2, p2)).fill_with_identity();
    stack.close(
        &Wiring { w, e, s },
        first.input_names().to_vec(),
        second.output_names().to_vec(),
    )
}

/// The loop of `plant` and `controller`: controller output `j` fed back
/// with `sign` into plant input `drive[j]`, controller input `i` reading
/// plant output `read[i]`; the plant's inputs and outputs are kept.
fn closed_loop(
    plant: &StateSpace,
    controller: &StateSpace,
    sign: FeedbackSign,
    drive: Vec<usize>,
    read: Vec<usize>,
) -> Result<StateSpace> {
    let stack = Stack::new(&[plant, controller])?;
    let (m, p) = (plant.n_inputs(), plant.n_outputs());
    let sign = match sign {
        FeedbackSign::Negative => -1.0,
        FeedbackSign::Positive => 1.0,
    };
    let mut w = DMatrix::zeros(stack.m(), stack.p());
    for (j, &input) in drive.iter().enumerate() {
        w[(input, p + j)] = sign;
    }
    for (i, &output) in read.iter().enumerate() {
        w[(m + i, output)] = 1.0;
    }
    let mut e = DMatrix::zeros(stack.m(), m);
    e.view_mut((0, 0), (m, m)).fill_with_identity();
    let mut s = DMatrix::zeros(p, stack.p());
    s.view_mut((0, 0), (p, p)).fill_with_identity();
    stack.close(
        &Wiring { w, e, s },
        plant.input_names().to_vec(),
        plant.output_names().to_vec(),
    )
}

/// Connects several systems by signal names (python-control's
/// `interconnect` with implicit connections): every input of a system is
/// driven by the output of the same name, of whichever system has it (its
/// own included); the external inputs `inputs` drive every system input of
/// their name, and add to the output that already drives it (as in
/// python-control, so that an external `u` beside a controller output `u`
/// is the `v` of `u = -K x + v`); `outputs`
/// chooses the outputs of the result by name.
///
/// A controller designed on one model can so be closed around another that
/// shares the signal names. States: those of the systems in order (see the
/// module notes for clashing state names); inputs and outputs named as
/// listed.
///
/// # Errors
///
/// * [`Error::InvalidArgument`] when `systems` is empty, the sampling times
///   differ by more than `1e-9` relative (the result has the sampling time
///   of `systems[0]`), a name repeats in `inputs` or `outputs`, or a system input is
///   driven neither by an output nor by an external input (a zero input is
///   never assumed, so that a misspelt name cannot go unnoticed);
/// * [`Error::NameClash`] when two systems have an output of the same name;
/// * [`Error::UnknownName`] for an external input that no system has
///   (`kind: "input"`) or an output that no system has (`kind: "output"`),
///   listing the known names;
/// * [`Error::AlgebraicLoop`] naming the signals of an ill-posed loop of
///   feedthroughs;
/// * the shape and finiteness errors of [`StateSpace::new`] for an edited
///   invalid system.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, connect};
/// use nalgebra::DMatrix;
///
/// // plant x' = u, y = x; a proportional controller u = 3 e; a junction e = r - y
/// let plant = StateSpace::new(DMatrix::zeros(1, 1), DMatrix::from_element(1, 1, 1.0),
///                             DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 1))?
///     .with_names(["x"], ["u"], ["y"])?;
/// let gain = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 1),
///                            DMatrix::zeros(1, 0), DMatrix::from_element(1, 1, 3.0))?
///     .with_names(Vec::<String>::new(), ["e"], ["u"])?;
/// let junction = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 2),
///                                DMatrix::zeros(1, 0), DMatrix::from_row_slice(1, 2, &[1.0, -1.0]))?
///     .with_names(Vec::<String>::new(), ["r", "y"], ["e"])?;
/// let closed = connect(&[&plant, &gain, &junction], &["r"], &["y"])?;
/// assert_eq!(closed.a[(0, 0)], -3.0);
/// assert_eq!(closed.b[(0, 0)], 3.0);
/// assert_eq!(closed.input_names(), ["r"]);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn connect(systems: &[&StateSpace], inputs: &[&str], outputs: &[&str]) -> Result<StateSpace> {
    if systems.is_empty() {
        return Err(Error::InvalidArgument {
            name: "systems",
            reason: "connect needs at least one system".to_owned(),
        });
    }
    let stack = Stack::new(systems)?;
    for (what, list) in [("inputs", inputs), ("outputs", outputs)] {
        if let Some(dup) = names::first_duplicate(list) {
            return Err(Error::InvalidArgument {
                name: what,
                reason: format!("`{dup}` listed twice"),
            });
        }
    }
    let output_of = stack.output_positions()?;
    let mut w = DMatrix::zeros(stack.m(), stack.p());
    let mut e = DMatrix::zeros(stack.m(), inputs.len());
    for (gi, (owner, name)) in stack.inputs.iter().enumerate() {
        let external = inputs.iter().position(|r| r == name);
        let internal = output_of(name);
        if let Some(go) = internal {
            w[(gi, go)] = 1.0;
        }
        if let Some(r) = external {
            e[(gi, r)] = 1.0;
        }
        if internal.is_none() && external.is_none() {
            return Err(Error::InvalidArgument {
                name: "inputs",
                reason: format!(
                    "input `{name}` of system {owner} is driven by no output; \
                     list it among the external inputs"
                ),
            });
        }
    }
    let known_inputs = distinct(stack.inputs.iter().map(|(_, n)| n));
    for r in inputs {
        names::position("input", &known_inputs, r)?;
    }
    let known_outputs: Vec<String> = stack.outputs.iter().map(|(_, n)| n.clone()).collect();
    let chosen = names::positions("output", &known_outputs, outputs)?;
    let mut s = DMatrix::zeros(outputs.len(), stack.p());
    for (row, &go) in chosen.iter().enumerate() {
        s[(row, go)] = 1.0;
    }
    stack.close(
        &Wiring { w, e, s },
        owned_names(inputs.iter().copied()),
        owned_names(outputs.iter().copied()),
    )
}

/// Fails with [`Error::InvalidArgument`] on `system` unless `count` of its
/// `what` equals `expected` (the count of `other`).
fn agree(
    system: &'static str,
    what: &str,
    count: usize,
    other: &str,
    expected: usize,
) -> Result<()> {
    if count == expected {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            name: system,
            reason: format!("has {count} {what}, but there are {expected} {other}"),
        })
    }
}

/// The internal connections, external inputs and kept outputs of a stack.
struct Wiring {
    w: DMatrix<f64>,
    e: DMatrix<f64>,
    s: DMatrix<f64>,
}

/// Systems side by side, with the owner of every input and output.
struct Stack {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    ts: Option<f64>,
    states: Vec<String>,
    inputs: Vec<(usize, String)>,
    outputs: Vec<(usize, String)>,
}

impl Stack {
    /// Checks every system, their common sampling time, and stacks them.
    fn new(systems: &[&StateSpace]) -> Result<Self> {
        for sys in systems {
            sys.checked()?;
        }
        let ts = systems.first().and_then(|s| s.ts);
        if let Some(k) = systems.iter().position(|s| !same_sampling(s.ts, ts)) {
            return Err(Error::InvalidArgument {
                name: "systems",
                reason: format!(
                    "system {k} has sampling time {:?}, system 0 has {ts:?}; \
                     interconnected systems must all be continuous or share one sampling time \
                     (to {SAMPLING_TOLERANCE:e} relative)",
                    systems[k].ts
                ),
            });
        }
        let (n, m, p) = systems.iter().fold((0, 0, 0), |(n, m, p), s| {
            (n + s.n_states(), m + s.n_inputs(), p + s.n_outputs())
        });
        let mut stack = Self {
            a: DMatrix::zeros(n, n),
            b: DMatrix::zeros(n, m),
            c: DMatrix::zeros(p, n),
            d: DMatrix::zeros(p, m),
            ts,
            states: stacked_state_names(systems),
            inputs: Vec::with_capacity(m),
            outputs: Vec::with_capacity(p),
        };
        let (mut i, mut j, mut k) = (0, 0, 0);
        for (owner, sys) in systems.iter().enumerate() {
            let (ni, mi, pi) = (sys.n_states(), sys.n_inputs(), sys.n_outputs());
            stack.a.view_mut((i, i), (ni, ni)).copy_from(&sys.a);
            stack.b.view_mut((i, j), (ni, mi)).copy_from(&sys.b);
            stack.c.view_mut((k, i), (pi, ni)).copy_from(&sys.c);
            stack.d.view_mut((k, j), (pi, mi)).copy_from(&sys.d);
            let tag = |name: &String| (owner, name.clone());
            stack.inputs.extend(sys.input_names().iter().map(tag));
            stack.outputs.extend(sys.output_names().iter().map(tag));
            (i, j, k) = (i + ni, j + mi, k + pi);
        }
        Ok(stack)
    }

    fn m(&self) -> usize {
        self.b.ncols()
    }

    fn p(&self) -> usize {
        self.c.nrows()
    }

    /// A lookup from a signal name to the stacked output that carries it,
    /// after refusing two systems with an output of the same name.
    fn output_positions(&self) -> Result<impl Fn(&str) -> Option<usize> + '_> {
        for (k, (owner, name)) in self.outputs.iter().enumerate() {
            if let Some((first, _)) = self.outputs[..k].iter().find(|(_, n)| n == name) {
                return Err(Error::NameClash {
                    name: name.clone(),
                    reason: format!("systems {first} and {owner} both have an output of that name"),
                });
            }
        }
        Ok(|name: &str| self.outputs.iter().position(|(_, n)| n == name))
    }

    /// The wired system (see the module notes for the formulas).
    fn close(
        &self,
        wiring: &Wiring,
        inputs: Vec<String>,
        outputs: Vec<String>,
    ) -> Result<StateSpace> {
        let Wiring { w, e, s } = wiring;
        let p = self.p();
        let loop_matrix = DMatrix::identity(p, p) - &self.d * w;
        let f = solve("I - D W", &loop_matrix, &DMatrix::identity(p, p))
            .map_err(|err| self.loop_error(w, err))?;
        let fc = &f * &self.c;
        let fde = &f * &self.d * e;
        let a = &self.a + &self.b * w * &fc;
        let b = &self.b * (e + w * &fde);
        let c = s * &fc;
        let d = s * &fde;
        let sys = match self.ts {
            Some(ts) => StateSpace::new_discrete(a, b, c, d, ts)?,
            None => StateSpace::new(a, b, c, d)?,
        };
        sys.named(Names {
            states: self.states.clone(),
            inputs,
            outputs,
        })
    }

    /// [`Error::AlgebraicLoop`] naming the outputs on a cycle of the
    /// feedthrough graph `|D| |W|` (edge from output `j` to output `i` when
    /// `y_j` reaches `y_i` through one input), or `err` if there is no cycle.
    fn loop_error(&self, w: &DMatrix<f64>, err: Error) -> Error {
        let p = self.p();
        let graph = self.d.abs() * w.abs();
        // reach[i][j]: y_j reaches y_i in one or more steps (Warshall's closure)
        let mut reach: Vec<Vec<bool>> = (0..p)
            .map(|i| (0..p).map(|j| graph[(i, j)] > 0.0).collect())
            .collect();
        for k in 0..p {
            let via = reach[k].clone();
            for row in reach.iter_mut().filter(|row| row[k]) {
                for (to, &through) in row.iter_mut().zip(&via) {
                    *to = *to || through;
                }
            }
        }
        let signals: Vec<String> = (0..p)
            .filter(|&i| reach[i][i])
            .map(|i| format!("{} (system {})", self.outputs[i].1, self.outputs[i].0))
            .collect();
        if signals.is_empty() {
            err
        } else {
            Error::AlgebraicLoop { signals }
        }
    }
}

/// Relative difference up to which two sampling times count as one.
const SAMPLING_TOLERANCE: f64 = 1e-9;

/// Whether `a` and `b` are both continuous, or both discrete with sampling
/// times within [`SAMPLING_TOLERANCE`] relative.
fn same_sampling(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => (a - b).abs() <= SAMPLING_TOLERANCE * a.abs().max(b.abs()),
        _ => false,
    }
}

/// The state names of the stacked systems; those of a system that shares a
/// state name with another are all prefixed with its position (`1.x0`), the
/// prefix repeated (`1.1.x0`) until none of them equals a name kept as given.
///
/// Collision free: names of one system are distinct and one prefix is
/// applied to all of them; prefixed names of different systems differ before
/// their first `.` (the position); kept names are shared with no other
/// system, and the repetition keeps prefixed names off them (it ends, as the
/// prefixed names grow longer than every kept name).
fn stacked_state_names(systems: &[&StateSpace]) -> Vec<String> {
    let clashes = |k: usize| {
        systems.iter().enumerate().any(|(j, other)| {
            j != k
                && systems[k]
                    .state_names()
                    .iter()
                    .any(|name| other.state_names().contains(name))
        })
    };
    let clashing: Vec<bool> = (0..systems.len()).map(clashes).collect();
    let kept: Vec<&String> = systems
        .iter()
        .zip(&clashing)
        .filter(|(_, clash)| !**clash)
        .flat_map(|(sys, _)| sys.state_names())
        .collect();
    systems
        .iter()
        .zip(&clashing)
        .enumerate()
        .flat_map(|(k, (sys, &clash))| {
            let mut prefix = String::new();
            if clash {
                let step = format!("{k}.");
                prefix.push_str(&step);
                while sys
                    .state_names()
                    .iter()
                    .any(|name| kept.iter().any(|kept| **kept == format!("{prefix}{name}")))
                {
                    prefix.push_str(&step);
                }
            }
            sys.state_names()
                .iter()
                .map(move |name| format!("{prefix}{name}"))
        })
        .collect()
}

/// The distinct names of `names`, in order of first occurrence.
fn distinct<'a>(names: impl Iterator<Item = &'a String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for name in names {
        if !out.contains(name) {
            out.push(name.clone());
        }
    }
    out
}
