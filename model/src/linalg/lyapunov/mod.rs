//! Lyapunov equations by the Bartels-Stewart method.
//!
//! ```text
//! continuous:  A X + X A' + Q = 0
//! discrete:    A X A' - X + Q = 0
//! ```
//!
//! `A` is balanced, `A = S A~ S^-1` with `S` diagonal of powers of two (the
//! equation then holds for `A~`, `S^-1 X S^-1` and `S^-1 Q S^-1`), which
//! keeps the 2x2 blocks of a lightly damped, badly scaled oscillator nearly
//! normal. `A~ = U T U'` is reduced once to real Schur form (`T` upper
//! quasi-triangular); with `Y = U' X U` and `F = U' Q U` the equations become
//! `T Y + Y T' = -F` and `T Y T' - Y = -F`, solved one block column of `Y` at
//! a time from the last, and within a column one block row at a time from
//! the last: each step is a Sylvester equation of order at most 2x2 (four
//! unknowns), solved by Gaussian elimination with complete pivoting. The
//! updates keep the cost at `O(n^3)`: for the discrete equation the products
//! `T Y_l` of finished columns are kept. When the residual is above the
//! `4 n eps ||A|| ||X||` a backward-stable solve leaves, iterative
//! refinement on the original equation (the residual solved with the same
//! Schur form) follows: for the continuous equation up to three steps with
//! the residual formed in double-double, so that a graded problem (poles
//! from `1e-3` to `3e4`) is corrected to the rounding of `X`; for the
//! discrete one a single step. The result is symmetrized.
//!
//! The child `factor` solves a stable equation with `Q = B B'` for the
//! triangular factor of `X` instead (Hammarling's method), with the same
//! reduction.
//!
//! R. H. Bartels and G. W. Stewart, "Solution of the matrix equation
//! AX + XB = C", Comm. ACM 15, 1972; the discrete column ordering follows
//! A. Y. Barraud, "A numerical algorithm to solve A'XA - X = Q", IEEE TAC 22,
//! 1977.

mod factor;

pub use factor::{dlyap_factor, lyap_factor};

use nalgebra::{Complex, DMatrix};

use super::{balance_matrix, power_of_two_near, real_schur, symmetrize};
use crate::check::all_finite;
use crate::{Error, Result, check};

/// Which Lyapunov equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `A X + X A' + Q = 0`.
    Continuous,
    /// `A X A' - X + Q = 0`.
    Discrete,
}

/// Fails with [`Error::Unstable`] unless `pole` is strictly stable for
/// `kind` to a relative margin of `1000 eps`: modulus below `1 - 1000 eps`
/// (discrete), real part below `-1000 eps |pole|` (continuous).
///
/// The continuous margin is relative to the pole's own modulus, not to the
/// size of `A`: a stiff system keeps its slow poles (`-1e-3` beside
/// `-1e10`), while a pole at `0` or on the imaginary axis is refused
/// however small its neighbours are.
pub(crate) fn require_stable_pole(kind: Kind, pole: Complex<f64>) -> Result<()> {
    let margin = 1e3 * f64::EPSILON;
    match kind {
        Kind::Discrete if pole.norm().is_nan() || pole.norm() >= 1.0 - margin => {
            Err(Error::Unstable {
                pole,
                region: "inside the unit circle",
            })
        }
        Kind::Continuous if pole.re.is_nan() || pole.re >= -margin * pole.norm() => {
            Err(Error::Unstable {
                pole,
                region: "in the open left half-plane",
            })
        }
        _ => Ok(()),
    }
}

