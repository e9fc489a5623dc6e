//! The discrete LQR gain in `const fn`: the Riccati equation by
//! structure-preserving doubling, with a residual and a stability check.

use nalgebra::SMatrix;

use crate::mat::{
    self, Cols, identity, ldlt_min_pivot, mat, mul, norm1, solve, symmetrize, tmul, transpose,
};
use crate::stable::is_stable_discrete;

/// Doublings allowed before the iteration counts as divergent: at the
/// quadratic rate a closed-loop pole at `1 - 1e-12` needs about 45.
const MAX_DOUBLINGS: u32 = 80;

/// Largest relative residual of the Riccati equation accepted (see [`dlqr`]).
pub const DARE_RESIDUAL_LIMIT: f64 = 1e-8;

/// The gain `K` of the discrete LQR `u[k] = -K x[k]` minimizing
/// `sum x' Q x + u' R u` subject to `x[k+1] = A x[k] + B u[k]`, as a
/// `const fn` on fixed-size matrices: `K = (R + B' X B)^-1 B' X A` with `X`
/// the stabilizing solution of the DARE
/// `X = A' X A - A' X B (R + B' X B)^-1 B' X A + Q`.
///
/// `X` comes from the structure-preserving doubling of Chu, Fan, Lin and
/// Wang (2004), the iteration the run-time `lumped_model::control::dlqr`
/// starts from: with `G = B R^-1 B'`, `W = I + G H`,
/// `A <- A W^-1 A`, `G <- G + A W^-1 G A'`, `H <- H + A' H W^-1 A`,
/// `H_0 = Q`, `H` tends to `X` quadratically. It stops once `‖A_k‖₁` has
/// fallen below `1e-8 ‖A‖₁` (the error left in `H` is about the square of
/// that ratio) and the change of `H` is below `1e-14 ‖H‖₁` or no longer
/// falls. Up to two Newton steps follow (Hewer's iteration as a defect
/// correction: `E - Ac' E Ac = res(X)`, `Ac = A - B K`, each solved by
/// squared Smith iterations), kept while they lower the residual; they
/// recover the digits the doubling loses when `I + G H` is ill-conditioned
/// (`Q = 1e8 I`). The result is then checked: the relative residual
/// `‖res‖₁ / (‖Q‖₁ + ‖A' X A‖₁ + ‖X‖₁)` must be at most
/// [`DARE_RESIDUAL_LIMIT`] and `A - B K` must pass [`is_stable_discrete`].
///
/// `Q` should be symmetric positive semidefinite (it is symmetrized; an
/// indefinite `Q` is not rejected as such but the checks above catch a
/// solution that is not stabilizing), and it must weight every unstable
/// mode: doubling from `H_0 = Q` stays at a solution that leaves an
/// unweighted unstable mode alone (with `Q = 0`, at `X = 0`), and this
/// function then panics where the run-time `dlqr`, which restarts Newton's
/// method from a regularized problem, finds the stabilizing solution.
/// Nor does it shift the equation when `R` is badly conditioned, as the
/// run-time solver does: with `Q = diag(1e-8, 1, 1e8)` and
/// `R = diag(1e8, 1e-8)` the doubling loses every digit and the checks
/// reject the result.
///
/// # Panics
///
/// With a message saying why, when a matrix holds a value that is not
/// finite, when `R` is not positive definite, when the doubling breaks down
/// or overflows or does not converge in 80 doublings (there is no
/// stabilizing solution: `(A, B)` not stabilizable, or a mode on the unit
/// circle that `Q` does not see), when the residual check fails, or when
/// `A - B K` is not stable. In a `const` item that is a compile error.
///
/// # Examples
///
/// ```
/// use lumped_fixed::dlqr;
/// use nalgebra::SMatrix;
///
/// // scalar: x[k+1] = x + u, Q = R = 1: X = (1 + sqrt 5) / 2, K = X / (1 + X)
/// const K: SMatrix<f64, 1, 1> = dlqr(
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(1.0),
/// );
/// let x = (1.0 + 5f64.sqrt()) / 2.0;
/// assert!((K[(0, 0)] - x / (1.0 + x)).abs() < 1e-15);
/// ```
///
/// An unstabilizable pair does not compile:
///
/// ```compile_fail
/// use lumped_fixed::dlqr;
/// use nalgebra::SMatrix;
///
/// // the unstable mode 2 is not reached by u
/// const K: SMatrix<f64, 1, 2> = dlqr(
///     &SMatrix::<f64, 2, 2>::new(2.0, 0.0, 0.0, 0.5),
///     &SMatrix::<f64, 2, 1>::new(0.0, 1.0),
/// &SMatrix::<f64, 2, 2>::new(1.0, 0.0, 0.0, 1.0),
///     &SMatrix::<f64, 1, 1>::new(1.0),
/// );
/// ```
pub const fn dlqr<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    q: &SMatrix<f64, N, N>,
    r: &SMatrix<f64, M, M>,
) -> SMatrix<f64, M, N> {
    let (a, b) = (&a.data.0, &b.data.0);
    let q = symmetrize(&q.data.0);
    let r = symmetrize(&r.data.0);
    if !(mat::all_finite(a) && mat::all_finite(b) && mat::all_finite(&q) && mat::all_finite(&r)) {
        panic!("dlqr: A, B, Q or R holds a value that is not finite");
    }
    if M > 0 && ldlt_min_pivot(&r) <= 0.0 {
        panic!("dlqr: R is not positive definite");
    }
    let mut x = riccati(a, b, &q, &r);
    let mut k = gain(a, b, &r, &x);
    let mut res = residual(a, b, &q, &x, &k);
    // Newton (Hewer) steps as defect corrections: E - Ac' E Ac = res(X),
    // Ac = A - B K; kept while they lower the residual
    let mut step = 0;
    while step < NEWTON_STEPS {
        let closed = mat::sub(a, &mul(b, &k));
        let Some(e) = stein(&closed, &res.0) else {
            break;
        };
        let x_next = symmetrize(&mat::add(&x, &e));
        let k_next = gain(a, b, &r, &x_next);
        let res_next = residual(a, b, &q, &x_next, &k_next);
        let (now, next) = (norm1(&res.0), norm1(&res_next.0));
        if next.is_nan() || next >= now {
            break;
        }
        (x, k, res) = (x_next, k_next, res_next);
        step += 1;
    }
    let (res, scale) = res;
    let residual = norm1(&res);
    if residual.is_nan() || residual > DARE_RESIDUAL_LIMIT * scale {
        panic!("dlqr: the Riccati residual check failed (no accurate stabilizing solution)");
    }
    let closed = mat::sub(a, &mul(b, &k));
    if !is_stable_discrete(&mat(closed)) {
        panic!("dlqr: no stabilizing solution: A - B K is not stable");
    }
    mat(k)
}

