//! The zero-order hold in `const fn`: `exp([[A, B], [0, 0]] ts)` by scaling
//! and squaring with Padé approximants, worked on the blocks.
//!
//! The choices are those of the run-time `lumped_model::expm` (Al-Mohy &
//! Higham, SIAM J. Matrix Anal. Appl. 31 (2009), Algorithm 5.1): an exact
//! power-of-two balancing of the block when it lowers the 1-norm, the Padé
//! degree `m ∈ {3, 5, 7, 9, 13}` and the squarings `s` chosen from
//! `‖W^k‖₁^(1/k)` (compared as `‖W^k‖₁ <= θ^k`, so no root is taken), the
//! correction `ℓ(W, m)` against overscaling, and the fallback to the scaling
//! of Higham (2005) when the powers come near overflow. What the run-time
//! function adds and this one does not: the exact diagonals of a triangular
//! `A` (they need `exp` and `sinh`, not available in `const`).
//!
//! Every power of `W = [[A, B], [0, 0]]` is `[[A^k, A^(k-1) B], [0, 0]]`, and
//! every polynomial in `W` is `[[T, R], [0, c I]]`: [`Block`] holds `T`, `R`
//! and `c`, so the `(N + M)`-square block (whose size is not a const-generic
//! expression on stable Rust) is never formed.

use crate::pade::{B3, B5, B7, B9, B13, THETA3, THETA5, THETA7, THETA9, THETA13};

use nalgebra::SMatrix;

use crate::mat::{self, Cols, identity, mat, mul, norm1, solve, zeros};

/// A discrete-time system `x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]`
/// sampled every `ts` seconds: `N` states, `M` inputs, `P` outputs.
///
/// # Examples
///
/// ```
/// use lumped_fixed::{FixedDiscrete, zoh};
/// use nalgebra::SMatrix;
///
/// // x' = -x + u, y = x, held every 0.1 s
/// const D: FixedDiscrete<1, 1, 1> = zoh(
///     &SMatrix::<f64, 1, 1>::new(-1.0),
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(0.0),
///     0.1,
/// );
/// assert!((D.a[(0, 0)] - (-0.1f64).exp()).abs() < 1e-16);
/// assert!((D.b[(0, 0)] - (1.0 - (-0.1f64).exp())).abs() < 1e-16);
/// assert_eq!(D.ts, 0.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedDiscrete<const N: usize, const M: usize, const P: usize> {
    /// State matrix, `N x N`.
    pub a: SMatrix<f64, N, N>,
    /// Input matrix, `N x M`.
    pub b: SMatrix<f64, N, M>,
    /// Output matrix, `P x N`.
    pub c: SMatrix<f64, P, N>,
    /// Feedthrough matrix, `P x M`.
    pub d: SMatrix<f64, P, M>,
    /// Sampling time (s).
    pub ts: f64,
}