/// Fails with [`Error::Unstable`] naming the pole `0` (`1`, discrete) when
/// `A` (`I - A`) is singular to working precision, as the frequency
/// response judges it at `s = 0` (`z = 1`).
///
/// The relative margin of [`require_stable_pole`] trusts each computed
/// pole; a pole at rest of a stiff `A` is computed off it by the rounding
/// of the Schur form (`1.6e-8` beside poles of modulus `3e4`), on either
/// side. The pivots of `A` itself, each against its own row, see it.
pub(crate) fn require_regular_at_rest(a: &DMatrix<f64>, kind: Kind) -> Result<()> {
    let (discrete, pole) = match kind {
        Kind::Continuous => (false, Complex::new(0.0, 0.0)),
        Kind::Discrete => (true, Complex::new(1.0, 0.0)),
    };
    if crate::linalg::complex_lu::singular_at_rest(a, discrete) {
        return Err(Error::Unstable {
            pole,
            region: match kind {
                Kind::Continuous => "in the open left half-plane",
                Kind::Discrete => "inside the unit circle",
            },
        });
    }
    Ok(())
}

/// The real Schur form of `A`, kept to solve several equations with the same `A`.
pub(crate) struct Lyapunov {
    kind: Kind,
    a: DMatrix<f64>,
    /// Diagonal of the balancing similarity `S`.
    s: nalgebra::DVector<f64>,
    u: DMatrix<f64>,
    t: DMatrix<f64>,
    /// `(start, size)` of each diagonal block of `T`.
    blocks: Vec<(usize, usize)>,
}

impl Lyapunov {
    /// Reduces a finite square `A`, balanced.
    pub(crate) fn new(kind: Kind, a: &DMatrix<f64>) -> Result<Self> {
        Self::reduce(kind, a, true)
    }

    /// Reduces a finite square `A`, balanced or not (`S = I`).
    fn reduce(kind: Kind, a: &DMatrix<f64>, balancing: bool) -> Result<Self> {
        let n = a.nrows();
        let mut balanced = a.clone();
        let s = if balancing {
            balance_matrix(&mut balanced)
        } else {
            nalgebra::DVector::from_element(n, 1.0)
        };
        let (u, t) = if n == 0 {
            (DMatrix::zeros(0, 0), DMatrix::zeros(0, 0))
        } else {
            real_schur(balanced)?
        };
        let mut blocks = Vec::new();
        let mut i = 0;
        while i < n {
            let size = if i + 1 < n && t[(i + 1, i)] != 0.0 {
                2
            } else {
                1
            };
            blocks.push((i, size));
            i += size;
        }
        Ok(Self {
            kind,
            a: a.clone(),
            s,
            u,
            t,
            blocks,
        })
    }

    /// The symmetric solution `X` for a symmetric `Q`, refined once.
    pub(crate) fn solve(&self, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let mut x = self.solve_once(q)?;
        let mut residual = self.refinement_residual(&x, q);
        if !self.above_rounding(&residual, &x, q) {
            return Ok(x);
        }
        // continuous (exact residual): up to three corrections, each kept
        // unless the residual grows past twice the last (near the rounding of
        // X its size no longer tracks the error, which still falls: 4e-10 on
        // the 1.8 N/m mount after one correction, 1e-16 after two); discrete:
        // one, kept if it lowers the residual
        let (steps, growth) = match self.kind {
            Kind::Continuous => (3, 2.0),
            Kind::Discrete => (1, 1.0),
        };
        for _ in 0..steps {
            let Ok(correction) = self.solve_once(&residual) else {
                break;
            };
            let refined = &x + &correction;
            let next = self.refinement_residual(&refined, q);
            let kept = all_finite(&next)
                && match self.kind {
                    Kind::Continuous => next.amax() <= growth * residual.amax(),
                    Kind::Discrete => next.amax() < residual.amax(),
                };
            if !kept {
                break;
            }
            let converged = correction.amax() <= f64::EPSILON * refined.amax();
            (x, residual) = (refined, next);
            if converged {
                break;
            }
        }
        Ok(x)
    }

