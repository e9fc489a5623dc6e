//! The matrix exponential by scaling and squaring with Padé approximants.
//!
//! Algorithm 5.1 of Al-Mohy & Higham, "A new scaling and squaring algorithm
//! for the matrix exponential", SIAM J. Matrix Anal. Appl. 31 (2009), which
//! refines Higham, SIAM J. Matrix Anal. Appl. 26 (2005): the Padé degree
//! `m ∈ {3, 5, 7, 9, 13}` and the number of squarings `s` are chosen from
//! `‖A^k‖^(1/k)` rather than `‖A‖`, and the correction `ℓ(A, m)` guards
//! against the overscaling that makes the 2005 algorithm lose accuracy on
//! non-normal matrices. The norms are computed exactly (the matrices this
//! crate handles are small), where the paper estimates them.

use std::cell::OnceCell;

use nalgebra::DMatrix;
use nalgebra::linalg::balancing;

use crate::check::all_finite;
use crate::linalg::{balance_matrix, norm1};
use crate::{Error, Result, check};

use lumped_fixed::pade::{B3, B5, B7, B9, B13, THETA3, THETA5, THETA7, THETA9, THETA13};

/// Unit roundoff of `f64`, `2^-53`.
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// The matrix exponential `e^A = Σ A^k / k!` of a square matrix.
///
/// Scaling and squaring with a diagonal Padé approximant of degree 3, 5, 7,
/// 9 or 13 (Al-Mohy & Higham 2009, Algorithm 5.1), after an exact
/// power-of-two diagonal balancing when that lowers `‖A‖₁`: small norms get a low
/// degree and no squaring, so `expm(1e-20 * A) = I + 1e-20 * A` to working
/// precision; large norms are scaled by `2^-s` and squared back `s` times.
///
/// # Errors
///
/// [`Error::Shape`] when `a` is not square, [`Error::NonFinite`] when it
/// holds NaN or an infinity, [`Error::Singular`] (`what: "Padé denominator"`)
/// if the denominator of the approximant cannot be inverted (not expected for
/// finite input), and [`Error::Unsupported`] when the result overflows `f64`.
///
/// # Examples
///
/// ```
/// use lumped_model::expm;
/// use nalgebra::DMatrix;
///
/// // Rotation generator: e^(θ J) = [[cos θ, sin θ], [-sin θ, cos θ]].
/// let theta = 0.7_f64;
/// let j = DMatrix::from_row_slice(2, 2, &[0.0, theta, -theta, 0.0]);
/// let e = expm(&j)?;
/// assert!((e[(0, 0)] - theta.cos()).abs() < 1e-15);
/// assert!((e[(0, 1)] - theta.sin()).abs() < 1e-15);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn expm(a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = check::square("A", a)?;
    check::finite("A", a)?;
    let norm_a = norm1(a);
    if norm_a == 0.0 {
        return Ok(DMatrix::identity(n, n));
    }
    if !norm_a.is_finite() {
        return Err(overflow());
    }
    if !is_upper_triangular(a) && is_upper_triangular(&a.transpose()) {
        // e^(A') = (e^A)': lower triangular matrices get the triangular path too.
        return expm(&a.transpose()).map(|x| x.transpose());
    }
    // Balancing D^-1 A D with D a diagonal of powers of two is exact and
    // keeps entry-wise accuracy on badly scaled matrices (states in metres
    // next to states in metres per second); applied only when it lowers
    // the norm (Al-Mohy & Higham 2009, Section 6).
    let mut balanced = a.clone();
    let scaling = balance_matrix(&mut balanced);
    let norm_balanced = norm1(&balanced);
    let x = if norm_balanced < norm_a {
        let mut x = exponential(&balanced, norm_balanced)?;
        balancing::unbalance(&mut x, &scaling);
        x
    } else {
        exponential(a, norm_a)?
    };
    if all_finite(&x) {
        Ok(x)
    } else {
        Err(overflow())
    }
}

