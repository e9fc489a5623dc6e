//! Dense linear algebra shared by the analyses: norms, a linear solve with a
//! condition check, balancing, eigenvalues from the real Schur form and
//! rank-revealing orthogonal compressions by one-sided Jacobi rotations.
//!
//! Every routine reports failure as an [`Error`]. The nalgebra calls that
//! would never return on data whose squared norms overflow (balancing) are
//! guarded here, once, so that callers need not repeat the guards.

use nalgebra::linalg::Schur;
use nalgebra::{Complex, DMatrix, DVector};

use crate::{Error, Result, check};

/// Induced 1-norm: largest absolute column sum.
pub(crate) fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Frobenius norm that does not overflow for entries above `1e154`: the
/// matrix is scaled by a power of two (exact) before squaring, so the value
/// equals `m.norm()` whenever that one is finite and not underflowed.
pub(crate) fn frobenius(m: &DMatrix<f64>) -> f64 {
    let scale = power_of_two_near(m.amax());
    (m / scale).norm() * scale
}

/// The power of two closest below `x`, kept a normal number so that
/// dividing by it is exact and finite (1 for zero or non-finite `x`).
fn power_of_two_near(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        // log2 of a finite positive f64 lies in [-1075, 1024]; clamped to the
        // exponents of normal numbers (`powi` of a larger negative one would
        // compute 1 / inf = 0).
        2f64.powi(x.log2().floor().clamp(-1022.0, 1023.0) as i32)
    } else {
        1.0
    }
}

/// Whether every entry of `m` is finite.
pub(crate) fn all_finite(m: &DMatrix<f64>) -> bool {
    m.iter().all(|v| v.is_finite())
}

/// The symmetric part `(M + M') / 2`; Riccati and Stein iterates drift from
/// symmetry by rounding, and every consumer assumes exact symmetry.
pub(crate) fn sym(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// `M^-1 R` by LU with partial pivoting.
///
/// Fails with [`Error::Singular`] naming `what` when `M` is singular to
/// working precision: its reciprocal condition number in the 1-norm,
/// `1 / (‖M‖₁ ‖M^-1‖₁)`, is below `n eps` (or NaN, from an overflowed
/// inverse), or the solution is not finite.
pub(crate) fn solve(
    what: &'static str,
    m: &DMatrix<f64>,
    rhs: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let n = check::square(what, m)?;
    check::shape("right-hand side", rhs, n, rhs.ncols())?;
    if n == 0 {
        return Ok(rhs.clone());
    }
    let lu = m.clone().lu();
    let inverse = lu.try_inverse().ok_or(Error::Singular { what })?;
    let rcond = 1.0 / (norm1(m) * norm1(&inverse));
    if rcond.is_nan() || rcond <= n as f64 * f64::EPSILON {
        return Err(Error::Singular { what });
    }
    match lu.solve(rhs) {
        Some(x) if all_finite(&x) => Ok(x),
        _ => Err(Error::Singular { what }),
    }
}

/// Balances the state coordinates of `(A, B, C)` in place and returns the
/// diagonal `s` of the similarity `S`: `A <- S^-1 A S`, `B <- S^-1 B`,
/// `C <- C S`, with every `s_i` a power of two so that nothing is rounded.
///
/// For each state, the off-diagonal part of its column of `[A; C]` and of its
/// row of `[A B]` are brought to comparable 2-norms; a scale changes only when
/// it lowers the sum of their squares by 5 %, so the sweeps end (Parlett and
/// Reinsch, "Balancing a matrix for calculation of eigenvalues and
/// eigenvectors", Numer. Math. 13, 1969; with `B` and `C` as SLICOT's TB01ID
/// does). Pass `B` with no column and `C` with no row to balance `A` alone.
///
/// Left unbalanced (`S = I`) when the squared norms overflow: with an
/// infinite norm no scale can ever satisfy the test and the sweep would not
/// end.
pub(crate) fn balance(
    a: &mut DMatrix<f64>,
    b: &mut DMatrix<f64>,
    c: &mut DMatrix<f64>,
) -> DVector<f64> {
    let n = a.nrows();
    let mut scaling = DVector::from_element(n, 1.0);
    if !(a.norm_squared() + b.norm_squared() + c.norm_squared()).is_finite() {
        return scaling;
    }
    // Each accepted change lowers the (finite) sum of squares by 5 %, so the
    // sweeps end; the cap is a guard.
    for _ in 0..100 {
        let mut converged = true;
        for i in 0..n {
            if let Some(f) = balancing_factor(a, b, c, i) {
                converged = false;
                scaling[i] *= f;
                a.column_mut(i).scale_mut(f);
                c.column_mut(i).scale_mut(f);
                a.row_mut(i).unscale_mut(f);
                b.row_mut(i).unscale_mut(f);
            }
        }
        if converged {
            break;
        }
    }
    scaling
}

/// The power of two `f` that balances state `i`, or `None` when scaling by it
/// would not lower the norms enough to be worth it.
fn balancing_factor(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>, i: usize) -> Option<f64> {
    const RADIX: f64 = 2.0;
    let off_diagonal_squares = |values: &mut dyn Iterator<Item = (usize, f64)>| {
        values
            .filter(|(k, _)| *k != i)
            .map(|(_, v)| v * v)
            .sum::<f64>()
    };
    let col = off_diagonal_squares(&mut a.column(i).iter().copied().enumerate())
        + c.column(i).norm_squared();
    let row =
        off_diagonal_squares(&mut a.row(i).iter().copied().enumerate()) + b.row(i).norm_squared();
    if col == 0.0 || row == 0.0 {
        return None;
    }
    let (mut col_norm, mut row_norm) = (col.sqrt(), row.sqrt());
    let mut f = 1.0;
    while col_norm < row_norm / RADIX {
        col_norm *= RADIX;
        row_norm /= RADIX;
        f *= RADIX;
    }
    while col_norm >= row_norm * RADIX {
        col_norm /= RADIX;
        row_norm *= RADIX;
        f /= RADIX;
    }
    (col_norm * col_norm + row_norm * row_norm < 0.95 * (col + row)).then_some(f)
}

/// Balances a square matrix alone (see [`balance`]); returns the scaling.
pub(crate) fn balance_matrix(a: &mut DMatrix<f64>) -> DVector<f64> {
    let n = a.nrows();
    balance(a, &mut DMatrix::zeros(n, 0), &mut DMatrix::zeros(0, n))
}

/// How [`eigenvalues`] orders its result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Order {
    /// Ascending real part, then ascending imaginary part (poles, zeros).
    AscendingReal,
    /// Decreasing modulus, then real part, then imaginary part (discrete
    /// closed loops, whose stability is the largest modulus).
    DecreasingModulus,
}

