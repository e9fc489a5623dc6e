//! The allocation-free time loop shared by every simulation.
//!
//! Up to [`MAX_FIXED_ORDER`] states the loop runs on fixed-size nalgebra
//! types, which the compiler unrolls: the state stays in registers, and each
//! step does the products of a hand-written loop for its size, with only the
//! short loops over inputs and outputs left dynamic. Above that order the
//! per-step work is a dynamic matrix-vector product whose cost dwarfs any
//! overhead, and everything that does not feed back is done outside the
//! loop as matrix-matrix products over the whole record: the input terms
//! `B0 u[k] + B1 u[k+1]` before it (written straight into the state columns
//! they are added to), the outputs `C x[k] + D u[k]` after it.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use super::Response;

/// Largest state order with a fixed-size (unrolled) inner loop.
const MAX_FIXED_ORDER: usize = 8;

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

impl Recursion<'_> {
    /// Runs the recursion over the record `u` (`m x N`, `N >= 1`) from `x0`;
    /// the record moves into the response.
    pub(super) fn run(&self, u: DMatrix<f64>, kind: InputKind, x0: &DVector<f64>) -> Response {
        let (states, outputs) = match self.a.nrows() {
            1 => self.run_fixed::<1>(&u, kind, x0),
            2 => self.run_fixed::<2>(&u, kind, x0),
            3 => self.run_fixed::<3>(&u, kind, x0),
            4 => self.run_fixed::<4>(&u, kind, x0),
            5 => self.run_fixed::<5>(&u, kind, x0),
            6 => self.run_fixed::<6>(&u, kind, x0),
            7 => self.run_fixed::<7>(&u, kind, x0),
            MAX_FIXED_ORDER => self.run_fixed::<MAX_FIXED_ORDER>(&u, kind, x0),
            _ => self.run_dynamic(&u, x0),
        };
        let time = DVector::from_fn(u.ncols(), |k, _| k as f64 * self.h);
        Response {
            time,
            input: u,
            states,
            outputs,
        }
    }

    /// States and outputs for a system of order `N`, in one pass over the record.
    ///
    /// Called only with `N` equal to the order of `A` (the dispatch in
    /// [`Recursion::run`]), so the fixed-size views of `A`, `B0`, `B1`, `C`
    /// and `x0` are in bounds.
    fn run_fixed<const N: usize>(
        &self,
        u: &DMatrix<f64>,
        kind: InputKind,
        x0: &DVector<f64>,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let len = u.ncols();
        let a: SMatrix<f64, N, N> = self.a.fixed_view::<N, N>(0, 0).into_owned();
        let b0 = fixed_columns::<N>(self.b0);
        let b1 = self.b1.map(fixed_columns::<N>);
        let c_rows = fixed_columns::<N>(&self.c.transpose());
        // Many models have no feedthrough; skipping it saves p m products a step.
        let d = self.d.iter().any(|v| v.abs() > 0.0).then_some(self.d);
        let (m, p) = (u.nrows(), c_rows.len());
        let mut states = DMatrix::zeros(N, len);
        let mut outputs = DMatrix::zeros(p, len);
        // Column-major storage: sample k of each record is one contiguous
        // chunk, so the loop walks plain slices; the ranges stay inside them
        // (`u` is `m x len`, the states `N x len`, the outputs `p x len`).
        // The loop over the samples only carries the recursion: nothing in it
        // calls out or reads the state back, so the state stays in registers
        // and is only stored. The outputs, which do not feed back, follow in
        // a second pass over the stored states.
        let (u_data, y_data) = (u.as_slice(), outputs.as_mut_slice());
        let state_columns = states.as_mut_slice().chunks_exact_mut(N);
        let feedthrough = |i: usize, uk: &[f64]| -> f64 {
            d.map_or(0.0, |d| d.row(i).iter().zip(uk).map(|(d, u)| d * u).sum())
        };
        let mut x = x0.fixed_rows::<N>(0).into_owned();
        if kind == InputKind::Constant {
            // The same input at every sample: B0 u + B1 u and D u once.
            let u0 = &u_data[..m];
            let mut forced = SVector::<f64, N>::zeros();
            add_inputs(&mut forced, &b0, u0);
            if let Some(b1) = &b1 {
                add_inputs(&mut forced, b1, u0);
            }
            let direct: Vec<f64> = (0..p).map(|i| feedthrough(i, u0)).collect();
            for xk in state_columns {
                xk.copy_from_slice(x.as_slice());
                // One step past the last sample is computed and dropped:
                // cheaper than a test in the loop.
                x = a * x + forced;
            }
            output_pass(states.as_slice(), y_data, &c_rows, |i, _| direct[i]);
        } else {
            for (k, xk) in state_columns.enumerate() {
                let uk = &u_data[k * m..(k + 1) * m];
                xk.copy_from_slice(x.as_slice());
                if k + 1 < len {
                    let mut next = a * x;
                    add_inputs(&mut next, &b0, uk);
                    if let Some(b1) = &b1 {
                        add_inputs(&mut next, b1, &u_data[(k + 1) * m..(k + 2) * m]);
                    }
                    x = next;
                }
            }
            output_pass(states.as_slice(), y_data, &c_rows, |i, k| {
                feedthrough(i, &u_data[k * m..(k + 1) * m])
            });
        }
        (states, outputs)
    }

    /// States and outputs for a system of any order.
    fn run_dynamic(&self, u: &DMatrix<f64>, x0: &DVector<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
        let (n, len) = (self.a.nrows(), u.ncols());
        let mut states = DMatrix::zeros(n, len);
        states.set_column(0, x0);
        if len > 1 {
            // Column k + 1 starts as the input term of step k; the loop adds A x[k].
            let mut forced = states.columns_mut(1, len - 1);
            forced.gemm(1.0, self.b0, &u.columns(0, len - 1), 0.0);
            if let Some(b1) = self.b1 {
                forced.gemm(1.0, b1, &u.columns(1, len - 1), 1.0);
            }
        }
        // The one scratch vector, allocated before the loop.
        let mut x = DVector::zeros(n);
        for k in 1..len {
            x.copy_from(&states.column(k - 1));
            states.column_mut(k).gemv(1.0, self.a, &x, 1.0);
        }
        let mut outputs = self.c * &states;
        outputs.gemm(1.0, self.d, u, 1.0);
        (states, outputs)
    }
}