/// The zero-order-hold discretization of `x' = A x + B u, y = C x + D u`
/// at the sampling time `ts`: `Ad = e^(A ts)`, `Bd = ∫₀^ts e^(A s) ds B`
/// (both from one exponential of `[[A, B], [0, 0]] ts`), `Cd = C`, `Dd = D`.
///
/// Usable in `const` items. Its accuracy is that of the run-time
/// `StateSpace::discretize(ts, Discretization::Zoh)`, whose algorithm it
/// follows step by step (see the module documentation): the crate's tests
/// compare both, and a 50-digit reference, on a stiff plant with
/// eigenvalues over nine decades and on the crew seat at `ts = 0.0005`.
///
/// # Panics
///
/// When `ts` is not positive and finite, when `A ts` or `B ts` holds a
/// value that is not finite, or when the exponential overflows. In a
/// `const` item the panic is a compile error with that message.
///
/// # Examples
///
/// ```
/// use lumped_fixed::zoh;
/// use nalgebra::SMatrix;
///
/// // double integrator at 2 kHz: Ad = [[1, T], [0, 1]], Bd = [T²/2, T]
/// const T: f64 = 0.0005;
/// const D: lumped_fixed::FixedDiscrete<2, 1, 1> = zoh(
///     &SMatrix::<f64, 2, 2>::new(0.0, 1.0, 0.0, 0.0),
///     &SMatrix::<f64, 2, 1>::new(0.0, 1.0),
///     &SMatrix::<f64, 1, 2>::new(1.0, 0.0),
///     &SMatrix::<f64, 1, 1>::new(0.0),
///     T,
/// );
/// assert!((D.a[(0, 1)] - T).abs() < 1e-19);
/// assert!((D.b[(0, 0)] - T * T / 2.0).abs() < 1e-22);
/// ```
pub const fn zoh<const N: usize, const M: usize, const P: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    c: &SMatrix<f64, P, N>,
    d: &SMatrix<f64, P, M>,
    ts: f64,
) -> FixedDiscrete<N, M, P> {
    if !(ts.is_finite() && ts > 0.0) {
        panic!("zoh: the sampling time ts must be positive and finite");
    }
    let w = Block {
        t: mat::scale(ts, &a.data.0),
        r: mat::scale(ts, &b.data.0),
        c: 0.0,
    };
    if !(mat::all_finite(&w.t) && mat::all_finite(&w.r)) {
        panic!("zoh: A ts or B ts holds a value that is not finite");
    }
    let e = expm_block(w);
    if !(mat::all_finite(&e.t) && mat::all_finite(&e.r)) {
        panic!("zoh: the matrix exponential overflows f64");
    }
    FixedDiscrete {
        a: mat(e.t),
        b: mat(e.r),
        c: *c,
        d: *d,
        ts,
    }
}

/// `[[t, r], [0, c I]]` with `t` `N x N`, `r` `N x M`.
#[derive(Clone, Copy)]
struct Block<const N: usize, const M: usize> {
    t: Cols<N, N>,
    r: Cols<N, M>,
    c: f64,
}

impl<const N: usize, const M: usize> Block<N, M> {
    const fn identity() -> Self {
        Block {
            t: identity(),
            r: zeros(),
            c: 1.0,
        }
    }

    /// `self * other`.
    const fn mul(&self, o: &Self) -> Self {
        let t = mul(&self.t, &o.t);
        let r = mat::axpby(1.0, &mul(&self.t, &o.r), o.c, &self.r);
        Block {
            t,
            r,
            c: self.c * o.c,
        }
    }

    /// `alpha self + beta other`.
    const fn comb(alpha: f64, x: &Self, beta: f64, y: &Self) -> Self {
        Block {
            t: mat::axpby(alpha, &x.t, beta, &y.t),
            r: mat::axpby(alpha, &x.r, beta, &y.r),
            c: alpha * x.c + beta * y.c,
        }
    }

    const fn scale(&self, s: f64) -> Self {
        Block {
            t: mat::scale(s, &self.t),
            r: mat::scale(s, &self.r),
            c: s * self.c,
        }
    }

    /// The 1-norm of the whole `(N + M)`-square block.
    const fn norm1(&self) -> f64 {
        let mut best = norm1(&self.t);
        let mut j = 0;
        while j < M {
            let mut s = self.c.abs();
            let mut i = 0;
            while i < N {
                s += self.r[j][i].abs();
                i += 1;
            }
            if s > best || s.is_nan() {
                best = s;
            }
            j += 1;
        }
        best
    }

    /// `sum_k coef[k] X_k`, the `X_k` given as references.
    const fn sum<const K: usize>(coef: [f64; K], x: [&Self; K]) -> Self {
        let mut out = x[0].scale(coef[0]);
        let mut k = 1;
        while k < K {
            out = Block::comb(1.0, &out, coef[k], x[k]);
            k += 1;
        }
        out
    }
}

/// Unit roundoff of `f64`, `2^-53`.
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// `x^k` by repeated multiplication.
const fn powi(x: f64, k: u32) -> f64 {
    let mut p = 1.0;
    let mut i = 0;
    while i < k {
        p *= x;
        i += 1;
    }
    p
}