/// Eigenvalues of a real square matrix in the given order; complex pairs are
/// exact conjugates (each comes from one 2x2 block of the real Schur form).
///
/// The matrix is scaled by a power of two when its entries are far from one
/// (exact, and the eigenvalues scale with it), balanced (see [`balance`]),
/// and reduced to real Schur form by Francis double-shift QR. That
/// iteration, without exceptional shifts, can cycle (on a cyclic permutation,
/// for instance); an orthogonal similarity breaks the symmetry and it is
/// retried once.
///
/// Fails with [`Error::Shape`] or [`Error::NonFinite`] (`what: "A"`) on bad
/// input and [`Error::NoConvergence`] when the retry fails too (the reported
/// residual is NaN because nalgebra does not expose it).
pub(crate) fn eigenvalues(a: &DMatrix<f64>, order: Order) -> Result<Vec<Complex<f64>>> {
    let n = check::square("A", a)?;
    check::finite("A", a)?;
    if n == 0 {
        return Ok(Vec::new());
    }
    let amax = a.amax();
    // Scaled only far from one, so that ordinary matrices keep every bit.
    let scale = if (2f64.powi(-500)..=2f64.powi(500)).contains(&amax) {
        1.0
    } else {
        power_of_two_near(amax)
    };
    let mut balanced = a / scale;
    balance_matrix(&mut balanced);
    let mut values: Vec<Complex<f64>> = quasi_triangular_eigenvalues(&real_schur_form(balanced)?)
        .into_iter()
        .map(|z| z * scale)
        .collect();
    match order {
        Order::AscendingReal => {
            values.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        }
        Order::DecreasingModulus => values.sort_by(|x, y| {
            y.norm()
                .total_cmp(&x.norm())
                .then(x.re.total_cmp(&y.re))
                .then(x.im.total_cmp(&y.im))
        }),
    }
    Ok(values)
}

/// The quasi-triangular factor `T` of the real Schur form `A = Q T Q'` of a
/// finite, non-empty square matrix, retried once after an orthogonal
/// similarity when the iteration does not converge.
fn real_schur_form(a: DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    let max_iterations = 30 * n.max(10);
    if let Some(schur) = Schur::try_new(a.clone(), f64::EPSILON, max_iterations) {
        return Ok(schur.unpack().1);
    }
    let h = householder(n);
    Schur::try_new(&h * a * &h, f64::EPSILON, max_iterations)
        .map(|schur| schur.unpack().1)
        .ok_or(Error::NoConvergence {
            algorithm: "real Schur form (Francis double-shift QR)",
            iterations: max_iterations,
            residual: f64::NAN,
        })
}

