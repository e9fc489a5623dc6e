//! The loop at fixed size, for the orders whose state fits in registers.
//!
//! Up to [`MAX_FIXED_ORDER`] states the loop runs on fixed-size nalgebra
//! types, which the compiler unrolls: the state stays in registers, and each
//! step does the products of a hand-written loop for its size, with only the
//! short loops over inputs and outputs left dynamic. The product `A x` is
//! written out (`product`) so that it is always inlined. A step's single
//! output is formed in the same pass; several outputs, or the outputs of a
//! varying input, follow in a second pass over the stored states. At these
//! orders it is up to three times faster than the blocked loop, whose
//! per-step copies and dynamic column loop cost more than the product.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use super::recursion::{InputKind, Recursion};
use crate::Result;

/// Largest state order with a fixed-size (unrolled) inner loop.
pub(super) const MAX_FIXED_ORDER: usize = 8;

impl Recursion<'_> {
    /// States and outputs at fixed size, or `None` above [`MAX_FIXED_ORDER`],
    /// over `len` samples of `u` (its first column alone for a constant input).
    pub(super) fn run_small(
        &self,
        u: &DMatrix<f64>,
        len: usize,
        kind: InputKind,
        x0: &DVector<f64>,
    ) -> Option<Result<(DMatrix<f64>, DMatrix<f64>)>> {
        Some(match self.a.nrows() {
            1 => self.run_fixed::<1>(u, len, kind, x0),
            2 => self.run_fixed::<2>(u, len, kind, x0),
            3 => self.run_fixed::<3>(u, len, kind, x0),
            4 => self.run_fixed::<4>(u, len, kind, x0),
            5 => self.run_fixed::<5>(u, len, kind, x0),
            6 => self.run_fixed::<6>(u, len, kind, x0),
            7 => self.run_fixed::<7>(u, len, kind, x0),
            MAX_FIXED_ORDER => self.run_fixed::<MAX_FIXED_ORDER>(u, len, kind, x0),
            _ => return None,
        })
    }

    /// States and outputs for a system of order `N`, in one pass over the record.
    ///
    /// Called only with `N` equal to the order of `A` (the dispatch in
    /// [`Recursion::run_small`]), so the fixed-size views of `A`, `B0`, `B1`, `C`
    /// and `x0` are in bounds.
    fn run_fixed<const N: usize>(
        &self,
        u: &DMatrix<f64>,
        len: usize,
        kind: InputKind,
        x0: &DVector<f64>,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        let a: SMatrix<f64, N, N> = self.a.fixed_view::<N, N>(0, 0).into_owned();
        let b0 = fixed_columns::<N>(self.b0);
        let b1 = self.b1.map(fixed_columns::<N>);
        let c_rows = fixed_columns::<N>(&self.c.transpose());
        // Many models have no feedthrough; skipping it saves p m products a step.
        let d = self.d.iter().any(|v| v.abs() > 0.0).then_some(self.d);
        let (m, p) = (u.nrows(), c_rows.len());
        // Column-major storage: sample k of each record is one contiguous
        // chunk, so the loop walks plain slices; the ranges stay inside them
        // (`u` is `m x len`, the states `N x len`, the outputs `p x len`).
        // For a varying input the loop over the samples only carries the
        // recursion, and the outputs, which do not feed back, follow in a
        // second pass over the stored states.
        let u_data = u.as_slice();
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
            if let ([c], [direct]) = (c_rows.as_slice(), direct.as_slice()) {
                // One output: formed in the same pass, while the state is in
                // registers, with no loop over the outputs.
                let mut states = super::response::zeroed(N, len)?;
                let mut outputs = super::response::zeroed(1, len)?;
                let samples = states
                    .as_mut_slice()
                    .chunks_exact_mut(N)
                    .zip(outputs.as_mut_slice());
                for (xk, y) in samples {
                    xk.copy_from_slice(x.as_slice());
                    *y = c.dot(&x) + direct;
                    x = product(&a, &x) + forced;
                }
                return Ok((states, outputs));
            }
            if N < MAX_FIXED_ORDER {
                // The loop only advances and stores the state, which stays
                // in registers; the outputs follow in a second pass (measured
                // faster at these orders than forming them in the loop).
                let mut states = super::response::zeroed(N, len)?;
                let mut outputs = super::response::zeroed(p, len)?;
                for xk in states.as_mut_slice().chunks_exact_mut(N) {
                    xk.copy_from_slice(x.as_slice());
                    x = product(&a, &x) + forced;
                }
                output_pass(
                    states.as_slice(),
                    outputs.as_mut_slice(),
                    &c_rows,
                    |i, _| direct[i],
                );
                return Ok((states, outputs));
            }
            // At 8 states the outputs are formed in the same pass, while
            // the state is in registers (measured 1.2x faster than two
            // passes), into records sized in advance.
            let mut states = super::response::zeroed(N, len)?;
            let mut outputs = super::response::zeroed(p, len)?;
            if p == 0 {
                for xk in states.as_mut_slice().chunks_exact_mut(N) {
                    xk.copy_from_slice(x.as_slice());
                    x = product(&a, &x) + forced;
                }
                return Ok((states, outputs));
            }
            let samples = states
                .as_mut_slice()
                .chunks_exact_mut(N)
                .zip(outputs.as_mut_slice().chunks_exact_mut(p));
            for (xk, yk) in samples {
                xk.copy_from_slice(x.as_slice());
                for ((y, c), direct) in yk.iter_mut().zip(&c_rows).zip(&direct) {
                    *y = c.dot(&x) + direct;
                }
                // One step past the last sample is computed and dropped:
                // cheaper than a test in the loop.
                x = product(&a, &x) + forced;
            }
            return Ok((states, outputs));
        }
        let mut states = super::response::zeroed(N, len)?;
        let mut outputs = super::response::zeroed(p, len)?;
        let y_data = outputs.as_mut_slice();
        {
            let state_columns = states.as_mut_slice().chunks_exact_mut(N);
            for (k, xk) in state_columns.enumerate() {
                let uk = &u_data[k * m..(k + 1) * m];
                xk.copy_from_slice(x.as_slice());
                if k + 1 < len {
                    let mut next = product(&a, &x);
                    add_inputs(&mut next, &b0, uk);
                    if let Some(b1) = &b1 {
                        add_inputs(&mut next, b1, &u_data[(k + 1) * m..(k + 2) * m]);
                    }
                    x = next;
                }
            }
        }
        output_pass(states.as_slice(), y_data, &c_rows, |i, k| {
            feedthrough(i, &u_data[k * m..(k + 1) * m])
        });
        Ok((states, outputs))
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

/// `A x`, column by column in the order of nalgebra's product (so with the
/// same rounding), always inlined: at 8 states the compiler called
/// nalgebra's product out of line, copying `A` at every step (measured
/// 1.6x the hand-written loop).
#[inline(always)]
fn product<const N: usize>(a: &SMatrix<f64, N, N>, x: &SVector<f64, N>) -> SVector<f64, N> {
    let mut y = a.column(0) * x[0];
    for j in 1..N {
        y += a.column(j) * x[j];
    }
    y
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