/// `2^-s`, exact for `s <= 1022`.
const fn pow2_neg(s: u32) -> f64 {
    let mut p = 1.0;
    let mut i = 0;
    while i < s {
        p *= 0.5;
        i += 1;
    }
    p
}

/// `e^W` of the block `W = [[A, B], [0, 0]]` (`c = 0`).
const fn expm_block<const N: usize, const M: usize>(w: Block<N, M>) -> Block<N, M> {
    let norm_w = w.norm1();
    if norm_w == 0.0 {
        return Block::identity();
    }
    let (balanced, scaling) = balance(w);
    let norm_balanced = balanced.norm1();
    if norm_balanced < norm_w {
        let x = exponential(&balanced, norm_balanced);
        unbalance(x, &scaling)
    } else {
        exponential(&w, norm_w)
    }
}

/// Power-of-two balancing of the block (Parlett & Reinsch 1969, as the
/// run-time `balance` does on `(A, B)`): the rows of `[0 0]` are zero, so
/// only the first `N` coordinates are scaled; returns the balanced block
/// and the scaling `s` (`T <- S^-1 T S`, `R <- S^-1 R`).
const fn balance<const N: usize, const M: usize>(w: Block<N, M>) -> (Block<N, M>, [f64; N]) {
    let mut w = w;
    let mut scaling = [1.0; N];
    let mut sq = 0.0;
    let mut j = 0;
    while j < N {
        let mut i = 0;
        while i < N {
            sq += w.t[j][i] * w.t[j][i];
            i += 1;
        }
        j += 1;
    }
    j = 0;
    while j < M {
        let mut i = 0;
        while i < N {
            sq += w.r[j][i] * w.r[j][i];
            i += 1;
        }
        j += 1;
    }
    if !sq.is_finite() {
        return (w, scaling);
    }
    let mut sweep = 0;
    while sweep < 100 {
        let mut converged = true;
        let mut i = 0;
        while i < N {
            let mut col = 0.0;
            let mut row = 0.0;
            let mut k = 0;
            while k < N {
                if k != i {
                    col += w.t[i][k] * w.t[i][k];
                    row += w.t[k][i] * w.t[k][i];
                }
                k += 1;
            }
            k = 0;
            while k < M {
                row += w.r[k][i] * w.r[k][i];
                k += 1;
            }
            if col != 0.0 && row != 0.0 {
                // the run-time loop on the norms, on their squares (radix 2: factor 4)
                let (mut c2, mut r2, mut f) = (col, row, 1.0);
                while c2 < r2 / 4.0 {
                    c2 *= 4.0;
                    r2 /= 4.0;
                    f *= 2.0;
                }
                while c2 >= r2 * 4.0 {
                    c2 /= 4.0;
                    r2 *= 4.0;
                    f /= 2.0;
                }
                if c2 + r2 < 0.95 * (col + row) {
                    converged = false;
                    scaling[i] *= f;
                    k = 0;
                    while k < N {
                        w.t[i][k] *= f;
                        w.t[k][i] /= f;
                        k += 1;
                    }
                    k = 0;
                    while k < M {
                        w.r[k][i] /= f;
                        k += 1;
                    }
                }
            }
            i += 1;
        }
        if converged {
            break;
        }
        sweep += 1;
    }
    (w, scaling)
}

/// `S X S^-1` on the blocks: `T <- S T S^-1`, `R <- S R`.
const fn unbalance<const N: usize, const M: usize>(x: Block<N, M>, s: &[f64; N]) -> Block<N, M> {
    let mut x = x;
    let mut j = 0;
    while j < N {
        let mut i = 0;
        while i < N {
            x.t[j][i] = x.t[j][i] * s[i] / s[j];
            i += 1;
        }
        j += 1;
    }
    j = 0;
    while j < M {
        let mut i = 0;
        while i < N {
            x.r[j][i] *= s[i];
            i += 1;
        }
        j += 1;
    }
    x
}

