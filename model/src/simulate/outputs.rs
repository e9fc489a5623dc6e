//! The outputs without the state record, `s` samples per product.
//!
//! When the states are not wanted, the recursion is advanced a block of `s`
//! samples at a time. With the input streams `B0 u[k]` and `B1 u[k+1]` (the
//! second only for a linear hold) and, for a constant input, the forcing
//! `f = (B0 + B1) u` and the feedthrough `d = D u`:
//!
//! ```text
//! x[k+s] = A^s x[k] + sum_{i<s} A^(s-1-i) (B0 u[k+i] + B1 u[k+i+1] + f)
//! y[k+j] = C A^j x[k] + sum_{i<j} C A^(j-1-i) (B0 u[k+i] + B1 u[k+i+1] + f)
//!          + D u[k+j] + d                                     (j < s)
//! ```
//!
//! which is one product of the blocked kernel with the stacked matrix
//! `[A^s, A^(s-1) B, ..., B; O, T]` on `[x[k]; u[k]; ...; u[k+s-1]]`, where
//! `O = [C; C A; ...; C A^(s-1)]` and `T` is the block lower-triangular
//! Toeplitz matrix of the Markov parameters `C A^l B` with `D` on its
//! diagonal: the lifted system of multirate control (T. Chen and B. Francis,
//! *Optimal Sampled-Data Control Systems*, Springer, 1995), whose state is
//! the state every `s` samples and whose outputs are the `s` samples in
//! between. A constant input needs no input columns: its terms are the
//! forced response from rest over one block, formed once. The product costs
//! `(n + s p)(n + s m')` multiply-adds for `s` samples (`m'` input entries a
//! sample: `m`, `2 m` for a linear hold, none for a constant input), against
//! `(n + p)(n + m')` a sample for the recursion: for a step `n^2 / s + p n`
//! a sample, `O(p n)` once `s >= n / p`.
//!
//! **Numerics.** It is the recursion's computation reassociated: every entry
//! of the stacked matrix is a product of `A`, `B`, `C`, `D` formed by
//! repeated products (`A^s` by `log2 s` squarings, `C A^j` and `A^l B` one
//! factor at a time), so its rounding error is of the order of the
//! recursion's (a few `eps` times the norms of the same products); the tests
//! check agreement with the recursion to about `1e-12` relative on stable,
//! marginally stable and growing systems.
//!
//! **Block size.** `s` is the power of two that minimises the multiply-adds
//! of the whole run: the loop, `ceil(N / s)` products of the padded stacked
//! matrix, plus forming that matrix (`log2 s` squarings of `n^3`, `s p n^2`
//! for `O`, `s n^2 m'` for the input columns, `s n^2` for the forced
//! response of a constant input). A step of 10,001 samples and one output
//! gets `s = 64` from 5 to 64 states (the loop then costs about `p n`
//! a sample, and longer blocks would cost more to form than they save); a
//! record of one input and one output gets `s` near `n` (8 at 5 states, 32
//! at 37), where the input columns `s m` balance the state's `n`; with as
//! many outputs as states the blocks are short (2 to 4), and a record too
//! short to pay for the powers gets `s = 1`, the plain recursion without the
//! state record. The stacked matrix
//! is capped at [`MAX_ENTRIES`] so that it stays in the second-level cache.
//! If a power of `A` overflows (a system growing so fast that `A^s` exceeds
//! f64), `s` is halved until the matrix is finite: at `s = 1` it holds only
//! the system's own matrices and is always used (a term that overflows there
//! overflows in the recursion too, and the result is checked).
//!
//! A diverging simulation is refused as `lsim` refuses it: the states at the
//! block boundaries and the last state `x[N-1]` (formed by plain steps from
//! the last boundary) are checked, and non-finite values propagate through
//! every later product, as they do in the recursion.

use nalgebra::{DMatrix, DVector};

use super::kernel::{Block, Blocked, LANES};
use super::recursion::{InputKind, Recursion};
use crate::Result;

/// Largest block, in samples.
const MAX_BLOCK: usize = 1024;

/// Most entries of the stacked matrix (2 MiB of f64).
const MAX_ENTRIES: usize = 1 << 18;

/// What a block product needs to know about the problem.
#[derive(Debug, Clone, Copy)]
struct Sizes {
    n: usize,
    m: usize,
    p: usize,
    /// Input streams per sample: 0 (constant input), 1 (`B0 u[k]`), 2 (and `B1 u[k+1]`).
    streams: usize,
    len: usize,
}

impl Sizes {
    /// Input entries per sample in the right-hand side.
    fn per_sample(&self) -> usize {
        self.streams * self.m
    }

