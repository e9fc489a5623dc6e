//! Quantities read off a singular value decomposition (nalgebra's, with an
//! iteration budget that grows with the size): numerical rank, a row-space
//! basis, the condition number, and the error of a decomposition that did
//! not converge.

use nalgebra::{Complex, DMatrix};

use crate::{Error, Result};

/// The error of a singular value computation that did not converge within
/// `iterations` (or met non-finite data, `iterations: 0`).
pub(crate) fn svd_failure(iterations: usize) -> Error {
    Error::NoConvergence {
        algorithm: "singular value decomposition",
        iterations,
        residual: f64::NAN,
    }
}

/// The numerical rank of `b` (singular values above `max(n, m) eps sigma_max`,
/// numpy's `matrix_rank`).
pub(crate) fn column_rank(b: &DMatrix<f64>) -> Result<usize> {
    let iterations = 100 * b.nrows().max(b.ncols()) + 1000;
    let sv = b
        .clone()
        .try_svd_unordered(false, false, f64::EPSILON, iterations)
        .ok_or_else(|| svd_failure(iterations))?
        .singular_values;
    let tol = sv.max() * b.nrows().max(b.ncols()) as f64 * f64::EPSILON;
    Ok(sv.iter().filter(|&&s| s > tol).count())
}

/// The first `r` right singular vectors of `b` (`m x r`), which span its row space.
pub(crate) fn leading_right_singular_vectors(b: &DMatrix<f64>, r: usize) -> Result<DMatrix<f64>> {
    let iterations = 100 * b.nrows().max(b.ncols()) + 1000;
    let v_t = b
        .clone()
        .try_svd(false, true, f64::EPSILON, iterations)
        .and_then(|svd| svd.v_t)
        .ok_or_else(|| svd_failure(iterations))?;
    Ok(v_t.rows(0, r).transpose())
}

/// The 2-norm condition number of a complex matrix.
pub(crate) fn condition_number(x: &DMatrix<Complex<f64>>) -> Result<f64> {
    let iterations = 100 * x.nrows() + 1000;
    let sv = x
        .clone()
        .try_svd_unordered(false, false, f64::EPSILON, iterations)
        .ok_or_else(|| svd_failure(iterations))?
        .singular_values;
    Ok(sv.max() / sv.min())
}