/// `e^W` for a block of positive, finite 1-norm, without balancing.
const fn exponential<const N: usize, const M: usize>(w: &Block<N, M>, norm_w: f64) -> Block<N, M> {
    let w2 = w.mul(w);
    let w4 = w2.mul(&w2);
    let w6 = w2.mul(&w4);
    let limit = powi(2.0, 500);
    if !(w2.norm1() <= limit && w4.norm1() <= limit && w6.norm1() <= limit) {
        return squared_from_scaled(w, norm_w);
    }
    let id = Block::identity();
    let (n4, n6) = (w4.norm1(), w6.norm1());
    if n4 <= powi(THETA3, 4) && n6 <= powi(THETA3, 6) && ell(w, norm_w, 3) == 0 {
        let u = w.mul(&Block::sum([B3[3], B3[1]], [&w2, &id]));
        let v = Block::sum([B3[2], B3[0]], [&w2, &id]);
        return pade_quotient(&u, &v);
    }
    if n4 <= powi(THETA5, 4) && n6 <= powi(THETA5, 6) && ell(w, norm_w, 5) == 0 {
        let u = w.mul(&Block::sum([B5[5], B5[3], B5[1]], [&w4, &w2, &id]));
        let v = Block::sum([B5[4], B5[2], B5[0]], [&w4, &w2, &id]);
        return pade_quotient(&u, &v);
    }
    let w8 = w4.mul(&w4);
    let n8 = w8.norm1();
    if n6 <= powi(THETA7, 6) && n8 <= powi(THETA7, 8) && ell(w, norm_w, 7) == 0 {
        let u = w.mul(&Block::sum(
            [B7[7], B7[5], B7[3], B7[1]],
            [&w6, &w4, &w2, &id],
        ));
        let v = Block::sum([B7[6], B7[4], B7[2], B7[0]], [&w6, &w4, &w2, &id]);
        return pade_quotient(&u, &v);
    }
    if n6 <= powi(THETA9, 6) && n8 <= powi(THETA9, 8) && ell(w, norm_w, 9) == 0 {
        let u = w.mul(&Block::sum(
            [B9[9], B9[7], B9[5], B9[3], B9[1]],
            [&w8, &w6, &w4, &w2, &id],
        ));
        let v = Block::sum(
            [B9[8], B9[6], B9[4], B9[2], B9[0]],
            [&w8, &w6, &w4, &w2, &id],
        );
        return pade_quotient(&u, &v);
    }
    // degree 13 on 2^-s W, then s squarings
    let n10 = w4.mul(&w6).norm1();
    let mut s: u32 = 0;
    loop {
        // eta5 = min(max(d6, d8), max(d8, d10)) <= THETA13 2^s
        let t = THETA13 / pow2_neg(s);
        let (t6, t8, t10) = (powi(t, 6), powi(t, 8), powi(t, 10));
        if n8 <= t8 && (n6 <= t6 || n10 <= t10) {
            break;
        }
        s += 1;
    }
    let scaled = w.scale(pow2_neg(s));
    s += ell(&scaled, scaled.norm1(), 13);
    let f = pow2_neg(s);
    let a1 = w.scale(f);
    let a2 = w2.scale(f * f);
    let a4 = w4.scale(powi(f, 4));
    let a6 = w6.scale(powi(f, 6));
    let b = &B13;
    let u_inner = Block::comb(
        1.0,
        &a6.mul(&Block::sum([b[13], b[11], b[9]], [&a6, &a4, &a2])),
        1.0,
        &Block::sum([b[7], b[5], b[3], b[1]], [&a6, &a4, &a2, &id]),
    );
    let u = a1.mul(&u_inner);
    let v = Block::comb(
        1.0,
        &a6.mul(&Block::sum([b[12], b[10], b[8]], [&a6, &a4, &a2])),
        1.0,
        &Block::sum([b[6], b[4], b[2], b[0]], [&a6, &a4, &a2, &id]),
    );
    let mut x = pade_quotient(&u, &v);
    let mut j = 0;
    while j < s {
        x = x.mul(&x);
        j += 1;
    }
    x
}

