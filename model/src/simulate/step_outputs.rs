//! The outputs of a constant input without the state record, by matrix products.
//!
//! For a constant input (a step) the lifted system of `outputs.rs` splits in
//! two: the states at the block boundaries, `x[(b+1) s] = A^s x[b s] + w_s`
//! with `w_s` the forced state of one block from rest, carry the recursion;
//! the outputs inside every block, `y[b s + j] = C A^j x[b s] + g_j` with
//! `g_j` the forced output from rest, depend only on the boundary state of
//! their block. So the boundary states are formed first (one `n x n`
//! product a block, the only sequential part), and then every output of the
//! record at once, as the one matrix product `Y = O X + g 1'` of
//! `O = [C; C A; ...; C A^(s-1)]` (`s p x n`) with the boundary states
//! `X` (`n x ceil(N / s)`). That product has no dependency between its
//! columns and runs at the speed of a matrix-matrix product rather than of
//! the matrix-vector products of a time loop; its column-major storage is
//! the output record itself (column `b` holds samples `b s .. b s + s`).
//!
//! `A^s`, `O`, `g` and `w_s` are formed by doubling, from one sample to `s`:
//!
//! ```text
//! O_2s = [O_s; O_s A^s]   g_2s = [g_s; g_s + O_s w_s]   w_2s = A^s w_s + w_s   A^2s = A^s A^s
//! ```
//!
//! **Numerics.** As in `outputs.rs`, every entry is a product of the
//! system's matrices formed by repeated products (here grouped by doubling
//! rather than one factor at a time), the recursion's computation
//! reassociated; the tests check agreement with the recursion to about
//! `1e-12` relative on stable, marginally stable and growing systems.
//! If any power, any entry of `O`, `g`, `w_s` or any boundary state
//! overflows, this path declines and the blocked lifted path of
//! `outputs.rs` runs instead (it halves its blocks until they are finite).

use nalgebra::{DMatrix, DVector};

use super::kernel::{Blocked, LANES};
use super::recursion::Recursion;
use crate::Result;

/// Shortest block, in samples: below, the blocked lifted path is as fast.
const MIN_BLOCK: usize = 8;

/// Longest block, in samples.
const MAX_BLOCK: usize = 1024;

/// Relative cost of a multiply-add of a matrix-matrix product against one
/// of the sequential matrix-vector products: an estimate (the products run
/// several multiply-adds a cycle, the boundary steps wait on each other);
/// the total cost is flat within a factor of two of the best block, so the
/// choice is not sensitive to it.
const PRODUCT_WEIGHT: f64 = 0.35;

/// The block size of least estimated cost for `n` states, `p` outputs and
/// `len` samples: `ceil(len / s)` sequential `n x n` products against the
/// doubling (`log2 s` products of `n x n` and `s p x n` by `n x n`) and the
/// output product `len p n`, weighted by [`PRODUCT_WEIGHT`].
fn block(n: usize, p: usize, len: usize) -> usize {
    let (nf, pf) = (n as f64, p as f64);
    let cost = |s: usize| {
        let sf = s as f64;
        let boundaries = len.div_ceil(s) as f64 * nf * nf;
        let doubling = f64::from(s.trailing_zeros()) * nf * nf * nf + 2.0 * sf * pf * nf * nf;
        boundaries + PRODUCT_WEIGHT * doubling
    };
    let mut best = (MIN_BLOCK, cost(MIN_BLOCK));
    let mut s = 2 * MIN_BLOCK;
    while s <= MAX_BLOCK && s < 2 * len {
        let c = cost(s);
        if c < best.1 {
            best = (s, c);
        }
        s *= 2;
    }
    best.0
}

/// What the doubling forms for blocks of `s` samples.
struct Lifted {
    /// `A^s`.
    power: DMatrix<f64>,
    /// `O`, `s p x n`: row `j p + r` is row `r` of `C A^j`.
    observe: DMatrix<f64>,
    /// `g`, `s p`: the forced outputs of one block from rest, `D u` included.
    forced_outputs: DVector<f64>,
    /// `w_s`: the forced state after one block from rest.
    forced_state: DVector<f64>,
}

