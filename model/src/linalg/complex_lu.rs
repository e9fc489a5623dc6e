//! LU factorization with partial pivoting of a small dense complex matrix
//! in a preallocated row-major buffer, for loops that factor one matrix
//! per frequency (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//! Algorithm 3.4.1, with the row interchanges recorded as in LAPACK's
//! `zgetrf`). Nothing is allocated after [`ComplexLu::new`].

use nalgebra::{Complex, DMatrix};

/// Pivots up to this many `n eps` of their row's terms are rounding residue.
/// At a modal frequency of `modal::undamped_of` the last pivot of
/// `K - w^2 M` is the residual of the rounded frequency and of the
/// cancellation: up to 15 `n eps` in the tests (2 coordinates, masses of
/// 2 g to 20 t, stiffnesses from 3e-3 to 8e6 N/m), where the regular pivots
/// are above 5e13 `n eps`. A pivot just above the bound leaves `H` about
/// `1 / (RESIDUAL n)` relative accuracy; a damping ratio of 1e-10 puts the
/// pivot of its resonance near 2e5 `n eps`.
pub(crate) const RESIDUAL: f64 = 1e3;

/// A workspace for `P Z = L U` of an `n x n` complex matrix.
#[derive(Debug, Clone)]
pub(crate) struct ComplexLu {
    n: usize,
    /// `Z` before [`factor`](Self::factor), then `L` (unit diagonal, below)
    /// and `U` (on and above the diagonal), row-major.
    a: Vec<Complex<f64>>,
    /// Row interchanged with row `k` at step `k`.
    pivots: Vec<usize>,
    /// Reciprocals of the diagonal of `U`.
    inverse_diagonal: Vec<Complex<f64>>,
    /// Size of the terms each row of `Z` was summed from, then of the
    /// eliminated rows (see [`factor`](Self::factor)).
    scales: Vec<f64>,
}

impl ComplexLu {
    /// A zero `n x n` workspace.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            a: vec![Complex::new(0.0, 0.0); n * n],
            pivots: vec![0; n],
            inverse_diagonal: vec![Complex::new(0.0, 0.0); n],
            scales: vec![0.0; n],
        }
    }

    /// The matrix to factor, row-major (`a[i * n + j] = Z_ij`).
    #[cfg(test)]
    fn matrix_mut(&mut self) -> &mut [Complex<f64>] {
        &mut self.a
    }

    /// Sets the matrix to `Z = K - w^2 M + j w C` from
    /// `entry(i, j) = (K_ij, M_ij, C_ij)`, and each row's scale for
    /// [`factor`](Self::factor): the size of the terms it is summed from,
    /// `max_j |K_ij| + w^2 |M_ij| + w |C_ij|`, not of its entries (at an
    /// undamped resonance the entries cancel to their rounding residual,
    /// which must not count as regular).
    pub(crate) fn set_dynamic_stiffness(
        &mut self,
        w: f64,
        entry: impl Fn(usize, usize) -> (f64, f64, f64),
    ) {
        let (n, w2) = (self.n, w * w);
        for i in 0..n {
            let mut scale = 0.0_f64;
            for j in 0..n {
                let (k, m, c) = entry(i, j);
                self.a[i * n + j] = Complex::new(k - w2 * m, w * c);
                scale = scale.max(k.abs() + w2 * m.abs() + w * c.abs());
            }
            self.scales[i] = scale;
        }
    }

    /// Factors the matrix in place; `false` when a pivot of `U` is not
    /// finite or not above `RESIDUAL n eps` times the size of its row's
    /// terms (singular to working precision). Elimination adds `l` times
    /// the pivot row to a row, and its terms' size with it, so each row is
    /// judged on its own scale and a regular matrix whose rows differ by
    /// 1e300 is not called singular.
    pub(crate) fn factor(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.a;
        let tiny = RESIDUAL * n as f64 * f64::EPSILON;
        for k in 0..n {
            // the largest modulus in column k at or below the diagonal, so
            // that every multiplier has |l| <= 1 (see the scales below)
            let mut p = k;
            let mut best = -1.0;
            for i in k..n {
                let size = a[i * n + k].norm_sqr();
                if size > best {
                    best = size;
                    p = i;
                }
            }
            self.pivots[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
                self.scales.swap(k, p);
            }
            let pivot = a[k * n + k];
            let size = pivot.norm();
            if !(size.is_finite() && size > tiny * self.scales[k]) {
                return false;
            }
            // Complex::inv forms |p|^2, which under- or overflows beyond
            // |p| = 1e+-154: there, invert p / |p| and scale back
            let inverse = if (1e-150..1e150).contains(&size) {
                pivot.inv()
            } else {
                let r = size.recip();
                (pivot * r).inv() * r
            };
            self.inverse_diagonal[k] = inverse;
            for i in k + 1..n {
                let l = a[i * n + k] * inverse;
                a[i * n + k] = l;
                if l.re == 0.0 && l.im == 0.0 {
                    continue; // the sparse rows of a lumped model
                }
                // |l| <= 1 by the choice of pivot, and min(|re| + |im|, 1)
                // bounds it without hypot; |re| + |im| alone could exceed 1
                // and compound along a chain (4e15 after 190 rows of 5e2)
                let size = (l.re.abs() + l.im.abs()).min(1.0);
                self.scales[i] = self.scales[i].max(size * self.scales[k]);
                let (upper, lower) = a.split_at_mut(i * n);
                let row_k = &upper[k * n + k + 1..k * n + n];
                for (target, u) in lower[k + 1..n].iter_mut().zip(row_k) {
                    *target -= l * u;
                }
            }
        }
        true
    }

    /// Overwrites `b` with `Z^-1 b` from the factors.
    pub(crate) fn solve(&self, b: &mut [Complex<f64>]) {
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            b.swap(k, self.pivots[k]);
        }
        for i in 1..n {
            let row = &a[i * n..i * n + i];
            let s: Complex<f64> = row.iter().zip(&b[..i]).map(|(l, x)| l * x).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &a[i * n + i + 1..i * n + n];
            let s: Complex<f64> = row.iter().zip(&b[i + 1..]).map(|(u, x)| u * x).sum();
            b[i] = (b[i] - s) * self.inverse_diagonal[i];
        }
    }
}

