//! Stability of a discrete-time state matrix, decided by a Lyapunov
//! certificate computed in `const fn`.

use nalgebra::SMatrix;

use crate::mat::{self, Cols, identity, ldlt_min_pivot, mul, norm1, symmetrize, tmul};

/// Doublings of the squared Smith iteration: `2^64` terms of the series.
const MAX_DOUBLINGS: u32 = 64;

/// Whether every eigenvalue of `A` lies strictly inside the unit circle,
/// decided in `const fn` (so `const _: () = assert!(is_stable_discrete(&A));`
/// makes an unstable design a compile error).
///
/// What it decides, exactly: it computes `P = sum_k (A')^k A^k`, the
/// solution of the Stein equation `A' P A - P = -I`, by squared Smith
/// iterations (`P <- P + A_j' P A_j`, `A_j <- A_j^2`, at most 64 doublings,
/// stopped once `‖A_j‖₁ <= 1e-8`, when the remaining tail is below
/// `1e-16 ‖P‖`), then answers `true` only if
///
/// * the iteration stopped, with every iterate finite;
/// * `P` and `S = P - A' P A` are positive definite with margin: the
///   pivots of their `L D L'` factorizations are all at least `1/2`
///   (exactly, `P >= I` and `S = I - tail`);
/// * the rounding error of forming `S`, bounded by
///   `(2 N + 4) eps ‖ |P| + |A'| |P| |A| ‖₁`, is at most `1/4`.
///
/// Then `P > 0` and `P - A' P A > 0` hold up to rounding of the stated
/// margin, a Lyapunov certificate of `ρ(A) < 1`. Since
/// `‖P‖ >= 1 / (1 - ρ(A)²)`, the last condition makes it answer `false`
/// for every spectral radius above about `1 - 4 (2 N + 4) eps`
/// (`1 - 1.2e-14` for 5 states; further from the circle where `A` is far
/// from normal): a pole within rounding of the circle counts as unstable. It also answers `false` when `A` holds a
/// value that is not finite, and for a stable but strongly non-normal `A`
/// whose `‖P‖₁` exceeds the bound. A `0 x 0` matrix is stable.
///
/// # Examples
///
/// ```
/// use lumped_fixed::is_stable_discrete;
/// use nalgebra::SMatrix;
///
/// const STABLE: SMatrix<f64, 2, 2> = SMatrix::<f64, 2, 2>::new(0.9992, 1.0, 0.0, 0.5);
/// const _: () = assert!(is_stable_discrete(&STABLE));
/// // a pole on the circle, and one just outside it
/// assert!(!is_stable_discrete(&SMatrix::<f64, 2, 2>::new(1.0, 0.0, 0.0, 0.5)));
/// assert!(!is_stable_discrete(&SMatrix::<f64, 1, 1>::new(-1.000001)));
/// // within 1e-9 of the circle is still decided
/// assert!(is_stable_discrete(&SMatrix::<f64, 1, 1>::new(1.0 - 1e-9)));
/// ```
pub const fn is_stable_discrete<const N: usize>(a: &SMatrix<f64, N, N>) -> bool {
    let a = &a.data.0;
    if !mat::all_finite(a) {
        return false;
    }
    if N == 0 {
        return true;
    }
    let Some(p) = stein_identity(a) else {
        return false;
    };
    let s = symmetrize(&mat::sub(&p, &tmul(a, &mul(&p, a))));
    // rounding of P - A' P A: at most gamma (|P| + |A'| |P| |A|) entrywise
    let (abs_a, abs_p) = (mat::abs(a), mat::abs(&p));
    let magnitude = mat::add(&abs_p, &tmul(&abs_a, &mul(&abs_p, &abs_a)));
    let bound = (2 * N + 4) as f64 * f64::EPSILON * norm1(&magnitude);
    bound <= 0.25 && ldlt_min_pivot(&p) >= 0.5 && ldlt_min_pivot(&s) >= 0.5
}

/// `P = sum_k (A')^k A^k` by squared Smith iterations; `None` when an
/// iterate is not finite or `A^(2^j)` has not fallen below `1e-8` after
/// [`MAX_DOUBLINGS`] doublings.
pub(crate) const fn stein_identity<const N: usize>(a: &Cols<N, N>) -> Option<Cols<N, N>> {
    let mut p = identity::<N>();
    let mut ak = *a;
    let mut j = 0;
    while j < MAX_DOUBLINGS {
        p = symmetrize(&mat::add(&p, &tmul(&ak, &mul(&p, &ak))));
        ak = mul(&ak, &ak);
        if !(mat::all_finite(&p) && mat::all_finite(&ak)) {
            return None;
        }
        if norm1(&ak) <= 1e-8 {
            return Some(p);
        }
        j += 1;
    }
    None
}