    /// The residual the refinement corrects: [`residual_exact`](Self::residual_exact)
    /// for the continuous equation, [`residual`](Self::residual) for the
    /// discrete one.
    ///
    /// In a graded problem the terms `|A| |X|` are far above the residual of
    /// a backward-stable `X` (the stiff mount of `tests/stiff_norms.rs`: `A`
    /// to 1e9, `X` to 8e-3, a residual of 9e-6), and the residual formed in
    /// `f64` is their rounding, which no correction reduces; formed exactly,
    /// two corrections bring the H2 norm from `6e-11` (`2e-6` on a 0.18 N/m
    /// mount) to the rounding of `X`.
    fn refinement_residual(&self, x: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
        match self.kind {
            Kind::Continuous => self.residual_exact(x, q),
            Kind::Discrete => self.residual(x, q),
        }
    }

    /// Whether the residual of `X` is above the `4 n eps max(||Q||, ||A|| ||X||)`
    /// (largest entries) that a backward-stable solve leaves.
    fn above_rounding(&self, residual: &DMatrix<f64>, x: &DMatrix<f64>, q: &DMatrix<f64>) -> bool {
        let scale = q.amax().max(x.amax() * self.a.amax());
        residual.amax() > 4.0 * self.a.nrows() as f64 * f64::EPSILON * scale
    }

    /// `A X + X A' + Q` (continuous, `X` symmetric) with the products
    /// `A X` carried in double-double (TwoProduct by a fused multiply-add,
    /// TwoSum, the low parts summed in `f64`), rounded once at the end: the
    /// residual of `X` itself to about `eps` of it, not the rounding of the
    /// terms `|A| |X|`.
    fn residual_exact(&self, x: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
        let n = x.nrows();
        let a = &self.a;
        // AX in double-double
        let mut hi = DMatrix::zeros(n, n);
        let mut lo = DMatrix::zeros(n, n);
        for j in 0..n {
            for i in 0..n {
                let (mut s, mut e) = (0.0_f64, 0.0_f64);
                for k in 0..n {
                    let p = a[(i, k)] * x[(k, j)];
                    let pe = a[(i, k)].mul_add(x[(k, j)], -p);
                    let (t, te) = two_sum(s, p);
                    s = t;
                    e += te + pe;
                }
                hi[(i, j)] = s;
                lo[(i, j)] = e;
            }
        }
        DMatrix::from_fn(n, n, |i, j| {
            let (s, e1) = two_sum(hi[(i, j)], hi[(j, i)]);
            let (s, e2) = two_sum(s, q[(i, j)]);
            s + (e1 + e2 + lo[(i, j)] + lo[(j, i)])
        })
    }

    /// `A X + X A' + Q` or `A X A' - X + Q`, symmetrized.
    pub(crate) fn residual(&self, x: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
        let ax = &self.a * x;
        let mut r = match self.kind {
            Kind::Continuous => &ax + ax.transpose() + q,
            Kind::Discrete => &ax * self.a.transpose() - x + q,
        };
        symmetrize(&mut r);
        r
    }

    fn solve_once(&self, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let s = &self.s;
        let q = DMatrix::from_fn(q.nrows(), q.ncols(), |i, j| q[(i, j)] / (s[i] * s[j]));
        let f = self.u.transpose() * q * &self.u;
        let y = match self.kind {
            Kind::Continuous => self.continuous(&f)?,
            Kind::Discrete => self.discrete(&f)?,
        };
        let xb = &self.u * y * self.u.transpose();
        let mut x = DMatrix::from_fn(xb.nrows(), xb.ncols(), |i, j| xb[(i, j)] * s[i] * s[j]);
        symmetrize(&mut x);
        if !all_finite(&x) {
            // finite A and Q whose solution is beyond f64 (A = [[0, 1e300], [0, 0]]
            // carries Q to 1e600 in the discrete equation)
            return Err(Error::Unsupported {
                reason: "the solution of the Lyapunov equation is beyond the range of f64"
                    .to_owned(),
            });
        }
        Ok(x)
    }

