//! LU factorization with partial pivoting of a banded complex matrix in a
//! preallocated buffer, for loops that factor one dynamic stiffness per
//! frequency: `O(n b^2)` operations a factorization and `O(n b)` a solve
//! for `b` diagonals, where the dense [`ComplexLu`](super::complex_lu::ComplexLu)
//! takes `O(n^3)` and `O(n^2)` (Golub & Van Loan, *Matrix Computations*,
//! 4th ed., Algorithm 4.3.5; the storage and the row interchanges of
//! LAPACK's `zgbtrf`). A chain of masses has `b = 3`.
//!
//! The pivots and the singularity test are those of `ComplexLu`: the
//! largest modulus in the column, and a pivot not above `RESIDUAL n eps`
//! of the size of its row's terms means singular to working precision.
//! With `p` lower and `q` upper diagonals the rows of `U` have `p + q`
//! entries right of the diagonal (the interchanges bring up rows that
//! reach `p` further); nothing else fills.

use nalgebra::{Complex, DMatrix};

use super::complex_lu::RESIDUAL;

/// The lower and upper bandwidths of the common exact zero pattern of
/// `matrices` (square, all `n x n`): the largest `i - j` and `j - i` of a
/// nonzero entry `(i, j)` of any of them.
pub(crate) fn bandwidths(matrices: &[&DMatrix<f64>]) -> (usize, usize) {
    let (mut lower, mut upper) = (0, 0);
    for m in matrices {
        for j in 0..m.ncols() {
            for (i, v) in m.column(j).iter().enumerate() {
                if *v != 0.0 {
                    if i > j {
                        lower = lower.max(i - j);
                    } else {
                        upper = upper.max(j - i);
                    }
                }
            }
        }
    }
    (lower, upper)
}

/// Floating-point operations of one set-up and factorization, and of one
/// solve, of an `n x n` matrix with `lower` and `upper` diagonals, counted
/// as the loops below run them (a complex multiply-add is 8, a division
/// 12): the estimate callers weigh against a dense or Hessenberg evaluation.
pub(crate) fn flops(n: usize, lower: usize, upper: usize) -> (f64, f64) {
    let (lower, upper) = (
        lower.min(n.saturating_sub(1)),
        upper.min(n.saturating_sub(1)),
    );
    let (mut factor, mut solve) = (n * (2 * lower + upper + 1) * 6, 0);
    for k in 0..n {
        let rest = n - 1 - k;
        let (rows, columns) = (lower.min(rest), (lower + upper).min(rest));
        // the pivot search, the reciprocal, then the row updates
        factor += (rows + 1) * 6 + 12 + rows * (8 + columns * 8);
        solve += (rows + columns) * 8 + 12;
    }
    (factor as f64, solve as f64)
}

/// A workspace for `P Z = L U` of an `n x n` complex matrix with `lower`
/// diagonals below the main one and `upper` above it.
#[derive(Debug, Clone)]
pub(crate) struct BandedLu {
    n: usize,
    lower: usize,
    upper: usize,
    /// Entries of a row: columns `i - lower ..= i + lower + upper` of row `i`.
    width: usize,
    /// Row `i`, column `j` at `i * width + j + lower - i`: `Z` before
    /// [`factor`](Self::factor), then the multipliers of `L` (left of the
    /// diagonal, in the row they eliminated) and `U` (on and right of it).
    a: Vec<Complex<f64>>,
    /// Row interchanged with row `k` at step `k`.
    pivots: Vec<usize>,
    /// Reciprocals of the diagonal of `U`.
    inverse: Vec<Complex<f64>>,
    /// Size of the terms each row of `Z` was summed from, then of the
    /// eliminated rows (as in `ComplexLu`).
    scales: Vec<f64>,
}

impl BandedLu {
    /// A zero workspace.
    pub(crate) fn new(n: usize, lower: usize, upper: usize) -> Self {
        let (lower, upper) = (
            lower.min(n.saturating_sub(1)),
            upper.min(n.saturating_sub(1)),
        );
        let width = 2 * lower + upper + 1;
        Self {
            n,
            lower,
            upper,
            width,
            a: vec![Complex::new(0.0, 0.0); n * width],
            pivots: vec![0; n],
            inverse: vec![Complex::new(0.0, 0.0); n],
            scales: vec![0.0; n],
        }
    }

