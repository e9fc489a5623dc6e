//! Rank-revealing orthogonal compressions by one-sided Jacobi rotations.

use nalgebra::DMatrix;

use super::power_of_two_near;
use super::svd::svd_failure;
use crate::Result;
use crate::check::all_finite;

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
pub(crate) fn orthogonalize_columns(x: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>)> {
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
    let tol2 = f64::EPSILON * f64::EPSILON * w.nrows() as f64;
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        // Squared column norms, exact at the start of each sweep and updated
        // with each rotation (α' = α - tγ, β' = β + tγ) within it.
        let mut norms: Vec<f64> = w.column_iter().map(|col| col.norm_squared()).collect();
        for i in 0..q {
            for j in (i + 1)..q {
                let (alpha, beta) = (norms[i], norms[j]);
                if alpha <= negligible || beta <= negligible {
                    continue;
                }
                let gamma = dot_columns(&w, i, j);
                // |gamma| <= tol sqrt(alpha beta), squared: both sides are
                // far from overflow and underflow after the scaling above
                if gamma * gamma <= tol2 * (alpha * beta) {
                    continue;
                }
                rotated = true;
                let (c, t) = rotation_of(alpha, beta, gamma);
                rotate_pair(&mut w, i, j, c, c * t);
                rotate_pair(&mut rotation, i, j, c, c * t);
                norms[i] = alpha - t * gamma;
                norms[j] = beta + t * gamma;
            }
        }
        if !rotated {
            let norms = w.column_iter().map(|col| col.norm() * scale).collect();
            return Ok((rotation, norms));
        }
    }
    Err(svd_failure(MAX_SWEEPS))
}

/// The cosine `c` and tangent `t` of the Jacobi rotation that makes a
/// column pair with squared norms `alpha`, `beta` and inner product `gamma`
/// (non-zero) orthogonal: `t` is the smaller root of `t^2 + 2 zeta t - 1 = 0`,
/// `zeta = (beta - alpha) / (2 gamma)`.
///
/// `sqrt(1 + zeta^2)` instead of `hypot` (the rotations are most of the
/// Jacobi time and `hypot` is several times slower than a square root; the
/// difference is one rounding in the rotation, which stays orthogonal to
/// working precision either way); for `|zeta|` beyond `1e150` the square
/// would overflow and `t = 1 / (2 zeta)` is exact to working precision.
fn rotation_of(alpha: f64, beta: f64, gamma: f64) -> (f64, f64) {
    let zeta = (beta - alpha) / (2.0 * gamma);
    let t = if zeta.abs() < 1e150 {
        zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt())
    } else {
        0.5 / zeta
    };
    // |t| <= 1: no overflow
    (1.0 / (1.0 + t * t).sqrt(), t)
}

/// Inner product of columns `i` and `j` of `m`, over the column-major slices.
fn dot_columns(m: &DMatrix<f64>, i: usize, j: usize) -> f64 {
    let rows = m.nrows();
    let data = m.as_slice();
    let (x, y) = (
        &data[i * rows..(i + 1) * rows],
        &data[j * rows..(j + 1) * rows],
    );
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// Columns `(i, j)` (`i < j`) of `m` replaced by `(c m_i - s m_j, s m_i + c m_j)`.
fn rotate_pair(m: &mut DMatrix<f64>, i: usize, j: usize, c: f64, s: f64) {
    let rows = m.nrows();
    // Column-major storage: column i ends before column j starts.
    let (left, right) = m.as_mut_slice().split_at_mut(j * rows);
    let (x, y) = (&mut left[i * rows..(i + 1) * rows], &mut right[..rows]);
    for (x, y) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*x, *y);
        *x = c * a - s * b;
        *y = s * a + c * b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::frobenius;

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