    /// `T Y + Y T' = -F`: for block column `j` (from the last),
    /// `T Y_j + Y_j T_jj' = -F_j - sum_{l>j} Y_l T_jl'`, then by block rows.
    fn continuous(&self, f: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let n = f.nrows();
        let t = &self.t;
        let mut y = DMatrix::zeros(n, n);
        for &(cj, bj) in self.blocks.iter().rev() {
            let mut rhs = -f.columns(cj, bj);
            let after = cj + bj;
            if after < n {
                rhs -=
                    y.columns(after, n - after) * t.view((cj, after), (bj, n - after)).transpose();
            }
            // row blocks from the last; each solved block is taken out of the
            // rows above it at once (`rhs_above -= T_above,i Y_ij`), down
            // contiguous columns of T
            for &(ri, bi) in self.blocks.iter().rev() {
                let r = load(&rhs, ri, bi, bj);
                // vec(T_ii Y + Y T_jj') = (I kron T_ii + T_jj kron I) vec(Y)
                let block = self
                    .block_solve((ri, bi), (cj, bj), r)
                    .ok_or(Error::Singular {
                        what: "Lyapunov operator (eigenvalues of A with lambda_i + lambda_j = 0)",
                    })?;
                store(&mut y, ri, cj, bi, bj, &block);
                eliminate_above(t, &mut rhs, ri, bi, bj, &block, -1.0);
            }
        }
        Ok(y)
    }

    /// `T Y T' - Y = -F`: for block column `j` (from the last), with
    /// `V_l = T Y_l` of the finished columns,
    /// `T Y_j T_jj' - Y_j = -F_j - sum_{l>j} V_l T_jl'`, then by block rows.
    fn discrete(&self, f: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let n = f.nrows();
        let t = &self.t;
        let mut y = DMatrix::zeros(n, n);
        let mut v = DMatrix::zeros(n, n);
        for &(cj, bj) in self.blocks.iter().rev() {
            let mut rhs = -f.columns(cj, bj);
            let after = cj + bj;
            if after < n {
                rhs -=
                    v.columns(after, n - after) * t.view((cj, after), (bj, n - after)).transpose();
            }
            // partial_i = sum_{k below i} T_ik Y_kj, accumulated as each block
            // is solved (down contiguous columns of T)
            let mut partial = DMatrix::zeros(n, bj);
            for &(ri, bi) in self.blocks.iter().rev() {
                let mut r = [0.0; 4];
                for b in 0..bj {
                    for a in 0..bi {
                        let through: f64 = (0..bj)
                            .map(|b2| partial[(ri + a, b2)] * t[(cj + b, cj + b2)])
                            .sum();
                        r[a + bi * b] = rhs[(ri + a, b)] - through;
                    }
                }
                // vec(T_ii Y T_jj' - Y) = (T_jj kron T_ii - I) vec(Y)
                let block = self
                    .block_solve((ri, bi), (cj, bj), r)
                    .ok_or(Error::Singular {
                        what: "Stein operator (eigenvalues of A with lambda_i lambda_j = 1)",
                    })?;
                store(&mut y, ri, cj, bi, bj, &block);
                eliminate_above(t, &mut partial, ri, bi, bj, &block, 1.0);
            }
            let column = t * y.columns(cj, bj);
            v.columns_mut(cj, bj).copy_from(&column);
        }
        Ok(y)
    }

    /// The block `Y_ij` (`bi x bj`, column-major) of `T_ii Y + Y T_jj' = R`
    /// (continuous) or `T_ii Y T_jj' - Y = R` (discrete) for the block `r` of
    /// the right-hand side; `None` when the operator is singular to the
    /// precision of the two blocks (see [`small_sylvester`]).
    fn block_solve(
        &self,
        (ri, bi): (usize, usize),
        (cj, bj): (usize, usize),
        r: [f64; 4],
    ) -> Option<[f64; 4]> {
        let t = &self.t;
        small_sylvester(
            self.kind,
            (bi, |a, a2| t[(ri + a, ri + a2)]),
            (bj, |b, b2| t[(cj + b, cj + b2)]),
            r,
        )
    }
}