/// `y[k] = C x[k] + direct(i, k)` for every sample, from the stored states
/// (`N` per sample) into the outputs (`p` per sample, one per row of `C`).
/// With no outputs (`p = 0`) there is nothing to write.
fn output_pass<const N: usize>(
    states: &[f64],
    outputs: &mut [f64],
    c_rows: &[SVector<f64, N>],
    direct: impl Fn(usize, usize) -> f64,
) {
    let p = c_rows.len();
    if p == 0 {
        return;
    }
    for (k, (xk, yk)) in states
        .chunks_exact(N)
        .zip(outputs.chunks_exact_mut(p))
        .enumerate()
    {
        let xk = SVector::<f64, N>::from_column_slice(xk);
        for (i, (y, c)) in yk.iter_mut().zip(c_rows).enumerate() {
            *y = c.dot(&xk) + direct(i, k);
        }
    }
}

/// The columns of `m` (`N` rows) as fixed-size vectors.
fn fixed_columns<const N: usize>(m: &DMatrix<f64>) -> Vec<SVector<f64, N>> {
    m.column_iter()
        .map(|c| c.fixed_rows::<N>(0).into_owned())
        .collect()
}

/// `x += sum_j b_j u_j`, with `b_j` the columns of an input matrix.
fn add_inputs<const N: usize>(x: &mut SVector<f64, N>, b: &[SVector<f64, N>], u: &[f64]) {
    for (bj, &uj) in b.iter().zip(u) {
        *x += bj * uj;
    }
}
