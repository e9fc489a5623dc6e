//! A Lyapunov certificate of discrete closed-loop stability, in place of the
//! eigenvalues.
//!
//! If `P` is symmetric positive definite and `D = P - Ac' P Ac` is positive
//! definite, every eigenvalue of `Ac` lies inside the unit circle: for
//! `Ac v = l v`, `v* D v = (1 - |l|^2) v* P v`, so
//! `1 - |l|^2 >= lambda_min(D) / lambda_max(P)`. For the DARE the solution
//! itself is such a `P`: `X - Ac' X Ac = [I; -K]' [Q S; S' R] [I; -K]`, which
//! is positive definite whenever `Q - S R^-1 S'` is (the usual `Q = I` for
//! one). Two Cholesky factorizations and two products (about `2.7 n^3`)
//! replace the Hessenberg reduction and QR iteration of the eigenvalues
//! (about `10 n^3` and much slower code); a semidefinite weight, a badly
//! conditioned `X` or a pole near the circle make the test fail, and the
//! caller falls back to the eigenvalues.

use nalgebra::DMatrix;

use crate::check::all_finite;
use crate::linalg::{frobenius, symmetrize};

/// Whether `P` (symmetric) proves that every eigenvalue of `ac` has modulus
/// below `1 - margin`, rounding errors included.
///
/// `D = P - Ac' P Ac` is formed in floating point with an error below
/// `(2n + 4) eps (1 + |Ac|^2) |P|` (Frobenius norms; `gamma_2n` of the two
/// products), and a Cholesky factorization of `M - s I` that completes
/// proves `lambda_min(M) >= s - 2 (n + 1)^2 eps |M|` (its backward error,
/// Demmel's bound `n gamma_{n+1}`). `P` and `D` are tested with the shifts
/// that make both lower bounds positive, the one of `D` at least
/// `2.5 margin |P|`, which gives `|l|^2 <= 1 - 2.5 margin` and so
/// `|l| < 1 - margin`. `false` means only "not proved".
pub(super) fn proves_stable(ac: &DMatrix<f64>, p: &DMatrix<f64>, margin: f64) -> bool {
    let n = ac.nrows();
    if n == 0 || p.shape() != (n, n) || !all_finite(ac) || !all_finite(p) {
        return false;
    }
    let eps = f64::EPSILON;
    let p_norm = frobenius(p);
    let ac_norm = frobenius(ac);
    // the bounds below square these norms
    if !(p_norm > 0.0 && p_norm < 1e150 && ac_norm < 1e75) {
        return false;
    }
    let cholesky_error = |m_norm: f64| 2.0 * ((n + 1) * (n + 1)) as f64 * eps * m_norm;
    // the Lyapunov argument needs `P` exactly symmetric
    let mut p = p.clone();
    symmetrize(&mut p);
    let mut shifted_p = p.clone();
    let p_shift = 2.0 * cholesky_error(p_norm);
    for i in 0..n {
        shifted_p[(i, i)] -= p_shift;
    }
    if shifted_p.cholesky().is_none() {
        return false;
    }
    let mut d = &p - ac.transpose() * (&p * ac);
    symmetrize(&mut d);
    let product_error = (2 * n + 4) as f64 * eps * (1.0 + ac_norm * ac_norm) * p_norm;
    let d_norm = frobenius(&d);
    let d_shift = 2.5 * margin * p_norm + product_error + 2.0 * cholesky_error(d_norm);
    if !d_shift.is_finite() {
        return false;
    }
    for i in 0..n {
        d[(i, i)] -= d_shift;
    }
    d.cholesky().is_some()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{Order, eigenvalues, spectral_radius};

    fn rotation(r: f64, angle: f64) -> DMatrix<f64> {
        let (s, c) = angle.sin_cos();
        DMatrix::from_row_slice(2, 2, &[r * c, -r * s, r * s, r * c])
    }

    #[test]
    fn identity_proves_a_contraction() {
        let p = DMatrix::identity(2, 2);
        assert!(proves_stable(&rotation(0.9, 0.3), &p, 1e-13));
    }

    #[test]
    fn nothing_proves_a_pole_on_or_outside_the_circle() {
        let p = DMatrix::identity(2, 2);
        assert!(!proves_stable(&rotation(1.0, 0.3), &p, 1e-13));
        assert!(!proves_stable(&rotation(1.1, 0.3), &p, 1e-13));
        // a pole inside the circle but within the margin is not proved either
        assert!(!proves_stable(&rotation(1.0 - 1e-14, 0.3), &p, 1e-13));
    }

    #[test]
    fn indefinite_or_wrong_candidates_prove_nothing() {
        let ac = rotation(0.5, 0.3);
        let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        assert!(!proves_stable(&ac, &indefinite, 1e-13));
        assert!(!proves_stable(&ac, &DMatrix::zeros(2, 2), 1e-13));
        assert!(!proves_stable(&ac, &DMatrix::identity(3, 3), 1e-13));
        // a stable but strongly non-normal matrix is not a contraction in I
        let shear = DMatrix::from_row_slice(2, 2, &[0.5, 10.0, 0.0, 0.5]);
        assert!(!proves_stable(&shear, &DMatrix::identity(2, 2), 1e-13));
    }

    #[test]
    fn dare_solutions_prove_what_the_eigenvalues_show() {
        // random closed loops A - B K of DAREs with Q = I: the certificate
        // holds exactly when the eigenvalues are inside the circle
        let mut rng = crate::linalg::test_uniform(17);
        for n in [2, 5, 12] {
            for _ in 0..10 {
                let a = DMatrix::from_fn(n, n, |_, _| 1.5 * rng() / (n as f64).sqrt());
                let b = DMatrix::from_fn(n, 1, |_, _| rng());
                let q = DMatrix::identity(n, n);
                let r = DMatrix::identity(1, 1);
                let sol = super::super::dare(&a, &b, &q, &r).expect("stabilizable");
                let ac = &a - &b * sol.gain();
                assert!(proves_stable(&ac, sol.x(), 1e-13));
                let poles = eigenvalues(&ac, Order::DecreasingModulus).expect("eig");
                assert!(spectral_radius(&poles) < 1.0);
                // the poles left to the first request are those of A - B K
                assert_eq!(sol.closed_loop_poles(), poles.as_slice());
                // the open loop is not certified by X when it is unstable
                let open =
                    spectral_radius(&eigenvalues(&a, Order::DecreasingModulus).expect("eig"));
                if open >= 1.0 {
                    assert!(!proves_stable(&a, sol.x(), 1e-13));
                }
            }
        }
    }
}