/// `D = diag(1, delta)`, `delta` a power of two, with `D^-1 M D` of equal
/// off-diagonal moduli (`[a  b delta; c / delta  d]`), as `[1, delta]`; `[1, 1]`
/// for a 1x1 block or a zero off-diagonal.
fn normalizing(order: usize, m: &impl Fn(usize, usize) -> f64) -> [f64; 2] {
    if order < 2 {
        return [1.0, 1.0];
    }
    let (b, c) = (m(0, 1).abs(), m(1, 0).abs());
    if b > 0.0 && c > 0.0 && (c / b).is_finite() {
        [1.0, power_of_two_near((c / b).sqrt())]
    } else {
        [1.0, 1.0]
    }
}

/// The `bi x bj` solution `Y` (column-major) of `L Y + Y R' = r`
/// (continuous) or `L Y R' - Y = r` (discrete) for blocks `L` (`bi x bi`)
/// and `R` (`bj x bj`), `bi, bj <= 2`, given by their entries; `None` when
/// the operator is singular to the precision of its blocks (a pivot not
/// above [`pivot_floor`] of their largest entries).
///
/// It is solved for `Y~ = D_L^-1 Y D_R^-1` with both blocks in the
/// normal-like form `D^-1 M D` of [`normalizing`] (exact powers of two): a
/// 2x2 block of a graded problem, off-diagonal entries `2e3` and `5e-8`
/// about eigenvalues of modulus `1e-2`, would otherwise pivot first on
/// entries of its own size, leaving the pivots that carry its eigenvalues
/// at the rounding level of those entries.
pub(crate) fn small_sylvester(
    kind: Kind,
    (bi, l): (usize, impl Fn(usize, usize) -> f64),
    (bj, r): (usize, impl Fn(usize, usize) -> f64),
    rhs: [f64; 4],
) -> Option<[f64; 4]> {
    let (dl, dr) = (normalizing(bi, &l), normalizing(bj, &r));
    let left = |a: usize, a2: usize| l(a, a2) * dl[a2] / dl[a];
    let right = |b: usize, b2: usize| r(b, b2) * dr[b2] / dr[b];
    let size = |order: usize, entry: &dyn Fn(usize, usize) -> f64| {
        (0..order * order).fold(0.0_f64, |m, k| m.max(entry(k % order, k / order).abs()))
    };
    let tiny = pivot_floor(kind, size(bi, &left), size(bj, &right));
    let mut scaled = [0.0; 4];
    for b in 0..bj {
        for a in 0..bi {
            scaled[a + bi * b] = rhs[a + bi * b] / (dl[a] * dr[b]);
        }
    }
    let op = |p: usize, q: usize| operator(kind, bi, (p, q), left, right);
    let mut y = small_solve(bi * bj, op, scaled, tiny)?;
    for b in 0..bj {
        for a in 0..bi {
            y[a + bi * b] *= dl[a] * dr[b];
        }
    }
    Some(y)
}

/// `(s, e)` with `s + e = a + b` exactly, `s = fl(a + b)` (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Entry `(p, q)` of the matrix of `vec(L Y + Y R')` (continuous) or
/// `vec(L Y R' - Y)` (discrete) for a column-major `Y` of `rows` rows:
/// `I kron L + R kron I` or `R kron L - I`, with `L` and `R` given by their
/// entries `left(a, a2)` and `right(b, b2)`.
pub(crate) fn operator(
    kind: Kind,
    rows: usize,
    (p, q): (usize, usize),
    left: impl Fn(usize, usize) -> f64,
    right: impl Fn(usize, usize) -> f64,
) -> f64 {
    let (a, b, a2, b2) = (p % rows, p / rows, q % rows, q / rows);
    match kind {
        Kind::Continuous => {
            let mut v = 0.0;
            if b == b2 {
                v += left(a, a2);
            }
            if a == a2 {
                v += right(b, b2);
            }
            v
        }
        Kind::Discrete => right(b, b2) * left(a, a2) - if p == q { 1.0 } else { 0.0 },
    }
}