    /// Rows and columns of the stacked matrix for blocks of `s` samples.
    fn stacked_shape(&self, s: usize) -> (usize, usize) {
        (self.n + s * self.p, self.n + s * self.per_sample())
    }

    /// Multiply-adds of the whole run with blocks of `s` samples.
    fn cost(&self, s: usize) -> f64 {
        let (rows, cols) = self.stacked_shape(s);
        let (n, p, mi) = (self.n as f64, self.p as f64, self.per_sample() as f64);
        let sf = s as f64;
        let products = self.len.div_ceil(s) as f64;
        let padded = rows.div_ceil(LANES) as f64 * LANES as f64;
        let squarings = f64::from(s.trailing_zeros()) * n * n * n;
        let forced = if self.streams == 0 { sf * n * n } else { 0.0 };
        let setup = squarings + sf * p * n * n + sf * n * n * mi + sf * sf * p * mi + forced;
        products * padded * cols as f64 + setup
    }

    /// The block size of least cost (see the module documentation).
    fn block(&self) -> usize {
        if self.n == 0 {
            // no state to carry from block to block: nothing to save
            return 1;
        }
        let mut best = (1, self.cost(1));
        let mut s = 2;
        while s <= MAX_BLOCK {
            let (rows, cols) = self.stacked_shape(s);
            if rows.saturating_mul(cols) > MAX_ENTRIES {
                break;
            }
            let cost = self.cost(s);
            if cost < best.1 {
                best = (s, cost);
            }
            s *= 2;
        }
        best.0
    }
}

/// An `n x n` matrix in blocked form, with the buffers of its products.
struct Operator {
    matrix: Blocked,
    zero: Vec<Block>,
    out: Vec<Block>,
    n: usize,
}

impl Operator {
    fn new(n: usize, entry: impl Fn(usize, usize) -> f64) -> Self {
        let matrix = Blocked::new(n, n, entry);
        let zero = vec![[0.0; LANES]; matrix.row_blocks()];
        let out = zero.clone();
        Self {
            matrix,
            zero,
            out,
            n,
        }
    }

    /// `into = M v`.
    fn apply(&mut self, v: &[f64], into: &mut [f64]) {
        self.matrix.mul_add(v, &self.zero, &mut self.out);
        into.copy_from_slice(&self.out.as_flattened()[..self.n]);
    }
}

/// `P^2` for a square `P`, column by column through the blocked kernel.
fn square(p: &DMatrix<f64>) -> DMatrix<f64> {
    let n = p.nrows();
    let mut op = Operator::new(n, |i, j| p[(i, j)]);
    let mut out = DMatrix::zeros(n, n);
    for (column, into) in p
        .as_slice()
        .chunks_exact(n)
        .zip(out.as_mut_slice().chunks_exact_mut(n))
    {
        op.apply(column, into);
    }
    out
}

/// The stacked matrix and the constant part of every block product.
struct Stacked {
    matrix: Blocked,
    init: Vec<Block>,
}