/// `e^A` for a matrix of positive, finite 1-norm `norm_a`, without balancing.
fn exponential(a: &DMatrix<f64>, norm_a: f64) -> Result<DMatrix<f64>> {
    let powers = Powers::new(a);
    if !powers.far_from_overflow() {
        return squared_from_scaled(a, norm_a);
    }
    let triangular = is_upper_triangular(a);
    match choose_low_degree(a, &powers, norm_a) {
        Some(approximant) => {
            let mut x = approximant?;
            if triangular {
                exact_diagonals(&mut x, a, 1.0);
            }
            Ok(x)
        }
        None => scaled_degree_13(a, &powers, triangular),
    }
}

/// `(e^(2^-s A))^(2^s)` with `s` chosen from `‖A‖₁` alone so that
/// `‖2^-s A‖₁ <= θ13` (the scaling of Higham 2005): the fallback for a matrix
/// whose powers come near overflow, where the power-based choice of `s`
/// would need scale factors `2^(-6 s)` below the range of `f64`. Its
/// exponential mostly overflows, which the caller reports, but need not
/// (`A = -c I`).
fn squared_from_scaled(a: &DMatrix<f64>, norm_a: f64) -> Result<DMatrix<f64>> {
    // norm_a is finite, so s <= 1022 and 2^-s is a normal number.
    let s = (norm_a / THETA13).log2().ceil().clamp(0.0, 1022.0) as i32;
    let scaled = a * 2f64.powi(-s);
    // ‖scaled‖₁ <= θ13: its powers are small and this does not recurse again.
    let mut x = exponential(&scaled, norm1(&scaled))?;
    for _ in 0..s {
        x = &x * &x;
        if !all_finite(&x) {
            return Err(overflow());
        }
    }
    Ok(x)
}

fn overflow() -> Error {
    Error::Unsupported {
        reason: "the matrix exponential overflows f64".to_owned(),
    }
}

/// The even powers `A^2, A^4, A^6` shared by every Padé degree, and `A^8`
/// once a degree above 5 asks for it.
struct Powers {
    a2: DMatrix<f64>,
    a4: DMatrix<f64>,
    a6: DMatrix<f64>,
    a8: OnceCell<DMatrix<f64>>,
}

impl Powers {
    fn new(a: &DMatrix<f64>) -> Self {
        let a2 = a * a;
        let a4 = &a2 * &a2;
        let a6 = &a2 * &a4;
        Self {
            a2,
            a4,
            a6,
            a8: OnceCell::new(),
        }
    }

    fn a8(&self) -> &DMatrix<f64> {
        self.a8.get_or_init(|| &self.a4 * &self.a4)
    }

    /// Whether `‖A^k‖₁ <= 2^500` for `k = 2, 4, 6` (false on NaN): this bounds
    /// the squarings `s` of [`scaled_degree_13`] so that the factors
    /// `2^(-6 s)` applied to the powers stay normal numbers.
    fn far_from_overflow(&self) -> bool {
        let limit = 2f64.powi(500);
        [&self.a2, &self.a4, &self.a6]
            .iter()
            .all(|m| norm1(m) <= limit)
    }
}