/// Smallest admissible pivot of the small system coupling two diagonal
/// blocks whose largest entries are `left` and `right` (the operator
/// `I kron L + R kron I`, or `R kron L - I`): `eps (|L| + |R|)`
/// (continuous), `eps max(1, |L| |R|)` (discrete).
///
/// The floor is the rounding level of that operator's own entries, so that
/// `lambda_i + lambda_j` (`lambda_i lambda_j - 1`) is judged against the
/// sizes of `lambda_i` and `lambda_j`, not against the fastest mode of `A`:
/// a slow pair beside a pole at `-1e10` is regular, two eigenvalues summing
/// to zero to their own working precision are singular. (LAPACK's `dtrsyl`
/// uses `eps max |T|` for all blocks, which refuses graded problems.)
pub(crate) fn pivot_floor(kind: Kind, left: f64, right: f64) -> f64 {
    let size = match kind {
        Kind::Continuous => left + right,
        Kind::Discrete => (left * right).max(1.0),
    };
    (f64::EPSILON * size).max(f64::MIN_POSITIVE)
}

/// `target[0..ri, :] += sign * T[0..ri, ri..ri+bi] * block` (block column-major
/// `bi x bj`), one contiguous column of `T` at a time.
fn eliminate_above(
    t: &DMatrix<f64>,
    target: &mut DMatrix<f64>,
    ri: usize,
    bi: usize,
    bj: usize,
    block: &[f64; 4],
    sign: f64,
) {
    let (n, rows) = (t.nrows(), target.nrows());
    let ts = t.as_slice();
    let out = target.as_mut_slice();
    for a in 0..bi {
        let column = &ts[(ri + a) * n..(ri + a) * n + ri];
        for b in 0..bj {
            let v = sign * block[a + bi * b];
            for (o, &tv) in out[b * rows..b * rows + ri].iter_mut().zip(column) {
                *o += v * tv;
            }
        }
    }
}

/// The rows `ri..ri + bi` of the `bj` columns of `m`, column-major.
fn load(m: &DMatrix<f64>, ri: usize, bi: usize, bj: usize) -> [f64; 4] {
    let mut r = [0.0; 4];
    for b in 0..bj {
        for a in 0..bi {
            r[a + bi * b] = m[(ri + a, b)];
        }
    }
    r
}

/// Writes the column-major `bi x bj` block at `(ri, cj)`.
fn store(y: &mut DMatrix<f64>, ri: usize, cj: usize, bi: usize, bj: usize, block: &[f64; 4]) {
    for b in 0..bj {
        for a in 0..bi {
            y[(ri + a, cj + b)] = block[a + bi * b];
        }
    }
}

/// Solves the `k x k` system (`k <= 4` unknowns, `op(p, q)` its entries) for
/// `rhs` by Gaussian elimination with complete pivoting; `None` when a pivot
/// is not above `tiny` (see [`pivot_floor`]).
fn small_solve(
    k: usize,
    op: impl Fn(usize, usize) -> f64,
    mut rhs: [f64; 4],
    tiny: f64,
) -> Option<[f64; 4]> {
    let mut m = [[0.0; 4]; 4];
    for (p, row) in m.iter_mut().enumerate().take(k) {
        for (q, entry) in row.iter_mut().enumerate().take(k) {
            *entry = op(p, q);
        }
    }
    let mut order = [0, 1, 2, 3];
    for p in 0..k {
        let (mut bi, mut bj, mut best) = (p, p, -1.0);
        for (i, row) in m.iter().enumerate().take(k).skip(p) {
            for (j, entry) in row.iter().enumerate().take(k).skip(p) {
                if entry.abs() > best {
                    (bi, bj, best) = (i, j, entry.abs());
                }
            }
        }
        if best.is_nan() || best <= tiny {
            return None;
        }
        m.swap(p, bi);
        rhs.swap(p, bi);
        for row in m.iter_mut() {
            row.swap(p, bj);
        }
        order.swap(p, bj);
        let pivot_row = m[p];
        for i in (p + 1)..k {
            let l = m[i][p] / pivot_row[p];
            for (entry, &above) in m[i][p..k].iter_mut().zip(&pivot_row[p..k]) {
                *entry -= l * above;
            }
            rhs[i] -= l * rhs[p];
        }
    }
    let mut z = [0.0; 4];
    for i in (0..k).rev() {
        let tail: f64 = ((i + 1)..k).map(|j| m[i][j] * z[j]).sum();
        z[i] = (rhs[i] - tail) / m[i][i];
    }
    let mut x = [0.0; 4];
    for (p, &col) in order.iter().enumerate().take(k) {
        x[col] = z[p];
    }
    Some(x)
}