/// Whether `A` (continuous) or `I - A` (discrete), square and finite, is
/// singular to working precision: a pivot of its LU factors (partial
/// pivoting, on the matrix as given: no orthogonal reduction to round an
/// exact cancellation away) not above `1000 n eps` of its own row's terms,
/// the test of the second-order frequency response. A pole at `s = 0`
/// (`z = 1`) that the rounding of the eigenvalues may have moved off it.
///
/// A pole at `0` of a stiff `A` (a floating body on a 1e9 N/m part) comes
/// out of the QR iteration at `-6.5e-9` or `+1.6e-8` beside poles of
/// modulus `3e4`, either side of the axis by the sign of the rounding; the
/// stability tests ask this one as well.
pub(crate) fn singular_at_rest(a: &DMatrix<f64>, discrete: bool) -> bool {
    let n = a.nrows();
    let mut lu = ComplexLu::new(n);
    let shift = if discrete { 1.0 } else { 0.0 };
    lu.set_dynamic_stiffness(0.0, |i, j| {
        let v = if i == j { a[(i, j)] - shift } else { a[(i, j)] };
        (v, 0.0, 0.0)
    });
    !lu.factor()
}

#[cfg(test)]
mod tests {
    use nalgebra::DMatrix;

    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    /// Factors a matrix given directly, whose terms are its entries.
    fn factor(lu: &mut ComplexLu) -> bool {
        let n = lu.n;
        for i in 0..n {
            lu.scales[i] = lu.a[i * n..(i + 1) * n]
                .iter()
                .fold(0.0_f64, |acc, v| acc.max(v.norm()));
        }
        lu.factor()
    }

    /// A deterministic complex matrix that needs row interchanges.
    fn sample(n: usize) -> DMatrix<Complex<f64>> {
        DMatrix::from_fn(n, n, |i, j| {
            let t = (i * 7 + j * 3) as f64;
            c(
                (t * 0.37).sin() * if i == j { 0.01 } else { 1.0 },
                (t * 0.11).cos(),
            )
        })
    }