    /// The order `n`.
    pub(crate) fn order(&self) -> usize {
        self.n
    }

    /// The lower and upper bandwidths (at most `n - 1` each).
    pub(crate) fn bandwidths(&self) -> (usize, usize) {
        (self.lower, self.upper)
    }

    /// Index of entry `(i, j)` in [`a`](Self::a).
    fn at(&self, i: usize, j: usize) -> usize {
        i * self.width + j + self.lower - i
    }

    /// The entries of `matrix` (`n x n`, zero outside the band) in the
    /// layout of the factors, for [`set_dynamic_stiffness`](Self::set_dynamic_stiffness).
    pub(crate) fn gather(&self, matrix: &DMatrix<f64>) -> Vec<f64> {
        let mut band = vec![0.0; self.a.len()];
        for i in 0..self.n {
            for j in self.band(i) {
                band[self.at(i, j)] = matrix[(i, j)];
            }
        }
        band
    }

    /// The columns of row `i` inside the band of `Z`.
    fn band(&self, i: usize) -> std::ops::RangeInclusive<usize> {
        i.saturating_sub(self.lower)..=(i + self.upper).min(self.n - 1)
    }

    /// Sets the matrix to `Z = K - w^2 M + j w C` from `K`, `M` and `C`
    /// [gathered](Self::gather), and each row's scale `max_j |K_ij| + w^2
    /// |M_ij| + w |C_ij|`: the size of the terms it is summed from, not of
    /// its entries (as `ComplexLu::set_dynamic_stiffness`: at an undamped
    /// resonance the entries cancel to their rounding residual, which must
    /// not count as regular).
    pub(crate) fn set_dynamic_stiffness(&mut self, w: f64, k: &[f64], m: &[f64], c: &[f64]) {
        let w2 = w * w;
        // the fill columns of the rows are zero in the gathered matrices
        for (((z, k), m), c) in self.a.iter_mut().zip(k).zip(m).zip(c) {
            *z = Complex::new(k - w2 * m, w * c);
        }
        let width = self.width;
        for (i, scale) in self.scales.iter_mut().enumerate() {
            let row = i * width..(i + 1) * width;
            *scale = k[row.clone()]
                .iter()
                .zip(&m[row.clone()])
                .zip(&c[row])
                .fold(0.0_f64, |big, ((k, m), c)| {
                    big.max(k.abs() + w2 * m.abs() + w * c.abs())
                });
        }
    }

    /// Factors the matrix in place; `false` when a pivot of `U` is not
    /// finite or not above `RESIDUAL n eps` times the size of its row's
    /// terms (singular to working precision), the test of `ComplexLu`.
    pub(crate) fn factor(&mut self) -> bool {
        let (n, lower, reach) = (self.n, self.lower, self.lower + self.upper);
        let tiny = RESIDUAL * n as f64 * f64::EPSILON;
        for k in 0..n {
            let last_row = (k + lower).min(n - 1);
            let last_column = (k + reach).min(n - 1);
            let p = self.pivot_row(k, last_row);
            self.pivots[k] = p;
            if p != k {
                for j in k..=last_column {
                    let (x, y) = (self.at(k, j), self.at(p, j));
                    self.a.swap(x, y);
                }
                self.scales.swap(k, p);
            }
            let pivot = self.a[self.at(k, k)];
            if !regular(pivot, tiny * self.scales[k]) {
                return false;
            }
            let inverse = divide(Complex::new(1.0, 0.0), pivot);
            self.inverse[k] = inverse;
            let (row_k, columns) = (self.at(k, k + 1), last_column - k);
            for i in k + 1..=last_row {
                let at = self.at(i, k);
                let l = self.a[at] * inverse;
                self.a[at] = l;
                if l.re == 0.0 && l.im == 0.0 {
                    continue;
                }
                // |l| <= 1 by the choice of pivot, and min(|re| + |im|, 1)
                // bounds it without a square root (see ComplexLu::factor)
                let size = (l.re.abs() + l.im.abs()).min(1.0);
                self.scales[i] = self.scales[i].max(size * self.scales[k]);
                let (upper, rows) = self.a.split_at_mut(i * self.width);
                let source = &upper[row_k..row_k + columns];
                let target = &mut rows[at - i * self.width + 1..][..columns];
                for (t, u) in target.iter_mut().zip(source) {
                    *t -= l * u;
                }
            }
        }
        true
    }

