//! Structure-preserving doubling for `X = A' X (I + G X)^-1 A + H`.
//!
//! With `G = B R^-1 B'` this is the DARE without cross term. The iteration
//! (Chu, Fan, Lin and Wang, 2004; convergence analysis by Lin and Xu, 2006)
//!
//! ```text
//! W_k     = I + G_k H_k
//! A_{k+1} = A_k W_k^-1 A_k
//! G_{k+1} = G_k + A_k W_k^-1 G_k A_k'
//! H_{k+1} = H_k + A_k' H_k W_k^-1 A_k
//! ```
//!
//! works on the symplectic pencil without forming it: `H_k` tends to the
//! stabilizing solution quadratically, at the rate `(|l_in| / |l_out|)^(2^k)` set
//! by the pencil eigenvalues closest to the unit circle, so a closed-loop pole at
//! `1 - 1e-8` costs about 32 iterations and no accuracy.

use nalgebra::DMatrix;

use crate::check::all_finite;
use crate::linalg::{invert_in_place, norm1, symmetrize};
use crate::{Error, Result};

/// Largest `|A_k| / |A_0|` (Frobenius norms) at which the history of the
/// change of `H_k` is trusted to stop the doubling (see [`doubling`]): the
/// error then left, about `(|A_k| / |A_0|)^2`, is below the `1e-8` of the
/// rounding floor.
const SETTLED_A: f64 = 1e-4;

/// What the doubling iteration returns: the approximate solution and the
/// number of doublings it took.
pub(crate) struct Doubling {
    /// Approximate stabilizing solution.
    pub(crate) x: DMatrix<f64>,
    /// Doublings performed.
    pub(crate) iterations: usize,
}

/// Runs the doubling iteration until the relative change of `H_k` is below
/// `tolerance`, or, once `A_k` has settled ([`SETTLED_A`]), until the
/// quadratic convergence seen so far predicts that the next step would
/// change `H_k` by less than rounding.
///
/// Each step costs about `9 n^3` multiply-adds, eight of them in six matrix
/// products (nalgebra's `gemm`, which hands a product whose dimensions all
/// exceed 5 to `matrixmultiply` and its FMA kernel): `W_k = I + G_k H_k`; `W_k` is
/// inverted in place by Gauss-Jordan elimination (`n^3`, whose inverse also
/// gives the 1-norm condition number that detects a breakdown);
/// `W_k^-1 [A_k | G_k]` and `A_k (W_k^-1 [A_k | G_k])` are one product each
/// with `2n` columns; `H_k (W_k^-1 A_k)`, and the two updates with `A_k'`
/// formed once. The iterates live in a workspace allocated once.
///
/// # Errors
///
/// [`Error::NoStabilizingSolution`] when `I + G_k H_k` becomes singular (only
/// possible when `G` or `H` is indefinite, see [`Workspace::step`]) or the
/// iterates overflow (no stabilizing solution, or the shift chosen by the
/// caller is unlucky); [`Error::NoConvergence`] after `max_iterations`.
pub(crate) fn doubling(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    h: &DMatrix<f64>,
    tolerance: f64,
    max_iterations: usize,
) -> Result<Doubling> {
    let mut ws = Workspace::new(a, g, h);
    let a0_norm = ws.a_norm();
    let mut change = f64::INFINITY;
    for iteration in 1..=max_iterations {
        let before = change;
        ws.step().ok_or_else(|| breakdown(iteration))?;
        change = ws.change();
        let size = ws.h_next.norm();
        std::mem::swap(&mut ws.h, &mut ws.h_next);
        // In the quadratic regime the errors square from step to step, so
        // the next change is about `change (change / before)^2`; once that is
        // far below rounding (a margin of 1e3 for the tail of ill-conditioned
        // problems, where the rate flattens), the next step would only add
        // rounding.
        // (`before` is infinite after the first step: no prediction yet)
        let ratio = change / before;
        let predicted = if before.is_finite() {
            change * ratio * ratio
        } else {
            f64::INFINITY
        };
        // converged, or stagnating at the rounding floor of an ill-conditioned
        // problem (Newton refinement and the residual check follow anyway)
        let stagnating = change >= before && change <= 1e-8 * size;
        // Both judge the change by its history, which a mode near the unit
        // circle weighted little next to a fast one deceives: once the fast
        // part has converged, the change drops by orders (a "quadratic" fall)
        // and then grows again with the slow part. The error left in `H_k`
        // is about `(|A_k| / |A_0|)^2` relative, so they count only once
        // `A_k` has settled.
        let settled = ws.a_norm() <= SETTLED_A * a0_norm;
        if change <= tolerance * size
            || (settled && (predicted <= 1e-3 * f64::EPSILON * size || stagnating))
            || ws.a_is_zero()
        {
            return Ok(Doubling {
                x: ws.h,
                iterations: iteration,
            });
        }
    }
    Err(Error::NoConvergence {
        algorithm: "structure-preserving doubling (DARE)",
        iterations: max_iterations,
        residual: change / ws.h.norm().max(f64::MIN_POSITIVE),
    })
}