/// Checks `A` (square, finite) and `Q` (same order, finite, symmetric).
fn checked(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<()> {
    let n = check::square("A", a)?;
    check::shape("Q", q, n, n)?;
    check::finite("A", a)?;
    check::finite("Q", q)?;
    check::symmetric("Q", q)
}

/// The solution `X` of the continuous Lyapunov equation `A X + X A' + Q = 0`
/// (SciPy's `solve_continuous_lyapunov(A, -Q)`, MATLAB's `lyap(A, Q)`).
///
/// `Q` must be symmetric; the solution is then symmetric (it is returned
/// exactly so). It exists and is unique when no two eigenvalues of `A` sum to
/// zero, for instance when `A` is stable; then a positive semidefinite `Q`
/// gives a positive semidefinite `X` (the controllability Gramian for
/// `Q = B B'`). Method: Bartels-Stewart on the real Schur form of `A`, with
/// one step of iterative refinement (see the `linalg::lyapunov` source for
/// the block recursion).
///
/// # Errors
///
/// [`Error::Shape`] unless `A` is square and `Q` of the same order,
/// [`Error::NonFinite`], [`Error::NotSymmetric`] for `Q`,
/// [`Error::Singular`] when two eigenvalues of `A` sum to zero to working
/// precision relative to their own size (`|lambda_i + lambda_j|` at the
/// rounding level of `|lambda_i| + |lambda_j|`, not of the largest entry of
/// `A`: a slow pair beside a fast pole is solved; no unique solution
/// otherwise), [`Error::NoConvergence`] if the Schur iteration fails,
/// [`Error::Unsupported`] when the solution lies beyond the range of `f64`.
///
/// # Examples
///
/// ```
/// use lumped_model::control::lyap;
/// use nalgebra::DMatrix;
///
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.4]);
/// let q = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
/// let x = lyap(&a, &q)?;
/// let residual = &a * &x + &x * a.transpose() + &q;
/// assert!(residual.amax() < 1e-14);
/// // the variances of x'' + 0.4 x' + 4 x = white noise: 1 / (2 c k), 1 / (2 c)
/// assert!((x[(0, 0)] - 1.0 / (2.0 * 0.4 * 4.0)).abs() < 1e-14);
/// assert!((x[(1, 1)] - 1.0 / (2.0 * 0.4)).abs() < 1e-14);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn lyap(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    checked(a, q)?;
    Lyapunov::new(Kind::Continuous, a)?.solve(q)
}

