//! W1 at fixed size: the 9-DoF vehicle-crew matrices, undamped modes by
//! Cholesky of M and a symmetric eigensolver, damped modes from the
//! eigenvalues of the 18-state first-order matrix.

use nalgebra::{Complex, SMatrix, SVector};

use crate::common::vehicle::*;

/// 9 x 9 matrices.
pub type M9 = SMatrix<f64, 9, 9>;

/// Undamped and damped modes of the vehicle-crew model.
#[derive(Debug, Clone)]
pub struct Modal {
    /// Natural frequencies (Hz), ascending.
    pub undamped_hz: SVector<f64, 9>,
    /// Mass-normalized mode shapes, one column per frequency.
    pub shapes: M9,
    /// Eigenvalues of the first-order matrix.
    pub eigenvalues: SVector<Complex<f64>, 18>,
}

/// `M, C, K` from the topology (coordinates `[y1..y5, y, theta, ywr, ywf]`).
pub fn matrices() -> (M9, M9, M9) {
    let mut m = M9::zeros();
    for (i, mi) in M.iter().enumerate() {
        m[(i, i)] = *mi;
    }
    m[(5, 5)] = M6;
    m[(6, 6)] = IY;
    m[(7, 7)] = MW;
    m[(8, 8)] = MW;
    let mut k = M9::zeros();
    let mut c = M9::zeros();
    let mut element = |kk: f64, cc: f64, g: &[(usize, f64)]| {
        for &(i, gi) in g {
            for &(j, gj) in g {
                k[(i, j)] += kk * gi * gj;
                c[(i, j)] += cc * gi * gj;
            }
        }
    };
    for i in 0..4 {
        element(K[i], C[i], &[(i, 1.0), (i + 1, -1.0)]);
    }
    element(K[4], C[4], &[(4, 1.0), (5, -1.0), (6, -XP)]);
    element(KSUSP, CSUSP, &[(5, 1.0), (6, L1), (7, -1.0)]);
    element(KSUSP, CSUSP, &[(5, 1.0), (6, -L2), (8, -1.0)]);
    element(KW, CW, &[(7, 1.0)]);
    element(KW, CW, &[(8, 1.0)]);
    (m, c, k)
}

/// The matrices and both modal analyses.
pub fn w1() -> Option<Modal> {
    let (m, c, k) = matrices();
    let chol = m.cholesky()?;
    let l_inv = chol.l().solve_lower_triangular(&M9::identity())?;
    let kt = l_inv * k * l_inv.transpose();
    let eig = kt.symmetric_eigen();
    // ascending order; sorting a stack array of 9 indices allocates nothing
    let mut order = [0usize, 1, 2, 3, 4, 5, 6, 7, 8];
    order.sort_unstable_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let vecs = l_inv.transpose() * eig.eigenvectors;
    let undamped_hz = SVector::<f64, 9>::from_fn(|i, _| {
        eig.eigenvalues[order[i]].max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
    });
    let shapes = M9::from_fn(|i, j| vecs[(i, order[j])]);
    let minv_k = chol.solve(&k);
    let minv_c = chol.solve(&c);
    let a = SMatrix::<f64, 18, 18>::from_fn(|i, j| match (i < 9, j < 9) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - 9 == i)),
        (false, true) => -minv_k[(i - 9, j)],
        (false, false) => -minv_c[(i - 9, j - 9)],
    });
    Some(Modal {
        undamped_hz,
        shapes,
        eigenvalues: a.complex_eigenvalues(),
    })
}