/// Newton steps after the doubling, at most.
const NEWTON_STEPS: u32 = 6;

/// `K = (R + B' X B)^-1 B' X A`.
const fn gain<const N: usize, const M: usize>(
    a: &Cols<N, N>,
    b: &Cols<N, M>,
    r: &Cols<M, M>,
    x: &Cols<N, N>,
) -> Cols<M, N> {
    let bt_x = tmul(b, x);
    let s = mat::add(r, &mul(&bt_x, b));
    let Some(k) = solve(&s, &mul(&bt_x, a)) else {
        panic!("dlqr: R + B' X B is singular");
    };
    k
}

/// The residual `Q + A' X A - X - (A' X B) K` and the scale it is judged
/// by, `‖Q‖₁ + ‖A' X A‖₁ + ‖X‖₁`.
const fn residual<const N: usize, const M: usize>(
    a: &Cols<N, N>,
    b: &Cols<N, M>,
    q: &Cols<N, N>,
    x: &Cols<N, N>,
    k: &Cols<M, N>,
) -> (Cols<N, N>, f64) {
    let atxa = tmul(a, &mul(x, a));
    let atxb = tmul(a, &mul(x, b));
    let res = symmetrize(&mat::add(&mat::sub(&mat::sub(&atxa, x), &mul(&atxb, k)), q));
    (res, norm1(q) + norm1(&atxa) + norm1(x))
}

/// `E = sum_k (Ac')^k F Ac^k`, the solution of `E - Ac' E Ac = F`, by
/// squared Smith iterations; `None` unless `Ac^(2^j)` falls below `1e-8`
/// within 64 doublings with finite iterates.
const fn stein<const N: usize>(ac: &Cols<N, N>, f: &Cols<N, N>) -> Option<Cols<N, N>> {
    let mut e = *f;
    let mut ak = *ac;
    let mut j = 0;
    while j < 64 {
        e = symmetrize(&mat::add(&e, &tmul(&ak, &mul(&e, &ak))));
        ak = mul(&ak, &ak);
        if !(mat::all_finite(&e) && mat::all_finite(&ak)) {
            return None;
        }
        if norm1(&ak) <= 1e-8 {
            return Some(e);
        }
        j += 1;
    }
    None
}

/// The doubling iteration for `X` (see [`dlqr`]).
const fn riccati<const N: usize, const M: usize>(
    a: &Cols<N, N>,
    b: &Cols<N, M>,
    q: &Cols<N, N>,
    r: &Cols<M, M>,
) -> Cols<N, N> {
    let Some(rinv_bt) = solve(r, &transpose(b)) else {
        panic!("dlqr: R is singular");
    };
    let mut g = symmetrize(&mul(b, &rinv_bt));
    let mut h = *q;
    let mut ak = *a;
    let a0 = norm1(a);
    let mut before = f64::INFINITY;
    let mut j = 0;
    while j < MAX_DOUBLINGS {
        let w = mat::add(&identity::<N>(), &mul(&g, &h));
        let (Some(v1), Some(v2)) = (solve(&w, &ak), solve(&w, &g)) else {
            panic!("dlqr: the doubling broke down (I + G H singular): no stabilizing solution");
        };
        let h_next = symmetrize(&mat::add(&h, &tmul(&ak, &mul(&h, &v1))));
        let g_next = symmetrize(&mat::add(&g, &mul(&mul(&ak, &v2), &transpose(&ak))));
        let a_next = mul(&ak, &v1);
        if !(mat::all_finite(&h_next) && mat::all_finite(&g_next) && mat::all_finite(&a_next)) {
            panic!("dlqr: the doubling overflowed: no stabilizing solution");
        }
        let change = norm1(&mat::sub(&h_next, &h));
        let size = norm1(&h_next);
        h = h_next;
        g = g_next;
        ak = a_next;
        let an = norm1(&ak);
        if an == 0.0 {
            return h;
        }
        if an <= 1e-8 * a0 && (change <= 1e-14 * size || change >= before) {
            return h;
        }
        before = change;
        j += 1;
    }
    panic!(
        "dlqr: the doubling did not converge: no stabilizing solution \
         ((A, B) not stabilizable, or a mode on the unit circle unseen by Q)"
    );
}
