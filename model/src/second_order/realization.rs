//! State-space realizations of a second-order model.
//!
//! From `M q'' + C q' + K q = -Kw w - Cw w' + Fu u` and the outputs
//! `y = Cq q + Cv q' + Ca q'' + Dw w + Dwd w' + Du u` ([`OutputMap`](crate::OutputMap)):
//!
//! * **physical**: states `x = [q; q']`, inputs `[w; w'; u]`;
//!   `q'' = -M^-1 K q - M^-1 C q' - M^-1 Kw w - M^-1 Cw w' + M^-1 Fu u`,
//!   so every output is proper (an acceleration becomes a row of `C` and `D`);
//! * **proper**: states `x = [q; v]` with `v = q' + G w`, `G = M^-1 Cw`, inputs `[w; u]`:
//!
//! ```text
//! A  = [ 0        I      ]    Bw = [ -G                ]    Bu = [ 0       ]
//!      [ -M^-1 K  -M^-1 C ]         [ M^-1 (C G - Kw)  ]         [ M^-1 Fu ]
//! ```
//!
//!   with `q' = v - G w`. An output keeps a `w'` term here when
//!   `Dwd - Ca G != 0` (an acceleration under damper-coupled base motion, or a
//!   force across a damper attached to a prescribed motion): it is not proper
//!   and is refused with [`Error::NotProper`].
//!
//! Every `M^-1 X` is a Cholesky solve; the inverse of `M` is never formed.
//!
//! Names: the states of coordinate `q_i` are `q_i` and, in the physical
//! realization, `q_i'` (its velocity) or, in the proper one, `v(q_i)` (the
//! velocity-like state `q_i' + (M^-1 Cw w)_i`); the inputs are
//! [`physical_input_names`](SecondOrderModel::physical_input_names)
//! (`w`, `w'`, `u`) or [`proper_input_names`](SecondOrderModel::proper_input_names)
//! (`w`, `u`); the outputs keep the model's output names.

use nalgebra::DMatrix;

use super::checked::CheckedModel;
use crate::state_space::Names;
use crate::{Error, Result, SecondOrderModel, StateSpace};

/// Relative size below which a net `w'` coefficient of an output counts as
/// zero in the proper realization (a cancellation `Dwd = Ca G` written on purpose).
const IMPROPER_TOLERANCE: f64 = 1e-10;

/// The terms `M^-1 K`, `M^-1 C` shared by both realizations, and the state matrix.
struct Common {
    mk: DMatrix<f64>,
    mc: DMatrix<f64>,
    a: DMatrix<f64>,
}

impl Common {
    fn new(model: &CheckedModel) -> Self {
        let n = model.n();
        let mk = model.solve(&model.k);
        let mc = model.solve(&model.c);
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&mk));
        a.view_mut((n, n), (n, n)).copy_from(&(-&mc));
        Self { mk, mc, a }
    }

    /// Output matrix `[Cq - Ca M^-1 K, Cv - Ca M^-1 C]`, the same in both realizations.
    fn output_matrix(&self, model: &CheckedModel) -> DMatrix<f64> {
        let (p, n) = (model.out.n_outputs(), model.n());
        let mut c = DMatrix::zeros(p, 2 * n);
        c.view_mut((0, 0), (p, n))
            .copy_from(&(&model.out.q - &model.out.a * &self.mk));
        c.view_mut((0, n), (p, n))
            .copy_from(&(&model.out.v - &model.out.a * &self.mc));
        c
    }
}

/// Writes the blocks of one block row side by side into `target` starting at `(row, 0)`.
fn place_row(target: &mut DMatrix<f64>, row: usize, blocks: &[&DMatrix<f64>]) {
    let mut col = 0;
    for block in blocks {
        target.view_mut((row, col), block.shape()).copy_from(block);
        col += block.ncols();
    }
}

/// Physical realization: states `[q; q']`, inputs `[w; w'; u]`.
pub(crate) fn physical<S: SecondOrderModel + ?Sized>(original: &S) -> Result<StateSpace> {
    let model = CheckedModel::new(original)?;
    let common = Common::new(&model);
    let n = model.n();
    let (n_w, n_u) = (model.kw.ncols(), model.fu.ncols());
    let mkw = model.solve(&model.kw);
    let mcw = model.solve(&model.cw);
    let mfu = model.solve(&model.fu);

    let mut b = DMatrix::zeros(2 * n, 2 * n_w + n_u);
    place_row(&mut b, n, &[&(-&mkw), &(-&mcw), &mfu]);

    let out = &model.out;
    let mut d = DMatrix::zeros(out.n_outputs(), 2 * n_w + n_u);
    place_row(
        &mut d,
        0,
        &[
            &(&out.w - &out.a * &mkw),
            &(&out.wd - &out.a * &mcw),
            &(&out.u + &out.a * &mfu),
        ],
    );
    let c = common.output_matrix(&model);
    let names = Names {
        states: state_names(&model, |q| format!("{q}'")),
        inputs: original.physical_input_names(),
        outputs: model.output_names,
    };
    StateSpace::new_named(common.a, b, c, d, names)
}

