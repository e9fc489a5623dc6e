//! Eigenvalues of an unreduced symmetric tridiagonal block by implicit QL
//! with Wilkinson shifts, without eigenvectors: `O(n)` per sweep, about two
//! sweeps per eigenvalue, each eigenvalue with an error of a few
//! `eps ‖T‖` (Golub and Van Loan, *Matrix Computations*, 4th ed., 8.3.5;
//! the sweep as in `tqli`, Press et al., *Numerical Recipes*, 11.3).

/// Sweeps allowed per eigenvalue before the iteration counts as stalled
/// (two or three are the rule; LAPACK allows 30).
const MAX_SWEEPS: usize = 30;

/// The eigenvalues (unordered) of the block with diagonal `diagonal` and
/// off-diagonal `off` (`off[i]` couples `i` and `i + 1`), or `None` if an
/// eigenvalue takes more than [`MAX_SWEEPS`] sweeps.
pub(super) fn eigenvalues(diagonal: &[f64], off: &[f64]) -> Option<Vec<f64>> {
    let n = diagonal.len();
    let mut d = diagonal.to_vec();
    // e[i] couples i and i + 1; e[n - 1] = 0 closes the recurrence
    let mut e = off.to_vec();
    // QL deflates from the top: the smaller end of the diagonal goes there,
    // as LAPACK's dsteqr chooses between QL and QR (the eigenvalues of the
    // reversed matrix are the same), which keeps the small eigenvalues of
    // a chain (2, ..., 2, 1 on the diagonal) to a few ulps of their own
    if n > 1 && d[n - 1].abs() < d[0].abs() {
        d.reverse();
        e.reverse();
    }
    e.push(0.0);
    for l in 0..n {
        let mut sweeps = 0;
        loop {
            let m = (l..n - 1)
                .find(|&m| e[m].abs() <= f64::EPSILON * (d[m].abs() + d[m + 1].abs()))
                .unwrap_or(n - 1);
            if m == l {
                break;
            }
            sweeps += 1;
            if sweeps > MAX_SWEEPS {
                return None;
            }
            sweep(&mut d, &mut e, l, m);
        }
    }
    Some(d)
}

/// One implicit QL sweep on the unreduced rows `l..=m`, shifted by the
/// eigenvalue of the leading 2x2 block closer to `d[l]`. The rotations use
/// libm's `hypot`: `sqrt(f^2 + g^2)` would be faster and costs a factor of
/// four in the small eigenvalues of a chain of 1000 (1.3e-10 relative
/// against 3.5e-11).
fn sweep(d: &mut [f64], e: &mut [f64], l: usize, m: usize) {
    let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
    let mut r = g.hypot(1.0);
    g = d[m] - d[l] + e[l] / (g + r.copysign(g));
    let (mut s, mut c, mut p) = (1.0_f64, 1.0_f64, 0.0_f64);
    for i in (l..m).rev() {
        let f = s * e[i];
        let b = c * e[i];
        r = f.hypot(g);
        e[i + 1] = r;
        if r == 0.0 {
            // the rotation underflowed: the block splits at i + 1
            d[i + 1] -= p;
            e[m] = 0.0;
            return;
        }
        s = f / r;
        c = g / r;
        g = d[i + 1] - p;
        r = (d[i] - g) * s + 2.0 * c * b;
        p = s * r;
        d[i + 1] = g + p;
        g = c * r - b;
    }
    d[l] -= p;
    e[l] = g;
    e[m] = 0.0;
}