impl Recursion<'_> {
    /// The outputs (`p x N`) of `N = len` samples of the record `u` (its
    /// first column alone for a constant input) from `x0`, and whether every
    /// state the recursion would have recorded is finite.
    ///
    /// # Errors
    ///
    /// [`Error::TooLarge`](crate::Error::TooLarge) when the output buffer
    /// cannot be allocated.
    pub(super) fn outputs_only(
        &self,
        u: &DMatrix<f64>,
        len: usize,
        kind: InputKind,
        x0: &DVector<f64>,
    ) -> Result<(DMatrix<f64>, bool)> {
        let (n, m, p) = (self.a.nrows(), u.nrows(), self.c.nrows());
        let streams = match (kind, self.b1) {
            (InputKind::Constant, _) => 0,
            (InputKind::Samples, None) => 1,
            (InputKind::Samples, Some(_)) => 2,
        };
        let sizes = Sizes {
            n,
            m,
            p,
            streams,
            len,
        };
        let u_data = u.as_slice();
        // The terms of a constant input: (B0 + B1) u and D u.
        let (forcing, direct) = if kind == InputKind::Constant {
            let u0 = DVector::from_column_slice(&u_data[..m]);
            let mut f = self.b0 * &u0;
            if let Some(b1) = self.b1 {
                f += b1 * &u0;
            }
            (Some(f), Some(self.d * &u0))
        } else {
            (None, None)
        };
        if let (Some(f), Some(d)) = (forcing.as_ref(), direct.as_ref()) {
            // A constant input: the boundary states, then every output in
            // one matrix product (`step_outputs.rs`), when it applies.
            if let Some(done) = self.constant_outputs(len, f, d, x0) {
                return done;
            }
        }
        let mut s = sizes.block();
        let stacked = loop {
            match self.stacked(sizes, s, forcing.as_ref(), direct.as_ref()) {
                Some(stacked) => break stacked,
                // s = 1 is always accepted
                None => s /= 2,
            }
        };
        let per_block = s * sizes.per_sample();
        let cols = sizes.stacked_shape(s).1;
        let mut z = vec![0.0; cols];
        z[..n].copy_from_slice(x0.as_slice());
        let mut out = stacked.init.clone();
        let mut y_data = super::response::reserved(p.saturating_mul(len))?;
        let mut finite = true;
        let mut k0 = 0;
        while k0 < len {
            let take = (len - k0).min(s);
            if per_block > 0 {
                // z = [x; u[k0 .. k0+s]; u[k0+1 .. k0+s+1]], zeros past the
                // record: they reach only samples that are dropped.
                for t in 0..streams {
                    let start = (k0 + t).min(len) * m;
                    let end = ((k0 + t + s).min(len) * m).max(start);
                    let slot = &mut z[n + t * s * m..n + (t + 1) * s * m];
                    slot[..end - start].copy_from_slice(&u_data[start..end]);
                    slot[end - start..].fill(0.0);
                }
            }
            if k0 + s >= len {
                // The last block: x[N-1] by plain steps from its first state.
                finite &= self.last_state(&z[..n], u_data, m, k0, len, forcing.as_ref());
            }
            stacked.matrix.mul_add(&z, &stacked.init, &mut out);
            let flat = out.as_flattened();
            y_data.extend_from_slice(&flat[n..n + take * p]);
            k0 += s;
            if k0 < len {
                z[..n].copy_from_slice(&flat[..n]);
                finite &= crate::check::all_finite_values(&z[..n]);
            }
        }
        Ok((DMatrix::from_vec(p, len, y_data), finite))
    }

    /// Whether `x[N-1]`, reached by plain steps from `x = x[k0]`, is finite.
    pub(super) fn last_state(
        &self,
        x: &[f64],
        u: &[f64],
        m: usize,
        k0: usize,
        len: usize,
        forcing: Option<&DVector<f64>>,
    ) -> bool {
        let n = x.len();
        let mut x = x.to_vec();
        if k0 + 1 >= len {
            return crate::check::all_finite_values(&x);
        }
        // The blocked product multiplies every entry, zeros included: a
        // non-finite state propagates as it does through the recursion's.
        let mut a = Operator::new(n, |i, j| self.a[(i, j)]);
        let mut next = vec![0.0; n];
        for k in k0..len - 1 {
            a.apply(&x, &mut next);
            for (i, v) in next.iter_mut().enumerate() {
                let mut sum = forcing.map_or(0.0, |f| f[i]);
                if forcing.is_none() {
                    for j in 0..m {
                        sum += self.b0[(i, j)] * u[k * m + j];
                        if let Some(b1) = self.b1 {
                            sum += b1[(i, j)] * u[(k + 1) * m + j];
                        }
                    }
                }
                *v += sum;
            }
            std::mem::swap(&mut x, &mut next);
        }
        crate::check::all_finite_values(&x)
    }

    /// The stacked matrix for blocks of `s` samples, or `None` if one of
    /// its entries overflows.
    fn stacked(
        &self,
        sizes: Sizes,
        s: usize,
        forcing: Option<&DVector<f64>>,
        direct: Option<&DVector<f64>>,
    ) -> Option<Stacked> {
        let Sizes {
            n, m, p, streams, ..
        } = sizes;
        let a = self.a;
        // A^s by squarings (s is a power of two).
        let mut a_s = a.clone();
        for _ in 0..s.trailing_zeros() {
            a_s = square(&a_s);
        }
        // O_j = C A^j, row by row: (C A^j)' = A' (C A^(j-1))'; row r of
        // O_j is o[j][r n .. (r + 1) n].
        let mut a_t = Operator::new(n, |i, j| a[(j, i)]);
        let mut o: Vec<Vec<f64>> = Vec::with_capacity(s);
        o.push(self.c.transpose().as_slice().to_vec());
        for j in 1..s {
            let mut next = vec![0.0; p * n];
            for (row, into) in o[j - 1].chunks_exact(n).zip(next.chunks_exact_mut(n)) {
                a_t.apply(row, into);
            }
            o.push(next);
        }
        // Per stream t: A^l B_t for l < s and the Markov parameters C A^l B_t.
        let mut a_op = Operator::new(n, |i, j| a[(i, j)]);
        let inputs: Vec<&DMatrix<f64>> = [Some(self.b0), self.b1]
            .into_iter()
            .flatten()
            .take(streams)
            .collect();
        let mut powers_b: Vec<Vec<DMatrix<f64>>> = Vec::with_capacity(streams);
        let mut markov: Vec<Vec<DMatrix<f64>>> = Vec::with_capacity(streams);
        for b in &inputs {
            let mut ab: Vec<DMatrix<f64>> = Vec::with_capacity(s);
            ab.push((*b).clone());
            for l in 1..s {
                let mut next = DMatrix::zeros(n, m);
                for (column, into) in ab[l - 1]
                    .as_slice()
                    .chunks_exact(n)
                    .zip(next.as_mut_slice().chunks_exact_mut(n))
                {
                    a_op.apply(column, into);
                }
                ab.push(next);
            }
            let markov_of = |oj: &Vec<f64>| {
                DMatrix::from_fn(p, m, |r, c| {
                    let row = &oj[r * n..(r + 1) * n];
                    row.iter().zip(b.column(c).iter()).map(|(o, b)| o * b).sum()
                })
            };
            markov.push(o.iter().map(markov_of).collect());
            powers_b.push(ab);
        }
        // The constant input's terms: the forced response from rest over a
        // block, w[0] = 0, w[j+1] = A w[j] + f; state rows w[s], output rows
        // C w[j] + d.
        let mut init = vec![[0.0; LANES]; (n + s * p).div_ceil(LANES).max(1)];
        if let (Some(f), Some(d)) = (forcing, direct) {
            let flat = init.as_flattened_mut();
            let mut w = vec![0.0; n];
            let mut next = vec![0.0; n];
            for j in 0..s {
                for (r, y) in flat[n + j * p..n + (j + 1) * p].iter_mut().enumerate() {
                    let c_row = &o[0][r * n..(r + 1) * n];
                    *y = c_row.iter().zip(&w).map(|(c, w)| c * w).sum::<f64>() + d[r];
                }
                a_op.apply(&w, &mut next);
                for (w, (a_w, f)) in w.iter_mut().zip(next.iter().zip(f.iter())) {
                    *w = a_w + f;
                }
            }
            flat[..n].copy_from_slice(&w);
            if s > 1 && !crate::check::all_finite_values(flat) {
                return None;
            }
        }
        let (rows, cols) = sizes.stacked_shape(s);
        let entry = |i: usize, j: usize| -> f64 {
            if j < n {
                return if i < n {
                    a_s[(i, j)]
                } else {
                    let (js, r) = ((i - n) / p, (i - n) % p);
                    o[js][r * n + j]
                };
            }
            // input column: stream t, sample is of the block, channel c
            let q = j - n;
            let (t, rem) = (q / (s * m), q % (s * m));
            let (is, c) = (rem / m, rem % m);
            if i < n {
                return powers_b[t][s - 1 - is][(i, c)];
            }
            let (js, r) = ((i - n) / p, (i - n) % p);
            match is.cmp(&js) {
                std::cmp::Ordering::Less => markov[t][js - 1 - is][(r, c)],
                std::cmp::Ordering::Equal if t == 0 => self.d[(r, c)],
                _ => 0.0,
            }
        };
        let matrix = Blocked::new(rows, cols, entry);
        // At s = 1 the matrix holds the checked system matrices and the
        // terms `(B0 + B1) u`, `D u`, which may overflow exactly as they do
        // in the recursion: they are kept, and the result is checked.
        (s == 1 || matrix.all_finite()).then_some(Stacked { matrix, init })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(n: usize, m: usize, p: usize, streams: usize, len: usize) -> usize {
        Sizes {
            n,
            m,
            p,
            streams,
            len,
        }
        .block()
    }

    #[test]
    fn block_sizes_follow_the_cost_model() {
        // a long step of one output: blocks of at least n samples
        for n in [5, 11, 19, 37, 64] {
            let s = block(n, 1, 1, 0, 10_001);
            assert!(s >= n, "n = {n}: s = {s}");
        }
        // a record of one input and one output: s near n
        for n in [5, 11, 19, 37, 64] {
            let s = block(n, 1, 1, 1, 10_001);
            assert!(s >= n / 4 && s <= 4 * n, "n = {n}: s = {s}");
        }
        // as many outputs as states: short blocks, which still share the
        // state update among their samples
        assert!(block(20, 1, 20, 1, 10_001) <= 4);
        // a record too short to pay for the powers: the plain recursion
        assert_eq!(block(20, 1, 1, 0, 2), 1);
        assert_eq!(block(20, 1, 1, 1, 3), 1);
    }
}