/// Degree 3, 5, 7 or 9 without scaling when the norms allow it; `None` when
/// degree 13 with scaling is needed.
fn choose_low_degree(a: &DMatrix<f64>, p: &Powers, norm_a: f64) -> Option<Result<DMatrix<f64>>> {
    let n = a.nrows();
    let id = DMatrix::<f64>::identity(n, n);
    let d4 = norm1(&p.a4).powf(0.25);
    let d6 = norm1(&p.a6).powf(1.0 / 6.0);
    let eta1 = d4.max(d6);
    if eta1 <= THETA3 && ell(a, norm_a, 3) == 0 {
        let u = a * (&p.a2 * B3[3] + &id * B3[1]);
        let v = &p.a2 * B3[2] + &id * B3[0];
        return Some(pade_quotient(u, v));
    }
    if eta1 <= THETA5 && ell(a, norm_a, 5) == 0 {
        let u = a * (&p.a4 * B5[5] + &p.a2 * B5[3] + &id * B5[1]);
        let v = &p.a4 * B5[4] + &p.a2 * B5[2] + &id * B5[0];
        return Some(pade_quotient(u, v));
    }
    let a8 = p.a8();
    let d8 = norm1(a8).powf(0.125);
    let eta3 = d6.max(d8);
    if eta3 <= THETA7 && ell(a, norm_a, 7) == 0 {
        let u = a * (&p.a6 * B7[7] + &p.a4 * B7[5] + &p.a2 * B7[3] + &id * B7[1]);
        let v = &p.a6 * B7[6] + &p.a4 * B7[4] + &p.a2 * B7[2] + &id * B7[0];
        return Some(pade_quotient(u, v));
    }
    if eta3 <= THETA9 && ell(a, norm_a, 9) == 0 {
        let u = a * (a8 * B9[9] + &p.a6 * B9[7] + &p.a4 * B9[5] + &p.a2 * B9[3] + &id * B9[1]);
        let v = a8 * B9[8] + &p.a6 * B9[6] + &p.a4 * B9[4] + &p.a2 * B9[2] + &id * B9[0];
        return Some(pade_quotient(u, v));
    }
    None
}

/// Degree 13 applied to `2^-s A`, then `s` squarings.
fn scaled_degree_13(a: &DMatrix<f64>, p: &Powers, triangular: bool) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    let d6 = norm1(&p.a6).powf(1.0 / 6.0);
    let d8 = norm1(p.a8()).powf(0.125);
    let d10 = norm1(&(&p.a4 * &p.a6)).powf(0.1);
    let eta5 = d6.max(d8).min(d8.max(d10));
    let mut s = if eta5 > THETA13 {
        // At most about 80: the caller checked `‖A^6‖₁ <= 2^500`.
        (eta5 / THETA13).log2().ceil().max(0.0) as i32
    } else {
        0
    };
    let scaled = a * 2f64.powi(-s);
    // ℓ <= 42: its α is finite, so log2(α / u) / 26 < (1024 + 53) / 26.
    s += ell(&scaled, norm1(&scaled), 13) as i32;
    let a1 = a * 2f64.powi(-s);
    let a2 = &p.a2 * 2f64.powi(-2 * s);
    let a4 = &p.a4 * 2f64.powi(-4 * s);
    let a6 = &p.a6 * 2f64.powi(-6 * s);
    let id = DMatrix::<f64>::identity(n, n);
    let b = &B13;
    let u_inner = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9])
        + &a6 * b[7]
        + &a4 * b[5]
        + &a2 * b[3]
        + &id * b[1];
    let u = &a1 * u_inner;
    let v = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8])
        + &a6 * b[6]
        + &a4 * b[4]
        + &a2 * b[2]
        + &id * b[0];
    let mut x = pade_quotient(u, v)?;
    if triangular {
        exact_diagonals(&mut x, a, 2f64.powi(-s));
    }
    for j in (0..s).rev() {
        x = &x * &x;
        if triangular {
            exact_diagonals(&mut x, a, 2f64.powi(-j));
        }
    }
    Ok(x)
}

/// Whether every entry below the diagonal is zero.
fn is_upper_triangular(a: &DMatrix<f64>) -> bool {
    (0..a.ncols()).all(|j| ((j + 1)..a.nrows()).all(|i| a[(i, j)] == 0.0))
}