    /// The row of `k ..= last` with the largest modulus in column `k` (the
    /// first of equals): squared moduli, of the entries scaled by a power
    /// of two when squaring them could over- or underflow.
    fn pivot_row(&self, k: usize, last: usize) -> usize {
        let column = || {
            self.a[self.at(k, k)..]
                .iter()
                .step_by((self.width - 1).max(1)) // one entry when there is no lower diagonal
                .take(last - k + 1)
        };
        let big = column().fold(0.0_f64, |big, z| big.max(z.re.abs()).max(z.im.abs()));
        let factor = if (1e-150..1e150).contains(&big) {
            1.0
        } else {
            super::power_of_two_near(big).recip()
        };
        let mut best = (k, -1.0);
        for (i, z) in (k..).zip(column()) {
            let size = (z * factor).norm_sqr();
            if size > best.1 {
                best = (i, size);
            }
        }
        best.0
    }

    /// The multipliers of column `k` of `L`, rows `k + 1 ..= k + lower`
    /// (fewer at the end).
    fn multipliers(&self, k: usize) -> impl Iterator<Item = &Complex<f64>> {
        let rows = self.lower.min(self.n - 1 - k);
        self.a[self.at(k, k)..]
            .iter()
            .step_by((self.width - 1).max(1)) // one entry when there is no lower diagonal
            .skip(1)
            .take(rows)
    }

    /// Overwrites `b` with `Z^-1 b` from the factors.
    pub(crate) fn solve(&self, b: &mut [Complex<f64>]) {
        let (n, reach) = (self.n, self.lower + self.upper);
        for k in 0..n {
            b.swap(k, self.pivots[k]);
            let (head, tail) = b.split_at_mut(k + 1);
            let x = head[k];
            for (t, l) in tail.iter_mut().zip(self.multipliers(k)) {
                *t -= l * x;
            }
        }
        for i in (0..n).rev() {
            let last = (i + reach).min(n - 1);
            let row = &self.a[self.at(i, i) + 1..=self.at(i, last)];
            let s: Complex<f64> = row.iter().zip(&b[i + 1..=last]).map(|(u, x)| u * x).sum();
            b[i] = (b[i] - s) * self.inverse[i];
        }
    }

    /// Overwrites `c` with `Z^-T c` (the plain transpose) from the factors:
    /// `U^T t = c` forward, then the eliminations transposed, last first.
    pub(crate) fn solve_transpose(&self, c: &mut [Complex<f64>]) {
        let (n, reach) = (self.n, self.lower + self.upper);
        for i in 0..n {
            let x = c[i] * self.inverse[i];
            c[i] = x;
            let last = (i + reach).min(n - 1);
            let row = &self.a[self.at(i, i) + 1..=self.at(i, last)];
            for (t, u) in c[i + 1..=last].iter_mut().zip(row) {
                *t -= u * x;
            }
        }
        for k in (0..n).rev() {
            let s: Complex<f64> = self
                .multipliers(k)
                .zip(&c[k + 1..])
                .map(|(l, x)| l * x)
                .sum();
            c[k] -= s;
            c.swap(k, self.pivots[k]);
        }
    }
}

/// Whether `|pivot| > bound`, finite: the modulus is bounded by
/// `max(|re|, |im|)` below and `|re| + |im|` above, and formed only between.
fn regular(pivot: Complex<f64>, bound: f64) -> bool {
    if !(pivot.re.is_finite() && pivot.im.is_finite()) {
        return false;
    }
    let (re, im) = (pivot.re.abs(), pivot.im.abs());
    let low = re.max(im);
    if low > bound {
        return true;
    }
    re + im > bound && pivot.norm() > bound
}