/// The iterates and the scratch matrices of one doubling run.
struct Workspace {
    /// `[A_k | G_k]`, `n x 2n`.
    ag: DMatrix<f64>,
    /// `H_k`.
    h: DMatrix<f64>,
    /// `H_{k+1}` while a step forms it.
    h_next: DMatrix<f64>,
    /// `I + G_k H_k`, then its inverse.
    w: DMatrix<f64>,
    /// `W_k^-1 [A_k | G_k]`.
    v: DMatrix<f64>,
    /// `A_k W_k^-1 [A_k | G_k]`.
    av: DMatrix<f64>,
    /// `A_k'`.
    at: DMatrix<f64>,
    /// `H_k W_k^-1 A_k`.
    s: DMatrix<f64>,
    /// Pivot column and row interchanges of the in-place inversion.
    column: Vec<f64>,
    swaps: Vec<usize>,
    /// Reciprocal condition number of `W_k` at or below which it counts as
    /// singular (see [`Workspace::step`]).
    rcond_floor: f64,
}

impl Workspace {
    fn new(a: &DMatrix<f64>, g: &DMatrix<f64>, h: &DMatrix<f64>) -> Self {
        let n = a.nrows();
        let mut ag = DMatrix::zeros(n, 2 * n);
        ag.columns_mut(0, n).copy_from(a);
        let mut g = g.clone();
        symmetrize(&mut g);
        ag.columns_mut(n, n).copy_from(&g);
        let mut h = h.clone();
        symmetrize(&mut h);
        let rcond_floor = if semidefinite(&g) && semidefinite(&h) {
            0.0
        } else {
            n as f64 * f64::EPSILON
        };
        let square = || DMatrix::zeros(n, n);
        Self {
            ag,
            h,
            h_next: square(),
            w: square(),
            v: DMatrix::zeros(n, 2 * n),
            av: DMatrix::zeros(n, 2 * n),
            at: square(),
            s: square(),
            column: vec![0.0; n],
            swaps: vec![0; n],
            rcond_floor,
        }
    }