/// For upper triangular `T`, overwrites the diagonal and first
/// superdiagonal of `X ≈ e^(c T)` by their exact values (Al-Mohy & Higham
/// 2009, Code Fragment 2.1): the squarings otherwise let rounding errors in
/// the diagonal grow, which is visible when diagonal entries differ widely.
fn exact_diagonals(x: &mut DMatrix<f64>, t: &DMatrix<f64>, c: f64) {
    let n = t.nrows();
    for i in 0..n {
        x[(i, i)] = (c * t[(i, i)]).exp();
    }
    for i in 0..n.saturating_sub(1) {
        let (l1, l2) = (c * t[(i, i)], c * t[(i + 1, i + 1)]);
        let t12 = c * t[(i, i + 1)];
        // t12 (e^l2 - e^l1) / (l2 - l1) without cancellation:
        // t12 e^((l1+l2)/2) sinh((l2-l1)/2) / ((l2-l1)/2).
        let half_gap = 0.5 * (l2 - l1);
        let sinhc = if half_gap.abs() < 1e-8 {
            1.0 + half_gap * half_gap / 6.0
        } else {
            half_gap.sinh() / half_gap
        };
        let value = t12 * (0.5 * (l1 + l2)).exp() * sinhc;
        // Far apart eigenvalues overflow sinh; the difference form is then exact enough.
        x[(i, i + 1)] = if value.is_finite() {
            value
        } else {
            t12 * (l2.exp() - l1.exp()) / (l2 - l1)
        };
    }
}

/// `r_m = (V - U)^-1 (V + U)`.
fn pade_quotient(u: DMatrix<f64>, v: DMatrix<f64>) -> Result<DMatrix<f64>> {
    let numerator = &v + &u;
    let denominator = v - u;
    denominator.lu().solve(&numerator).ok_or(Error::Singular {
        what: "Padé denominator",
    })
}

/// `ℓ(A, m) = max(⌈log2(α / u) / 2m⌉, 0)` with
/// `α = |c_{2m+1}| ‖ |A|^{2m+1} ‖₁ / ‖A‖₁`: the extra squarings needed so
/// that the truncation error of the degree-`m` approximant is below unit
/// roundoff relative to `‖A‖`.
fn ell(a: &DMatrix<f64>, norm_a: f64, m: u32) -> u32 {
    if norm_a == 0.0 {
        return 0;
    }
    let abs_a = a.abs();
    // ‖|A|^k‖₁ of a non-negative matrix is the largest entry of 1ᵀ |A|^k.
    let mut row = nalgebra::RowDVector::<f64>::from_element(a.ncols(), 1.0);
    for _ in 0..(2 * m + 1) {
        row = &row * &abs_a;
    }
    let power_norm = row.max();
    let alpha = pade_error_coefficient(m) * power_norm / norm_a;
    if alpha <= 0.0 || !alpha.is_finite() {
        return 0;
    }
    let l = ((alpha / UNIT_ROUNDOFF).log2() / f64::from(2 * m)).ceil();
    if l > 0.0 { l as u32 } else { 0 }
}

/// `c_{2m+1} = (m!)² / ((2m)! (2m+1)!)`, the leading coefficient of the
/// error `e^x - r_m(x)`.
fn pade_error_coefficient(m: u32) -> f64 {
    let factorial = |k: u32| (1..=k).map(f64::from).product::<f64>();
    factorial(m).powi(2) / (factorial(2 * m) * factorial(2 * m + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_coefficient_of_degree_3_is_one_over_100800() {
        // (3!)^2 / (6! 7!) = 36 / 3_628_800
        assert!((pade_error_coefficient(3) - 36.0 / 3_628_800.0).abs() < 1e-20);
    }

    #[test]
    fn tiny_matrix_uses_degree_3_and_is_first_order_exact() -> Result<()> {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1e-20, -3e-20, 2e-20]);
        let e = expm(&a)?;
        let expected = DMatrix::<f64>::identity(2, 2) + &a;
        assert!((e - expected).amax() < 1e-35);
        Ok(())
    }

    #[test]
    fn ell_is_zero_for_a_normal_matrix_and_positive_for_a_very_non_normal_one() {
        let normal = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        assert_eq!(ell(&normal, norm1(&normal), 13), 0);
        let skewed = DMatrix::from_row_slice(2, 2, &[-1.0, 1e8, 0.0, -1.0]);
        assert!(ell(&skewed, norm1(&skewed), 3) > 0);
    }
}