/// Largest modulus of the eigenvalues (spectral radius); 0 for an empty list.
pub(crate) fn spectral_radius(eig: &[Complex<f64>]) -> f64 {
    eig.iter().fold(0.0, |acc, z| acc.max(z.norm()))
}

/// The symmetric orthogonal reflector `I - 2 v v' / v'v` with `v = (1, 2, ..., n)`.
fn householder(n: usize) -> DMatrix<f64> {
    let v = DVector::from_iterator(n, (1..=n).map(|k| k as f64));
    DMatrix::<f64>::identity(n, n) - (&v * v.transpose()) * (2.0 / v.norm_squared())
}

/// Eigenvalues of an upper quasi-triangular matrix (1x1 and 2x2 diagonal blocks).
fn quasi_triangular_eigenvalues(t: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let has_block = i + 1 < n && t[(i + 1, i)] != 0.0;
        if has_block {
            out.extend(block_eigenvalues(
                t[(i, i)],
                t[(i, i + 1)],
                t[(i + 1, i)],
                t[(i + 1, i + 1)],
            ));
            i += 2;
        } else {
            out.push(Complex::new(t[(i, i)], 0.0));
            i += 1;
        }
    }
    out
}

/// Eigenvalues of the 2x2 block `[[a, b], [c, d]]`; a complex pair as
/// `re - i im, re + i im`.
fn block_eigenvalues(a: f64, b: f64, c: f64, d: f64) -> [Complex<f64>; 2] {
    let half_trace = 0.5 * (a + d);
    let half_diff = 0.5 * (a - d);
    let discriminant = half_diff * half_diff + b * c;
    if discriminant < 0.0 {
        let im = (-discriminant).sqrt();
        return [Complex::new(half_trace, -im), Complex::new(half_trace, im)];
    }
    // Real pair left in a block: larger root without cancellation, smaller
    // one from the determinant.
    let root = discriminant.sqrt();
    let big = half_trace + root.copysign(half_trace);
    let det = a * d - b * c;
    let small = if big == 0.0 { 0.0 } else { det / big };
    [Complex::new(big, 0.0), Complex::new(small, 0.0)]
}

/// Orthogonal `U` (`r x r`, `r` the rows of `m`) whose first `rank` columns
/// span the column space of `m`, so that `U' M = [M1; ~0]` with `M1` of full
/// row rank; `rank` counts the singular values above `tol`.
///
/// The columns of `U` are the rotations that make the rows of `m` mutually
/// orthogonal (see [`orthogonalize_columns`], applied to `M'`), ordered by
/// decreasing row norm: the singular values.
pub(crate) fn left_compression(m: &DMatrix<f64>, tol: f64) -> Result<(DMatrix<f64>, usize)> {
    let r = m.nrows();
    if r == 0 || m.ncols() == 0 {
        return Ok((DMatrix::identity(r, r), 0));
    }
    let (rotation, singular_values) = orthogonalize_columns(&m.transpose())?;
    let order = decreasing(&singular_values);
    let rank = order.iter().filter(|&&k| singular_values[k] > tol).count();
    Ok((rotation.select_columns(&order), rank))
}

/// Orthogonal `W` (`n x n`, `n` the columns of `m`) with `M W = [~0, M2]`,
/// `M2` of full column rank in the last `rank` columns; `rank` counts the
/// singular values above `tol`. Computed like [`left_compression`], on `M`.
pub(crate) fn right_compression(m: &DMatrix<f64>, tol: f64) -> Result<(DMatrix<f64>, usize)> {
    let n = m.ncols();
    if m.nrows() == 0 || n == 0 {
        return Ok((DMatrix::identity(n, n), 0));
    }
    let (rotation, singular_values) = orthogonalize_columns(m)?;
    // Null-space directions first (ascending), row-space directions last.
    let mut order = decreasing(&singular_values);
    order.reverse();
    let rank = order.iter().filter(|&&k| singular_values[k] > tol).count();
    Ok((rotation.select_columns(&order), rank))
}

/// Indices of `values` by decreasing value.
fn decreasing(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[j].total_cmp(&values[i]));
    order
}