/// Proper realization: states `[q; q' + M^-1 Cw w]`, inputs `[w; u]`.
pub(crate) fn proper<S: SecondOrderModel + ?Sized>(original: &S) -> Result<StateSpace> {
    let model = CheckedModel::new(original)?;
    let common = Common::new(&model);
    let n = model.n();
    let (n_w, n_u) = (model.kw.ncols(), model.fu.ncols());
    let g = model.solve(&model.cw);
    let bw = model.solve(&(&model.c * &g - &model.kw));
    let mfu = model.solve(&model.fu);
    let out = &model.out;
    refuse_improper(&model, &g)?;

    let mut b = DMatrix::zeros(2 * n, n_w + n_u);
    place_row(&mut b, 0, &[&(-&g)]); // the force block of the first row stays zero
    place_row(&mut b, n, &[&bw, &mfu]);

    let mut d = DMatrix::zeros(out.n_outputs(), n_w + n_u);
    place_row(
        &mut d,
        0,
        &[
            &(&out.w - &out.v * &g + &out.a * &bw),
            &(&out.u + &out.a * &mfu),
        ],
    );
    let c = common.output_matrix(&model);
    let names = Names {
        states: state_names(&model, |q| format!("v({q})")),
        inputs: original.proper_input_names(),
        outputs: model.output_names,
    };
    StateSpace::new_named(common.a, b, c, d, names)
}

/// The coordinate names followed by the name `rate` gives each coordinate's second state.
fn state_names(model: &CheckedModel, rate: impl Fn(&str) -> String) -> Vec<String> {
    let q = model.coordinate_names.iter().cloned();
    q.chain(model.coordinate_names.iter().map(|q| rate(q)))
        .collect()
}

/// Fails with [`Error::NotProper`] listing every output whose net `w'`
/// coefficient `Dwd - Ca G` does not vanish, explained on the first.
fn refuse_improper(model: &CheckedModel, g: &DMatrix<f64>) -> Result<()> {
    let out = &model.out;
    let through_acceleration = &out.a * g;
    let scale = out.a.abs() * g.abs() + out.wd.abs();
    let mut first = None;
    let mut outputs = Vec::new();
    for i in 0..out.n_outputs() {
        for j in 0..g.ncols() {
            let net = out.wd[(i, j)] - through_acceleration[(i, j)];
            if net.abs() > IMPROPER_TOLERANCE * scale[(i, j)] {
                first.get_or_insert((i, j, through_acceleration[(i, j)].abs() > 0.0));
                outputs.push(model.output_names.get(i).cloned().unwrap_or_default());
                break;
            }
        }
    }
    match first {
        None => Ok(()),
        Some((i, j, via)) => Err(improper(model, i, j, via, outputs)),
    }
}

/// The error for output `output` that depends on the rate of displacement
/// input `input`, saying why and what to use instead.
fn improper(
    model: &CheckedModel,
    output: usize,
    input: usize,
    via_acceleration: bool,
    outputs: Vec<String>,
) -> Error {
    let output = model.output_names.get(output).map_or("?", String::as_str);
    let input = model.w_names.get(input).map_or("?", String::as_str);
    let why = if via_acceleration {
        "its acceleration term is driven through a damper by the prescribed motion (Cw != 0)"
    } else {
        "it contains the rate w' directly (for instance a force across a damper attached to the prescribed motion)"
    };
    let all = outputs
        .iter()
        .map(|o| format!("`{o}`"))
        .collect::<Vec<_>>()
        .join(", ");
    Error::NotProper {
        reason: format!(
            "output `{output}` depends on the rate of displacement input `{input}`: {why}; \
             a step in `{input}` would put an impulse on it, which the proper realization \
             (inputs [w; u]) cannot represent; the outputs that need w' ({all}) are in \
             physical() (inputs [w; w'; u]), and ride_rms and simulation of the physical \
             realization take them"
        ),
        outputs,
    }
}