    /// One doubling step: `A_k` and `G_k` replaced in place, `H_{k+1}` in
    /// `h_next`; `None` on a singular `W_k` or a non-finite iterate.
    ///
    /// With `G_0` and `H_0` positive semidefinite every `G_k`, `H_k` is, and
    /// `W_k = I + G_k H_k` is similar to `I + H^1/2 G H^1/2` (eigenvalues at
    /// least one): it cannot be singular, and a condition number beyond
    /// `1 / (n eps)` only reflects the size of `G H` (`Q R^-1` of `1e16`),
    /// so only a zero pivot or a non-finite inverse counts as a breakdown.
    fn step(&mut self) -> Option<()> {
        let n = self.h.nrows();
        // W = I + G H
        self.w.gemm(1.0, &self.ag.columns(n, n), &self.h, 0.0);
        for i in 0..n {
            self.w[(i, i)] += 1.0;
        }
        invert_in_place(
            &mut self.w,
            &mut self.column,
            &mut self.swaps,
            self.rcond_floor,
        )?;
        // V = W^-1 [A | G], then A V = [A W^-1 A | A W^-1 G]
        self.v.gemm(1.0, &self.w, &self.ag, 0.0);
        self.av.gemm(1.0, &self.ag.columns(0, n), &self.v, 0.0);
        // A' formed once: nalgebra's `gemm_tr` is a loop of dot products
        self.ag.columns(0, n).transpose_to(&mut self.at);
        // H + A' (H W^-1 A)
        self.s.gemm(1.0, &self.h, &self.v.columns(0, n), 0.0);
        self.h_next.copy_from(&self.h);
        self.h_next.gemm(1.0, &self.at, &self.s, 1.0);
        symmetrize(&mut self.h_next);
        // G + (A W^-1 G) A', A W^-1 A
        self.ag
            .columns_mut(n, n)
            .gemm(1.0, &self.av.columns(n, n), &self.at, 1.0);
        for j in 0..n {
            for i in (j + 1)..n {
                let mean = 0.5 * (self.ag[(i, n + j)] + self.ag[(j, n + i)]);
                self.ag[(i, n + j)] = mean;
                self.ag[(j, n + i)] = mean;
            }
        }
        self.ag.columns_mut(0, n).copy_from(&self.av.columns(0, n));
        (all_finite(&self.h_next) && all_finite(&self.ag)).then_some(())
    }

    /// `|H_{k+1} - H_k|` (Frobenius norm), the difference formed in the
    /// scratch `s` (free between steps) rather than a new matrix.
    fn change(&mut self) -> f64 {
        self.s.copy_from(&self.h_next);
        self.s -= &self.h;
        self.s.norm()
    }

    /// `|A_k|` (Frobenius norm).
    fn a_norm(&self) -> f64 {
        let n = self.h.nrows();
        self.ag.columns(0, n).norm()
    }

    fn a_is_zero(&self) -> bool {
        let n = self.h.nrows();
        self.ag.columns(0, n).iter().all(|&v| v == 0.0)
    }
}

/// Whether the symmetric `m` is positive semidefinite up to rounding: the
/// Cholesky factorization of `m + 10 n eps |m|_1 I` exists (a third of the
/// `n^3` of one doubling step, where the eigenvalues would cost about one).
fn semidefinite(m: &DMatrix<f64>) -> bool {
    let n = m.nrows();
    let shift = 10.0 * n as f64 * f64::EPSILON * norm1(m);
    shift == 0.0 || (m + DMatrix::identity(n, n) * shift).cholesky().is_some()
}

fn breakdown(iteration: usize) -> Error {
    Error::NoStabilizingSolution {
        reason: format!(
            "doubling iteration broke down at step {iteration} (I + G H singular or overflow)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_doubling_converges_to_the_golden_ratio() {
        // x = x / (1 + x) + 1  (a = g = h = 1): x^2 - x - 1 = 0
        let one = DMatrix::from_element(1, 1, 1.0);
        let d = doubling(&one, &one, &one, 1e-15, 100).expect("converges");
        assert!((d.x[(0, 0)] - (1.0 + 5f64.sqrt()) / 2.0).abs() < 1e-15);
        assert!(d.iterations < 10);
    }

    #[test]
    fn iteration_limit_is_reported() {
        let one = DMatrix::from_element(1, 1, 1.0);
        let err = doubling(&one, &one, &one, 1e-300, 3).err();
        assert!(matches!(
            err,
            Some(Error::NoConvergence { iterations: 3, .. })
        ));
    }
}