/// The solution `X` of the discrete Lyapunov (Stein) equation
/// `A X A' - X + Q = 0` (SciPy's `solve_discrete_lyapunov(A, Q)`, MATLAB's
/// `dlyap(A, Q)`).
///
/// `Q` must be symmetric; the solution is symmetric. It exists and is unique
/// when no product of two eigenvalues of `A` equals one, for instance when
/// every eigenvalue lies inside the unit circle. Method as [`lyap`], with the
/// discrete block recursion.
///
/// # Errors
///
/// As [`lyap`]; [`Error::Singular`] when two eigenvalues of `A` have product
/// one to working precision (relative to `max(1, |lambda_i lambda_j|)`).
///
/// # Examples
///
/// ```
/// use lumped_model::control::dlyap;
/// use nalgebra::DMatrix;
///
/// // x[k+1] = 0.9 x[k] + e[k] with unit variance e: var x = 1 / (1 - 0.81)
/// let x = dlyap(&DMatrix::from_element(1, 1, 0.9), &DMatrix::from_element(1, 1, 1.0))?;
/// assert!((x[(0, 0)] - 1.0 / 0.19).abs() < 1e-13);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn dlyap(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    checked(a, q)?;
    Lyapunov::new(Kind::Discrete, a)?.solve(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_solution_beyond_f64_is_an_error() {
        // A = [[0, 1e300], [0, 0]] is nilpotent (stable), X = Q + A Q A' with
        // X[0][0] = 1 + 1e600
        let a = DMatrix::from_row_slice(2, 2, &[1e-300, 1e300, 0.0, 0.0]);
        let q = DMatrix::identity(2, 2);
        assert!(matches!(dlyap(&a, &q), Err(Error::Unsupported { .. })));
        let tame = DMatrix::from_row_slice(2, 2, &[1e-300, 1e100, 0.0, 0.0]);
        let x = dlyap(&tame, &q).expect("1e200 is representable");
        assert!((x[(0, 0)] / 1e200 - 1.0).abs() < 1e-14 && (x[(1, 1)] - 1.0).abs() < 1e-14);
    }

    #[test]
    fn small_solve_permutes_back() {
        let op = [[0.0, 2.0], [3.0, 1.0]];
        let x = small_solve(2, |p, q| op[p][q], [4.0, 5.0, 0.0, 0.0], 1e-300).expect("regular");
        assert!((2.0 * x[1] - 4.0).abs() < 1e-15 && (3.0 * x[0] + x[1] - 5.0).abs() < 1e-15);
        assert!(small_solve(2, |_, _| 0.0, [0.0; 4], 1e-300).is_none());
    }

    #[test]
    fn residuals_are_small_with_complex_blocks() -> Result<()> {
        // two complex pairs, one real eigenvalue, a coupling between them
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(5, 5, &[
            -0.1, 3.0, 0.5, 0.0, 1.0,
            -3.0, -0.1, 0.0, 0.2, 0.0,
            0.0, 0.3, -2.0, 7.0, 0.4,
            0.1, 0.0, -7.0, -2.0, 0.0,
            0.0, 1.0, 0.0, 0.5, -5.0,
        ]);
        let b = DMatrix::from_row_slice(5, 2, &[1.0, 0.0, 0.5, 1.0, 0.0, 2.0, 1.0, 1.0, 0.3, 0.0]);
        let q = &b * b.transpose();
        let x = lyap(&a, &q)?;
        assert!((&a * &x + &x * a.transpose() + &q).amax() < 1e-14 * x.amax());
        let ad = &a * 0.15;
        let xd = dlyap(&ad, &q)?;
        assert!((&ad * &xd * ad.transpose() - &xd + &q).amax() < 1e-14 * xd.amax());
        Ok(())
    }

    #[test]
    fn singular_operators_are_reported() {
        let q = DMatrix::identity(2, 2);
        // eigenvalues 1 and -1 sum to zero
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        assert!(matches!(lyap(&a, &q), Err(Error::Singular { .. })));
        // eigenvalues 2 and 1/2 multiply to one
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 0.0, 0.5]);
        assert!(matches!(dlyap(&a, &q), Err(Error::Singular { .. })));
        let asym = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.0, 1.0]);
        assert!(matches!(
            lyap(&-DMatrix::<f64>::identity(2, 2), &asym),
            Err(Error::NotSymmetric { what: "Q", .. })
        ));
    }
}