/// One-sided Jacobi (Hestenes) orthogonalization: an orthogonal `J`
/// (`q x q`) such that the columns of `X J` (`X` is `p x q`) are mutually
/// orthogonal, and their 2-norms, which are the singular values of `X`
/// (padded with zeros when `q > p`).
///
/// Each rotation of a column pair makes the pair orthogonal; sweeps over all
/// pairs converge quadratically, and the singular values come out with small
/// relative error (Demmel and Veselić, "Jacobi's method is more accurate
/// than QR", SIAM J. Matrix Anal. Appl. 13, 1992). nalgebra's SVD is not
/// used here: with singular vectors requested it can return wrong values
/// and vectors without reporting a failure (nalgebra issue #1172), which
/// would corrupt every rank decision. `X` is scaled by a power of two first
/// (exact), so that squared norms neither overflow nor underflow.
fn orthogonalize_columns(x: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>)> {
    const MAX_SWEEPS: usize = 60;
    if !all_finite(x) {
        return Err(svd_failure(0));
    }
    let q = x.ncols();
    let scale = power_of_two_near(x.amax());
    let mut w = x / scale;
    let mut rotation = DMatrix::identity(q, q);
    // Columns this small are zero to working precision; rotating their
    // rounding noise would never end.
    let negligible = (f64::EPSILON * w.norm()).powi(2);
    let tol = f64::EPSILON * (w.nrows() as f64).sqrt();
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for i in 0..q {
            for j in (i + 1)..q {
                let alpha = w.column(i).norm_squared();
                let beta = w.column(j).norm_squared();
                let gamma = w.column(i).dot(&w.column(j));
                if alpha <= negligible
                    || beta <= negligible
                    || gamma.abs() <= tol * (alpha * beta).sqrt()
                {
                    continue;
                }
                rotated = true;
                // The smaller root t of t^2 + 2 zeta t - 1 = 0 zeroes the
                // inner product of the rotated pair.
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + zeta.hypot(1.0));
                let c = 1.0 / t.hypot(1.0);
                rotate_pair(&mut w, i, j, c, c * t);
                rotate_pair(&mut rotation, i, j, c, c * t);
            }
        }
        if !rotated {
            let norms = w.column_iter().map(|col| col.norm() * scale).collect();
            return Ok((rotation, norms));
        }
    }
    Err(svd_failure(MAX_SWEEPS))
}

/// Columns `(i, j)` of `m` replaced by `(c m_i - s m_j, s m_i + c m_j)`.
fn rotate_pair(m: &mut DMatrix<f64>, i: usize, j: usize, c: f64, s: f64) {
    for k in 0..m.nrows() {
        let (x, y) = (m[(k, i)], m[(k, j)]);
        m[(k, i)] = c * x - s * y;
        m[(k, j)] = s * x + c * y;
    }
}