/// `(e^(2^-s W))^(2^s)` with `s` from `‖W‖₁` alone, `‖2^-s W‖₁ <= θ13`
/// (Higham 2005): for a block whose powers come near overflow.
const fn squared_from_scaled<const N: usize, const M: usize>(
    w: &Block<N, M>,
    norm_w: f64,
) -> Block<N, M> {
    let mut s: u32 = 0;
    while s < 1022 && norm_w * pow2_neg(s) > THETA13 {
        s += 1;
    }
    let scaled = w.scale(pow2_neg(s));
    let mut x = exponential(&scaled, scaled.norm1());
    let mut j = 0;
    while j < s {
        x = x.mul(&x);
        if !(mat::all_finite(&x.t) && mat::all_finite(&x.r)) {
            return x;
        }
        j += 1;
    }
    x
}

/// `(V - U)^-1 (V + U)` of block upper triangular `U`, `V`: with
/// `V - U = [[Dt, Dr], [0, d I]]` and `V + U = [[Nt, Nr], [0, n I]]`, the
/// quotient is `[[Dt^-1 Nt, Dt^-1 (Nr - Dr n / d)], [0, n / d I]]`.
const fn pade_quotient<const N: usize, const M: usize>(
    u: &Block<N, M>,
    v: &Block<N, M>,
) -> Block<N, M> {
    let num = Block::comb(1.0, v, 1.0, u);
    let den = Block::comb(1.0, v, -1.0, u);
    let c = num.c / den.c;
    let rhs_r = mat::axpby(1.0, &num.r, -c, &den.r);
    let (Some(t), Some(r)) = (solve(&den.t, &num.t), solve(&den.t, &rhs_r)) else {
        panic!("zoh: the Padé denominator is singular (A ts not finite?)");
    };
    Block { t, r, c }
}

/// `ℓ(W, m) = max(⌈log2(α / u) / 2m⌉, 0)`,
/// `α = |c_{2m+1}| ‖ |W|^{2m+1} ‖₁ / ‖W‖₁` (Al-Mohy & Higham 2009, (5.1)).
const fn ell<const N: usize, const M: usize>(w: &Block<N, M>, norm_w: f64, m: u32) -> u32 {
    if norm_w == 0.0 {
        return 0;
    }
    // 1' |W|^k, kept as its first N and last M entries
    let mut row_t = [1.0; N];
    let mut row_r = [1.0; M];
    let mut k = 0;
    while k < 2 * m + 1 {
        let mut next_t = [0.0; N];
        let mut next_r = [0.0; M];
        let mut j = 0;
        while j < N {
            let mut i = 0;
            while i < N {
                next_t[j] += row_t[i] * w.t[j][i].abs();
                i += 1;
            }
            j += 1;
        }
        j = 0;
        while j < M {
            let mut i = 0;
            while i < N {
                next_r[j] += row_t[i] * w.r[j][i].abs();
                i += 1;
            }
            next_r[j] += row_r[j] * w.c.abs();
            j += 1;
        }
        row_t = next_t;
        row_r = next_r;
        k += 1;
    }
    let mut power_norm = 0.0;
    let mut i = 0;
    while i < N {
        if row_t[i] > power_norm {
            power_norm = row_t[i];
        }
        i += 1;
    }
    i = 0;
    while i < M {
        if row_r[i] > power_norm {
            power_norm = row_r[i];
        }
        i += 1;
    }
    let alpha = pade_error_coefficient(m) * power_norm / norm_w;
    if !(alpha > 0.0 && alpha.is_finite()) {
        return 0;
    }
    // smallest l >= 0 with alpha / u <= 2^(2 m l)
    let mut x = alpha / UNIT_ROUNDOFF;
    let step = pow2_neg(2 * m);
    let mut l = 0;
    while x > 1.0 {
        x *= step;
        l += 1;
    }
    l
}

/// `c_{2m+1} = (m!)² / ((2m)! (2m+1)!)`.
const fn pade_error_coefficient(m: u32) -> f64 {
    const fn factorial(k: u32) -> f64 {
        let mut p = 1.0;
        let mut i = 1;
        while i <= k {
            p *= i as f64;
            i += 1;
        }
        p
    }
    factorial(m) * factorial(m) / (factorial(2 * m) * factorial(2 * m + 1))
}
