//! Dense linear algebra shared by the analyses, one concern a module:
//! norms and a conditioned linear solve here; `balance` (power-of-two
//! balancing), `complex_lu` (LU of a small complex matrix in a reused
//! buffer), `banded_lu` (the same for a banded complex matrix), `eigen` (eigenvalues from the Hessenberg form),
//! `compression` (rank-revealing one-sided Jacobi compressions), `expm`
//! (the matrix exponential), `inverse` (in-place Gauss-Jordan inversion),
//! `modal_transfer` and `transfer` (frequency responses in modal
//! coordinates, and the choice between them and the Hessenberg form),
//! `modulus` (complex moduli without libm's `hypot`),
//! `lyapunov` (continuous and discrete Lyapunov
//! equations by Bartels-Stewart, and their factor form by Hammarling's
//! method), `symmetric_eigen` (dense symmetric
//! eigensolvers), `tridiagonal` (the `O(n^2)` symmetric tridiagonal
//! eigensolver behind chains) and `const_solve` (`const fn` arithmetic of generated
//! models).
//!
//! Every routine reports failure as an [`Error`]. The nalgebra calls that
//! would never return on data whose squared norms overflow (balancing) are
//! guarded here, once, so that callers need not repeat the guards.

pub(crate) mod balance;
pub(crate) mod banded_lu;
pub(crate) mod complex_lu;
pub(crate) mod compression;
pub(crate) mod const_solve;
pub(crate) mod eigen;
pub(crate) mod expm;
pub(crate) mod hessenberg_transfer;
pub(crate) mod inverse;
pub(crate) mod lyapunov;
pub(crate) mod modal_transfer;
pub(crate) mod modulus;
pub(crate) mod svd;
pub(crate) mod symmetric_eigen;
pub(crate) mod transfer;
pub(crate) mod tridiagonal;

use nalgebra::DMatrix;

use crate::check::all_finite;
use crate::{Error, Result, check};

pub(crate) use balance::{balance, balance_matrix};
pub(crate) use compression::{left_compression, right_compression};
pub(crate) use eigen::{Order, eigenvalues, real_schur, spectral_radius};
pub(crate) use inverse::invert_in_place;
pub(crate) use svd::svd_failure;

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
    // The sum of squares is exact up to rounding unless it overflows or its
    // terms underflow; only then is the copy scaled (most calls take one
    // pass and no allocation).
    let direct = m.norm();
    if direct.is_finite() && direct >= NO_UNDERFLOW {
        return direct;
    }
    let scale = power_of_two_near(m.amax());
    (m / scale).norm() * scale
}

/// Frobenius norms from this one up have lost nothing to underflow that
/// shows in their rounding: the squares that underflow (entries below
/// `1e-154`) add less than `n^2 1e-308`, a fraction `n^2 1e-108` of the
/// square of the norm.
const NO_UNDERFLOW: f64 = 1e-100;

/// The power of two closest below `x`, kept a normal number so that
/// dividing by it is exact and finite (1 for zero or non-finite `x`).
pub(crate) fn power_of_two_near(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        // log2 of a finite positive f64 lies in [-1075, 1024]; clamped to the
        // exponents of normal numbers (`powi` of a larger negative one would
        // compute 1 / inf = 0).
        2f64.powi(x.log2().floor().clamp(-1022.0, 1023.0) as i32)
    } else {
        1.0
    }
}

/// Replaces the square matrix `x` by its symmetric part `(X + X') / 2` in
/// place: reductions and Riccati or Stein iterates drift a few ulps from
/// symmetry by rounding, and every consumer assumes exact symmetry (the
/// symmetric eigensolvers read one triangle only).
pub(crate) fn symmetrize(x: &mut DMatrix<f64>) {
    let n = x.nrows();
    for j in 0..n {
        for i in (j + 1)..n {
            let mean = 0.5 * (x[(i, j)] + x[(j, i)]);
            x[(i, j)] = mean;
            x[(j, i)] = mean;
        }
    }
}

/// The symmetric part `(M + M') / 2` of a borrowed matrix (see [`symmetrize`]).
pub(crate) fn sym(m: &DMatrix<f64>) -> DMatrix<f64> {
    let mut x = m.clone();
    symmetrize(&mut x);
    x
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

/// Uniform numbers in `[-0.5, 0.5)` from a fixed-seed linear congruential
/// generator, for the unit tests of this module's routines.
#[cfg(test)]
pub(crate) fn test_uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn frobenius_norm_does_not_overflow() {
        let m = DMatrix::from_element(2, 2, 1e200);
        assert!((frobenius(&m) - 2e200).abs() < 1e186);
        let small = DMatrix::from_row_slice(1, 2, &[3.0, 4.0]);
        assert!((frobenius(&small) - 5.0).abs() < 1e-15);
        // Subnormal entries: the scale stays a normal power of two.
        let tiny = DMatrix::from_row_slice(1, 2, &[3e-310, 4e-310]);
        assert!((frobenius(&tiny) / 5e-310 - 1.0).abs() < 1e-12);
    }
}