/// The error of a singular value computation that did not converge within
/// `iterations` (or met non-finite data, `iterations: 0`).
pub(crate) fn svd_failure(iterations: usize) -> Error {
    Error::NoConvergence {
        algorithm: "singular value decomposition",
        iterations,
        residual: f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balance_leaves_a_matrix_with_overflowing_norms_alone() {
        // nalgebra's sweep never ends on an infinite norm; this one returns.
        let original = DMatrix::from_row_slice(2, 2, &[1e200, 1.0, 1e-3, 2.0]);
        let mut a = original.clone();
        let s = balance_matrix(&mut a);
        assert_eq!(s, DVector::from_element(2, 1.0));
        assert_eq!(a, original);
    }

    #[test]
    fn balance_equalizes_row_and_column_norms_by_powers_of_two() {
        let mut a = DMatrix::from_row_slice(2, 2, &[0.0, 1024.0, 1.0 / 1024.0, 0.0]);
        let s = balance_matrix(&mut a);
        assert!((a[(0, 1)] - 1.0).abs() < 1e-15 && (a[(1, 0)] - 1.0).abs() < 1e-15);
        assert!(s.iter().all(|v| v.log2().fract() == 0.0));
    }

    #[test]
    fn solve_refuses_a_matrix_singular_to_working_precision() {
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + 1e-16]);
        let rhs = DMatrix::from_element(2, 1, 1.0);
        assert!(matches!(
            solve("M", &m, &rhs),
            Err(Error::Singular { what: "M" })
        ));
        let well = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 3.0]);
        let x = solve("M", &well, &rhs).expect("well conditioned");
        assert!((&well * x - rhs).amax() < 1e-15);
    }

    #[test]
    fn eigenvalue_orders_and_exact_conjugates() -> Result<()> {
        // Blocks: 0.5, and 0.1 ± 0.9i (modulus above 0.5).
        let a = DMatrix::from_row_slice(3, 3, &[0.5, 0.0, 0.0, 0.0, 0.1, 0.9, 0.0, -0.9, 0.1]);
        let ascending = eigenvalues(&a, Order::AscendingReal)?;
        assert!((ascending[0].im + 0.9).abs() < 1e-15 && (ascending[2].re - 0.5).abs() < 1e-15);
        assert_eq!(ascending[1], ascending[0].conj());
        let decreasing = eigenvalues(&a, Order::DecreasingModulus)?;
        assert!((decreasing[2].re - 0.5).abs() < 1e-15);
        Ok(())
    }

    #[test]
    fn frobenius_norm_does_not_overflow() {
        let m = DMatrix::from_element(2, 2, 1e200);
        assert!((frobenius(&m) - 2e200).abs() < 1e186);
        let small = DMatrix::from_row_slice(1, 2, &[3.0, 4.0]);
        assert!((frobenius(&small) - 5.0).abs() < 1e-15);
        // Subnormal entries: the scale stays a normal power of two.
        let tiny = DMatrix::from_row_slice(1, 2, &[3e-310, 4e-310]);
        assert!((frobenius(&tiny) / 5e-310 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn jacobi_singular_values_hold_where_nalgebra_svd_with_vectors_fails() -> Result<()> {
        // Inputs on which nalgebra 0.35's SVD with vectors returns wrong
        // singular values (issue #1172): rank one, sigma = sqrt(45); and a
        // full-rank matrix whose squared singular values must sum to 21.
        let rank_one =
            DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 0.0, 2.0, 4.0, 0.0, 2.0, 4.0, 0.0]);
        let (j, sv) = orthogonalize_columns(&rank_one)?;
        let mut sorted = sv.clone();
        sorted.sort_by(|x, y| y.total_cmp(x));
        assert!((sorted[0] - 45f64.sqrt()).abs() < 1e-14 && sorted[1] < 1e-15);
        assert!((j.transpose() * &j - DMatrix::<f64>::identity(3, 3)).amax() < 1e-15);
        let full = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 2.0, 2.0, -1.0, -1.0, 2.0, 1.0, -1.0]);
        let (_, sv) = orthogonalize_columns(&full)?;
        assert!((sv.iter().map(|s| s * s).sum::<f64>() - 21.0).abs() < 1e-13);
        let product: f64 = sv.iter().product();
        assert!((product - full.determinant().abs()).abs() < 1e-13);
        Ok(())
    }

    #[test]
    fn compressions_reveal_the_rank() -> Result<()> {
        // Rank one: both columns along (1, 2, 2) / 3.
        let m = DMatrix::from_row_slice(3, 2, &[1.0, 2.0, 2.0, 4.0, 2.0, 4.0]);
        let (u, rank) = left_compression(&m, 1e-12)?;
        assert_eq!(rank, 1);
        assert!((u.transpose() * &m).rows(1, 2).amax() < 1e-14);
        let (w, rank) = right_compression(&m, 1e-12)?;
        assert_eq!(rank, 1);
        assert!((&m * w).column(0).amax() < 1e-14);
        Ok(())
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config {
            cases: 64,
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x1a5e),
            failure_persistence: None,
            ..proptest::test_runner::Config::default()
        })]

        /// Products `L R` of rank `k` (shapes up to 7 x 7): both compressions
        /// find the rank, and what they declare zero is rounding.
        #[test]
        fn compressions_find_the_rank_of_low_rank_products(
            (p, q, k) in (1usize..=7, 1usize..=7, 0usize..=3),
            entries in proptest::collection::vec(-1.0..1.0f64, 2 * 7 * 3),
        ) {
            let k = k.min(p).min(q);
            let l = DMatrix::from_fn(p, k, |i, j| entries[i * 3 + j]);
            let r = DMatrix::from_fn(k, q, |i, j| entries[21 + i * 7 + j]);
            let m = &l * &r;
            let tol = 1e-10 * frobenius(&m).max(1.0);
            // Generic factors have full rank k (almost surely; the margin
            // keeps the assumption honest).
            let (u, rank) = left_compression(&m, tol)?;
            proptest::prop_assume!(k == 0 || (u.transpose() * &m).rows(0, k).amax() > 1e-6);
            proptest::prop_assert_eq!(rank, k);
            proptest::prop_assert!((u.transpose() * &u - DMatrix::<f64>::identity(p, p)).amax() < 1e-14);
            proptest::prop_assert!((u.transpose() * &m).rows(k, p - k).amax() < 1e-14 * frobenius(&m).max(1.0));
            let (w, rank) = right_compression(&m, tol)?;
            proptest::prop_assert_eq!(rank, k);
            proptest::prop_assert!((&m * w).columns(0, q - k).amax() < 1e-14 * frobenius(&m).max(1.0));
        }
    }
}