/// `a / b` by Smith's algorithm, which does not square `b` (no overflow or
/// underflow for entries beyond `1e154`).
fn divide(a: Complex<f64>, b: Complex<f64>) -> Complex<f64> {
    if b.re.abs() >= b.im.abs() {
        let r = b.im / b.re;
        let d = b.re + b.im * r;
        Complex::new((a.re + a.im * r) / d, (a.im - a.re * r) / d)
    } else {
        let r = b.re / b.im;
        let d = b.re * r + b.im;
        Complex::new((a.re * r + a.im) / d, (a.im * r - a.re) / d)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, DVector};

    use super::*;
    use crate::linalg::complex_lu::ComplexLu;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    /// Deterministic banded `K`, `M`, `C` whose dynamic stiffness needs row
    /// interchanges at `w = 1.3` (small diagonal, large couplings).
    fn banded(n: usize, lower: usize, upper: usize) -> [DMatrix<f64>; 3] {
        let entry = |seed: f64, i: usize, j: usize| {
            let inside = j + lower >= i && j <= i + upper;
            let t = (i * 7 + j * 3) as f64 + seed;
            if inside {
                (t * 0.37).sin() * if i == j { 0.3 } else { 1.0 }
            } else {
                0.0
            }
        };
        [
            DMatrix::from_fn(n, n, |i, j| entry(0.0, i, j)),
            DMatrix::from_fn(n, n, |i, j| entry(1.0, i, j)),
            DMatrix::from_fn(n, n, |i, j| entry(2.0, i, j)),
        ]
    }

    fn dense_z(kmc: &[DMatrix<f64>; 3], w: f64) -> DMatrix<Complex<f64>> {
        let [k, m, cm] = kmc;
        DMatrix::from_fn(k.nrows(), k.ncols(), |i, j| {
            c(k[(i, j)] - w * w * m[(i, j)], w * cm[(i, j)])
        })
    }

    #[test]
    fn bandwidths_are_those_of_the_common_zero_pattern() {
        for (lower, upper) in [(0, 0), (1, 1), (2, 1), (0, 3), (3, 2)] {
            let kmc = banded(8, lower, upper);
            assert_eq!(bandwidths(&[&kmc[0], &kmc[1], &kmc[2]]), (lower, upper));
        }
        let mut k = DMatrix::zeros(5, 5);
        k[(4, 1)] = -1e-300;
        assert_eq!(bandwidths(&[&k, &DMatrix::identity(5, 5)]), (3, 0));
    }

    /// Solves and transposed solves agree with a dense LU (nalgebra) to
    /// rounding, for bandwidths 0 to 3 either side with row interchanges,
    /// and with `ComplexLu` (the same pivots; the reciprocals differ in
    /// their last bits).
    #[test]
    fn solves_like_a_dense_lu_with_interchanges() {
        let w = 1.3;
        for n in [1, 2, 3, 7, 16] {
            for (lower, upper) in [(0, 0), (1, 1), (2, 1), (1, 2), (0, 3), (3, 0), (3, 3)] {
                let kmc = banded(n, lower, upper);
                let z = dense_z(&kmc, w);
                let mut lu = BandedLu::new(n, lower, upper);
                let [k, m, cm] = &kmc;
                let (k, m, cm) = (lu.gather(k), lu.gather(m), lu.gather(cm));
                lu.set_dynamic_stiffness(w, &k, &m, &cm);
                assert!(lu.factor(), "n {n} ({lower}, {upper}): called singular");
                let b: Vec<Complex<f64>> = (0..n).map(|i| c(1.0 + i as f64, -0.5)).collect();
                let bv = DVector::from_vec(b.clone());
                let mut x = b.clone();
                lu.solve(&mut x);
                let x = DVector::from_vec(x);
                let r = &z * &x - &bv;
                assert!(
                    r.norm() <= 1e-13 * z.norm() * x.norm(),
                    "n {n}: {}",
                    r.norm()
                );
                let mut y = b.clone();
                lu.solve_transpose(&mut y);
                let y = DVector::from_vec(y);
                let r = z.transpose() * &y - &bv;
                assert!(
                    r.norm() <= 1e-13 * z.norm() * y.norm(),
                    "n {n}: {}",
                    r.norm()
                );
                if (lower, upper) == (1, 1) {
                    let mut dense = ComplexLu::new(n);
                    let [k, m, cm] = &kmc;
                    dense.set_dynamic_stiffness(w, |i, j| (k[(i, j)], m[(i, j)], cm[(i, j)]));
                    assert!(dense.factor());
                    let mut want = b.clone();
                    dense.solve(&mut want);
                    for (got, want) in x.iter().zip(&want) {
                        assert!(
                            (got - want).norm() <= 1e-13 * want.norm(),
                            "{got} vs {want}"
                        );
                    }
                }
            }
        }
    }

    /// The undamped chain `K - w^2 I` at the double nearest a natural
    /// frequency is refused as by `ComplexLu`; a hair away it is regular.
    #[test]
    fn a_singular_matrix_is_refused_as_by_the_dense_lu() {
        let n = 6;
        let k = DMatrix::from_fn(n, n, |i, j| match (i == j, i.abs_diff(j) == 1) {
            (true, _) if i + 1 == n => 1.0,
            (true, _) => 2.0,
            (false, true) => -1.0,
            _ => 0.0,
        });
        let (m, zero) = (DMatrix::identity(n, n), DMatrix::zeros(n, n));
        let natural = 2.0 * (std::f64::consts::PI / f64::from(4 * n as u32 + 2)).sin();
        let mut lu = BandedLu::new(n, 1, 1);
        let (kb, mb, cb) = (lu.gather(&k), lu.gather(&m), lu.gather(&zero));
        let mut dense = ComplexLu::new(n);
        for (w, regular) in [(natural, false), (natural * (1.0 + 1e-9), true)] {
            lu.set_dynamic_stiffness(w, &kb, &mb, &cb);
            dense.set_dynamic_stiffness(w, |i, j| (k[(i, j)], m[(i, j)], 0.0));
            assert_eq!((lu.factor(), dense.factor()), (regular, regular), "{w}");
        }
        let mut nan = BandedLu::new(1, 0, 0);
        nan.set_dynamic_stiffness(1.0, &[f64::NAN], &[0.0], &[0.0]);
        assert!(!nan.factor());
    }

    /// Rows of 1e-150 and 1e150 (a gram coupled to a tonne, exaggerated) and
    /// entries beyond the range where squared moduli are finite: regular,
    /// and solved exactly.
    #[test]
    fn regular_matrices_at_extreme_scales_are_solved() {
        for (small, big) in [(1e-150, 1e150), (1e-300, 1e-300), (1e300, 1e300)] {
            let mut lu = BandedLu::new(2, 1, 1);
            // Z = [[2 small, small], [big, 3 big]] + j [[small, 0], [0, -2 big]]
            let k = DMatrix::from_row_slice(2, 2, &[2.0 * small, small, big, 3.0 * big]);
            let cm = DMatrix::from_row_slice(2, 2, &[small, 0.0, 0.0, -2.0 * big]);
            let (k, cm, m) = (
                lu.gather(&k),
                lu.gather(&cm),
                lu.gather(&DMatrix::zeros(2, 2)),
            );
            lu.set_dynamic_stiffness(1.0, &k, &m, &cm);
            assert!(lu.factor(), "({small:e}, {big:e}): called singular");
            let mut x = [c(small, 0.0), c(big, 0.0)];
            lu.solve(&mut x);
            // [[2 + j, 1], [1, 3 - 2j]] x = [1, 1]
            let det = c(2.0, 1.0) * c(3.0, -2.0) - 1.0;
            let want = [(c(3.0, -2.0) - 1.0) / det, (c(2.0, 1.0) - 1.0) / det];
            for (got, want) in x.iter().zip(&want) {
                assert!(
                    (got - want).norm() <= 1e-14 * want.norm(),
                    "{got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_tridiagonal_solve_costs_a_few_operations_a_row() {
        let (factor, solve) = flops(100, 1, 1);
        assert!(
            factor < 100.0 * 80.0 && solve < 100.0 * 40.0,
            "{factor} {solve}"
        );
        // a full band costs the dense n^3 / 3 multiply-adds and more
        let (factor, _) = flops(20, 19, 19);
        assert!(factor > 8.0 * 20f64.powi(3) / 3.0);
    }
}
