//! The time loop shared by every simulation.
//!
//! One step is one product with the stacked matrix
//!
//! ```text
//! [x[k+1]]   [A  B0  B1] [x[k]  ]
//! [y[k]  ] = [C  D   0 ] [u[k]  ]
//!                        [u[k+1]]
//! ```
//!
//! (the `u` columns left out for a constant input, whose terms are formed
//! once), by the blocked kernel of `kernel.rs`: the next state and the
//! outputs in one pass, with the record written as it is produced. The loop
//! allocates nothing. Up to 8 states `fixed.rs` runs instead, with the state
//! in registers; above, the same blocked code serves every order, so there
//! is no size at which the cost per sample jumps.

use nalgebra::{DMatrix, DVector};

use super::Response;
use super::kernel::{Block, Blocked, LANES};
use super::response::InputRecord;
use crate::Result;

/// A sampled recursion `x[k+1] = A x[k] + B0 u[k] + B1 u[k+1]`, `y[k] = C x[k] + D u[k]`.
///
/// The shapes are those of a checked [`StateSpace`](crate::StateSpace) and of
/// an input record checked against it: `A` is `n x n`, `B0` and `B1` are
/// `n x m`, `C` is `p x n`, `D` is `p x m`, the record is `m x N`.
pub(super) struct Recursion<'a> {
    pub(super) a: &'a DMatrix<f64>,
    pub(super) b0: &'a DMatrix<f64>,
    pub(super) b1: Option<&'a DMatrix<f64>>,
    pub(super) c: &'a DMatrix<f64>,
    pub(super) d: &'a DMatrix<f64>,
    pub(super) h: f64,
}

/// What the input record holds, so the loop can skip per-sample input work.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum InputKind {
    /// Any record.
    Samples,
    /// Every column equals the first (a step): the input terms are the same
    /// at every sample and are formed once.
    Constant,
}

/// What a run records besides the outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Record {
    /// The states at every sample, by the recursion.
    States,
    /// No states (`Response::states` is `n x 0`), `s` samples per product
    /// (`outputs.rs`).
    OutputsOnly,
}

impl Recursion<'_> {
    /// Runs the recursion over the record `input` (`m x N`, `N >= 1`) from
    /// `x0`; the record moves into the response.
    ///
    /// # Errors
    ///
    /// [`Error::TooLarge`](crate::Error::TooLarge) when the response buffers
    /// cannot be allocated, [`Error::Unsupported`](crate::Error::Unsupported)
    /// when a state or an output overflows f64 (an unstable system over a
    /// long record): a response holding infinities or NaN is never returned
    /// as `Ok`, whether the states are recorded or not.
    pub(super) fn run(
        &self,
        input: InputRecord,
        x0: &DVector<f64>,
        record: Record,
    ) -> Result<Response> {
        let (u, len, kind) = input.parts();
        let (response, states_finite) = match record {
            Record::States => {
                let (states, outputs) = self.produce(u, len, kind, x0)?;
                let time = self.time(len)?;
                let response = Response {
                    time,
                    input,
                    states,
                    outputs,
                    output_names: Vec::new(),
                };
                // Every product of the loop multiplies every entry of the
                // state, zeros included, so a non-finite state makes every
                // later one non-finite: the last state says for all of them.
                let states = &response.states;
                let last = states.ncols().saturating_sub(1);
                let finite =
                    crate::check::all_finite_values(&states.as_slice()[last * states.nrows()..]);
                (response, finite)
            }
            Record::OutputsOnly => {
                let (outputs, finite) = self.outputs_only(u, len, kind, x0)?;
                let time = self.time(len)?;
                let states = DMatrix::zeros(self.a.nrows(), 0);
                let response = Response {
                    time,
                    input,
                    states,
                    outputs,
                    output_names: Vec::new(),
                };
                (response, finite)
            }
        };
        if states_finite && crate::check::all_finite_values(response.outputs.as_slice()) {
            Ok(response)
        } else {
            Err(crate::Error::Unsupported {
                reason:
                    "the response overflows f64 (the system grows without bound over the record)"
                        .to_owned(),
            })
        }
    }

    /// The sample times `k h`, `k < len`.
    fn time(&self, len: usize) -> Result<DVector<f64>> {
        Ok(DVector::from_vec(super::response::filled(len, |k| {
            k as f64 * self.h
        })?))
    }

    /// The states and outputs of `len` samples of `u` (its first column
    /// alone for a constant input) from `x0`.
    fn produce(
        &self,
        u: &DMatrix<f64>,
        len: usize,
        kind: InputKind,
        x0: &DVector<f64>,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let (n, m, p) = (self.a.nrows(), u.nrows(), self.c.nrows());
        if let Some(small) = self.run_small(u, len, kind, x0) {
            return small;
        }
        // Filled in order as the loop produces them, never zeroed first.
        let x_data = super::response::reserved(n.saturating_mul(len))?;
        let y_data = super::response::reserved(p.saturating_mul(len))?;
        let per_sample = match (kind, self.b1) {
            (InputKind::Constant, _) => 0,
            (InputKind::Samples, None) => m,
            (InputKind::Samples, Some(_)) => 2 * m,
        };
        let cols = n + per_sample;
        let stacked = Blocked::new(n + p, cols, |i, j| self.entry(i, j));
        let mut init = vec![[0.0; LANES]; stacked.row_blocks()];
        if kind == InputKind::Constant {
            self.constant_terms(&u.as_slice()[..m], init.as_flattened_mut());
        }
        let mut z = vec![0.0; cols];
        z[..n].copy_from_slice(x0.as_slice());
        let mut records = Records {
            u: u.as_slice(),
            shape: (n, m, p, per_sample),
            len,
            z,
            out: init.clone(),
            init,
            x_data,
            y_data,
        };
        // One tile covers up to 28 rows: its loop is monomorphized per tile
        // height, so the step has no dispatch left in it.
        macro_rules! one_tile {
            ($($t:literal)*) => {
                match stacked.row_blocks() {
                    $($t => records.run(|z, i, o| stacked.tile::<$t>(0, z, i, o)),)*
                    _ => records.run(|z, i, o| stacked.mul_add(z, i, o)),
                }
            };
        }
        one_tile!(1 2 3 4 5 6 7);
        let Records { x_data, y_data, .. } = records;
        let states = DMatrix::from_vec(n, len, x_data);
        let outputs = DMatrix::from_vec(p, len, y_data);
        Ok((states, outputs))
    }

    /// Entry `(i, j)` of the stacked matrix `[A B0 B1; C D 0]`.
    fn entry(&self, i: usize, j: usize) -> f64 {
        let (n, m) = (self.a.nrows(), self.b0.ncols());
        match (i < n, j) {
            (true, j) if j < n => self.a[(i, j)],
            (true, j) if j < n + m => self.b0[(i, j - n)],
            (true, j) => self.b1.map_or(0.0, |b1| b1[(i, j - n - m)]),
            (false, j) if j < n => self.c[(i - n, j)],
            (false, j) if j < n + m => self.d[(i - n, j - n)],
            (false, _) => 0.0,
        }
    }

    /// The terms of a constant input `u0`: `(B0 + B1) u0` on the state rows,
    /// `D u0` on the output rows.
    fn constant_terms(&self, u0: &[f64], terms: &mut [f64]) {
        let n = self.a.nrows();
        for (j, &uj) in u0.iter().enumerate() {
            for (i, t) in terms.iter_mut().take(n).enumerate() {
                *t += (self.b0[(i, j)] + self.b1.map_or(0.0, |b1| b1[(i, j)])) * uj;
            }
            for (i, t) in terms.iter_mut().skip(n).take(self.c.nrows()).enumerate() {
                *t += self.d[(i, j)] * uj;
            }
        }
    }
}