impl Recursion<'_> {
    /// The outputs (`p x len`) of the constant input whose terms are
    /// `forcing = (B0 + B1) u` and `direct = D u`, from `x0`, and whether
    /// every state the recursion would have recorded is finite; `None` when
    /// the record is too short to gain or an intermediate overflows (the
    /// caller then runs the blocked lifted path).
    ///
    /// # Errors
    ///
    /// [`Error::TooLarge`](crate::Error::TooLarge) when the output buffer
    /// cannot be allocated.
    pub(super) fn constant_outputs(
        &self,
        len: usize,
        forcing: &DVector<f64>,
        direct: &DVector<f64>,
        x0: &DVector<f64>,
    ) -> Option<Result<(DMatrix<f64>, bool)>> {
        let (n, p) = (self.a.nrows(), self.c.nrows());
        if n == 0 || p == 0 || len < 4 * MIN_BLOCK {
            return None;
        }
        let s = block(n, p, len);
        let lifted = self.doubled(s, forcing, direct)?;
        let blocks = len.div_ceil(s);
        // The boundary states, one product each: x[(b+1) s] = A^s x[b s] + w_s.
        let power = Blocked::new(n, n, |i, j| lifted.power[(i, j)]);
        let mut init = vec![[0.0; LANES]; power.row_blocks()];
        init.as_flattened_mut()[..n].copy_from_slice(lifted.forced_state.as_slice());
        let mut out = init.clone();
        let mut boundaries = DMatrix::zeros(n, blocks);
        boundaries.column_mut(0).copy_from(x0);
        for b in 1..blocks {
            let (done, rest) = boundaries.as_mut_slice().split_at_mut(b * n);
            power.mul_add(&done[(b - 1) * n..], &init, &mut out);
            rest[..n].copy_from_slice(&out.as_flattened()[..n]);
        }
        if !crate::check::all_finite_values(boundaries.as_slice()) {
            return None;
        }
        // x[N-1] by plain steps from the last boundary.
        let last = &boundaries.as_slice()[(blocks - 1) * n..];
        let finite = self.last_state(last, &[], 0, (blocks - 1) * s, len, Some(forcing));
        // Every output at once: Y = O X + g 1'.
        let rows = s * p;
        let mut y = match super::response::reserved(rows.saturating_mul(blocks)) {
            Ok(y) => y,
            Err(e) => return Some(Err(e)),
        };
        for _ in 0..blocks {
            y.extend_from_slice(lifted.forced_outputs.as_slice());
        }
        let mut y = DMatrix::from_vec(rows, blocks, y);
        y.gemm(1.0, &lifted.observe, &boundaries, 1.0);
        let mut data: Vec<f64> = y.data.into();
        data.truncate(p * len);
        Some(Ok((DMatrix::from_vec(p, len, data), finite)))
    }

    /// `A^s`, `O`, `g` and `w_s` by doubling from one sample, or `None` if
    /// one of them overflows.
    fn doubled(&self, s: usize, forcing: &DVector<f64>, direct: &DVector<f64>) -> Option<Lifted> {
        let mut lifted = Lifted {
            power: self.a.clone(),
            observe: self.c.clone(),
            forced_outputs: direct.clone(),
            forced_state: forcing.clone(),
        };
        let (n, p) = (self.a.nrows(), self.c.nrows());
        let mut samples = 1;
        while samples < s {
            let rows = samples * p;
            let later = &lifted.observe * &lifted.power;
            let mut observe = DMatrix::zeros(2 * rows, n);
            observe.rows_mut(0, rows).copy_from(&lifted.observe);
            observe.rows_mut(rows, rows).copy_from(&later);
            let mut outputs = DVector::zeros(2 * rows);
            outputs.rows_mut(0, rows).copy_from(&lifted.forced_outputs);
            let shifted = &lifted.observe * &lifted.forced_state + &lifted.forced_outputs;
            outputs.rows_mut(rows, rows).copy_from(&shifted);
            lifted.forced_state = &lifted.power * &lifted.forced_state + &lifted.forced_state;
            lifted.power = &lifted.power * &lifted.power;
            lifted.observe = observe;
            lifted.forced_outputs = outputs;
            samples *= 2;
        }
        let finite = [
            lifted.power.as_slice(),
            lifted.observe.as_slice(),
            lifted.forced_outputs.as_slice(),
            lifted.forced_state.as_slice(),
        ]
        .iter()
        .all(|v| crate::check::all_finite_values(v));
        finite.then_some(lifted)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_balance_the_boundaries_against_the_doubling() {
        // the design loop's orders: long enough blocks that the boundary
        // products are a small part, short enough that the doubling is too
        for n in [11, 19, 25, 37] {
            let s = block(n, 1, 10_001);
            assert!((32..=256).contains(&s), "n = {n}: s = {s}");
        }
        // a short record: the shortest block
        assert_eq!(block(37, 1, 40), MIN_BLOCK);
    }
}