    #[test]
    fn solves_like_nalgebra_with_interchanges() {
        for n in [1, 2, 5, 9, 18] {
            let z = sample(n);
            let b: Vec<Complex<f64>> = (0..n).map(|i| c(1.0 + i as f64, -0.5)).collect();
            let mut lu = ComplexLu::new(n);
            for i in 0..n {
                for j in 0..n {
                    lu.matrix_mut()[i * n + j] = z[(i, j)];
                }
            }
            assert!(factor(&mut lu));
            let mut x = b.clone();
            lu.solve(&mut x);
            // the residual Z x - b, relative to |Z| |x|
            let xv = nalgebra::DVector::from_vec(x);
            let r = &z * &xv - nalgebra::DVector::from_vec(b);
            assert!(
                r.norm() <= 1e-13 * z.norm() * xv.norm(),
                "n = {n}: {}",
                r.norm()
            );
        }
    }

    #[test]
    fn a_singular_matrix_is_refused() {
        let mut lu = ComplexLu::new(2);
        lu.matrix_mut()
            .copy_from_slice(&[c(1.0, 1.0), c(2.0, 2.0), c(2.0, 2.0), c(4.0, 4.0)]);
        assert!(!factor(&mut lu));
        let mut nan = ComplexLu::new(1);
        nan.matrix_mut()[0] = c(f64::NAN, 0.0);
        assert!(!factor(&mut nan));
    }

    /// `Z = s [[2 + j, 1], [1, 3 - 2j]]` solved for `b = s [1, j]`: the
    /// solution does not depend on `s`.
    #[test]
    fn a_regular_matrix_at_any_scale_is_solved() {
        for s in [
            1e-300, 1e-200, 1e-160, 1e-150, 1.0, 1e150, 1e160, 1e200, 1e300,
        ] {
            let mut lu = ComplexLu::new(2);
            lu.matrix_mut().copy_from_slice(&[
                c(2.0 * s, s),
                c(s, 0.0),
                c(s, 0.0),
                c(3.0 * s, -2.0 * s),
            ]);
            assert!(factor(&mut lu), "s = {s:e}: called singular");
            let mut x = [c(s, 0.0), c(0.0, s)];
            lu.solve(&mut x);
            // det = (2 + j)(3 - 2j) - 1 = 7 - j; x = [(3 - 2j) - j, (2 + j) j - 1] / det
            let det = c(7.0, -1.0);
            let expected = [c(3.0, -3.0) / det, c(-2.0, 2.0) / det];
            for (xi, ei) in x.iter().zip(&expected) {
                assert!(
                    (xi - ei).norm() <= 1e-14 * ei.norm(),
                    "s = {s:e}: {xi} instead of {ei}"
                );
            }
        }
    }

    /// Rows of 1e-150 and 1e150 in one regular matrix (a gram-sized
    /// coordinate coupled to a tonne-sized one, exaggerated): the small
    /// pivot is regular relative to its own row, and the solution exact.
    #[test]
    fn a_regular_matrix_with_rows_of_very_different_scales_is_solved() {
        let (small, big) = (1e-150, 1e150);
        let mut lu = ComplexLu::new(2);
        lu.matrix_mut().copy_from_slice(&[
            c(2.0 * small, small),
            c(small, 0.0),
            c(small, 0.0),
            c(3.0 * big, -2.0 * big),
        ]);
        assert!(factor(&mut lu), "called singular");
        // x = Z^-1 [small, big]: x2 = (big - small x1) / d ~ 1 / (3 - 2j), x1 ~ (1 - x2) / (2 + j)
        let mut x = [c(small, 0.0), c(big, 0.0)];
        lu.solve(&mut x);
        let x2 = c(1.0, 0.0) / c(3.0, -2.0);
        let x1 = (c(1.0, 0.0) - x2) / c(2.0, 1.0);
        assert!((x[0] - x1).norm() <= 1e-14 * x1.norm(), "{}", x[0]);
        assert!((x[1] - x2).norm() <= 1e-14 * x2.norm(), "{}", x[1]);
    }

    /// Singular to working precision at every scale: the rounding residual
    /// of the elimination is far below `n eps` of the entries.
    #[test]
    fn a_singular_matrix_at_any_scale_is_refused() {
        for s in [1e-300, 1e-150, 1.0, 1e150, 1e300] {
            let mut lu = ComplexLu::new(2);
            lu.matrix_mut().copy_from_slice(&[
                c(0.1 * s, 0.1 * s),
                c(0.3 * s, 0.3 * s),
                c(0.3 * s, 0.3 * s),
                c(0.9 * s, 0.9 * s),
            ]);
            assert!(!factor(&mut lu), "s = {s:e}: called regular");
        }
    }
}
