//! Discrete algebraic Riccati equation by the structure-preserving doubling
//! algorithm (Chu, Fan, Lin, Wang 2004), fixed size:
//!
//! ```text
//! X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q
//! A_{k+1} = A_k (I + G_k H_k)^-1 A_k
//! G_{k+1} = G_k + A_k (I + G_k H_k)^-1 G_k A_k'
//! H_{k+1} = H_k + A_k' H_k (I + G_k H_k)^-1 A_k,   H_k -> X
//! ```

use nalgebra::SMatrix;

/// State matrix of the augmented seat (5 states).
pub type M5 = SMatrix<f64, 5, 5>;
/// Input column of the augmented seat (one input).
pub type B5 = SMatrix<f64, 5, 1>;

/// Stabilizing solution `X` and the gain `K = (R + B'XB)^-1 B'XA` (`u = -K x`)
/// for five states and one input with weight `r > 0`.
pub fn dlqr(a: &M5, b: &B5, q: &M5, r: f64) -> Option<(M5, SMatrix<f64, 1, 5>)> {
    let id = M5::identity();
    let mut ak = *a;
    let mut gk = b * b.transpose() / r;
    let mut hk = *q;
    for _ in 0..64 {
        let w = (id + gk * hk).lu();
        let wa = w.solve(&ak)?;
        let wg = w.solve(&gk)?;
        let h_next = hk + ak.transpose() * hk * wa;
        let g_next = gk + ak * wg * ak.transpose();
        ak *= wa;
        let change = (h_next - hk).norm();
        hk = (h_next + h_next.transpose()) * 0.5;
        gk = (g_next + g_next.transpose()) * 0.5;
        if change <= 1e-15 * hk.norm() {
            break;
        }
    }
    let btx = b.transpose() * hk;
    let k = btx * a / (r + (btx * b)[(0, 0)]);
    Some((hk, k))
}