/// The buffers of one run of the loop.
struct Records<'u> {
    /// The input record, `m x N` column-major.
    u: &'u [f64],
    /// `(n, m, p, input entries per sample in z)`.
    shape: (usize, usize, usize, usize),
    /// Number of samples `N`.
    len: usize,
    /// `[x[k]; u[k]; u[k+1]]`, the right-hand side of one step.
    z: Vec<f64>,
    /// The constant part of every step.
    init: Vec<Block>,
    /// `[x[k+1]; y[k]]`.
    out: Vec<Block>,
    /// The states, `n x N` column-major, filled in order.
    x_data: Vec<f64>,
    /// The outputs, `p x N` column-major, filled in order.
    y_data: Vec<f64>,
}

impl Records<'_> {
    /// Every step, with `product(z, init, out)` computing `out = init + M z`.
    #[inline(always)]
    fn run(&mut self, product: impl Fn(&[f64], &[Block], &mut [Block])) {
        let (n, m, p, per_sample) = self.shape;
        let samples = self.len;
        if per_sample == 0 {
            // A constant input: the right-hand side is the state alone, so
            // two block buffers take turns and nothing is copied back.
            let mut current = self.out.clone();
            current.as_flattened_mut()[..n].copy_from_slice(&self.z[..n]);
            for _ in 0..samples {
                let x = &current.as_flattened()[..n];
                self.x_data.extend_from_slice(x);
                product(x, &self.init, &mut self.out);
                self.y_data
                    .extend_from_slice(&self.out.as_flattened()[n..n + p]);
                std::mem::swap(&mut current, &mut self.out);
            }
            return;
        }
        let z = &mut self.z;
        // Column-major records: sample k of each is one contiguous chunk
        // (`u` is `m x N`, the states `n x N`, the outputs `p x N`).
        for k in 0..samples {
            self.x_data.extend_from_slice(&z[..n]);
            if per_sample > 0 {
                z[n..n + m].copy_from_slice(&self.u[k * m..(k + 1) * m]);
                if per_sample > m {
                    // The last step's next state is dropped: any u[k+1] will do.
                    let next = if k + 1 < samples { k + 1 } else { k };
                    z[n + m..].copy_from_slice(&self.u[next * m..(next + 1) * m]);
                }
            }
            product(z, &self.init, &mut self.out);
            let flat = self.out.as_flattened();
            self.y_data.extend_from_slice(&flat[n..n + p]);
            z[..n].copy_from_slice(&flat[..n]);
        }
    }
}
