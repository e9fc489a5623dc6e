//! Undamped modes of chains (tridiagonal `M^-1/2 K M^-1/2`, solved by the
//! `O(n^2)` tridiagonal path): the analytic fixed-free chain at N = 1000,
//! and random uniform and graded (kilograms to tonnes) chains against the
//! dense path, reached by numbering the same model's coordinates out of
//! chain order (the modes of a renumbered model are the same modes).

use std::f64::consts::PI;

use lumped_model::modal::{self, UndampedModes};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

mod common;
use common::proptest_config;

/// A chain of `masses`, `springs[i]` between mass `i - 1` and mass `i`
/// (`springs[0]` to the wall), and the ground springs `ground`.
fn chain(masses: &[f64], springs: &[f64], ground: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut k = DMatrix::from_diagonal(&DVector::from_column_slice(ground));
    for (i, &s) in springs.iter().enumerate() {
        k[(i, i)] += s;
        if i > 0 {
            k[(i - 1, i - 1)] += s;
            k[(i - 1, i)] -= s;
            k[(i, i - 1)] -= s;
        }
    }
    (
        DMatrix::from_diagonal(&DVector::from_column_slice(masses)),
        k,
    )
}

/// `P' A P` for the permutation that takes the even coordinates first.
fn renumbered(a: &DMatrix<f64>) -> (DMatrix<f64>, Vec<usize>) {
    let n = a.nrows();
    let order: Vec<usize> = (0..n).step_by(2).chain((1..n).step_by(2)).collect();
    (
        DMatrix::from_fn(n, n, |i, j| a[(order[i], order[j])]),
        order,
    )
}

/// `‖phi' M phi - I‖_max` and `‖phi' K phi - diag(omega^2)‖_max / omega_max^2`
/// for a diagonal `M` and tridiagonal `K`, over the pairs of modes at most 16
/// apart (where close frequencies are) and every eleventh mode against all
/// (`O(n^2)`, for unoptimized tests).
fn orthogonality(m: &DMatrix<f64>, k: &DMatrix<f64>, modes: &UndampedModes) -> (f64, f64) {
    let phi = modes.shapes();
    let n = phi.ncols();
    let w2 = modes.angular_frequencies().map(|w| w * w);
    let (mut mass, mut stiffness) = (0.0_f64, 0.0_f64);
    for j in 0..n {
        // K phi_j, from the three diagonals of K
        let k_phi: Vec<f64> = (0..n)
            .map(|i| {
                (i.saturating_sub(1)..(i + 2).min(n))
                    .map(|c| k[(i, c)] * phi[(c, j)])
                    .sum()
            })
            .collect();
        for l in j..n {
            if l - j > 16 && j % 11 != 0 {
                continue;
            }
            let (one, w) = if j == l { (1.0, w2[j]) } else { (0.0, 0.0) };
            let m_dot: f64 = (0..n).map(|i| m[(i, i)] * phi[(i, j)] * phi[(i, l)]).sum();
            let k_dot: f64 = (0..n).map(|i| k_phi[i] * phi[(i, l)]).sum();
            mass = mass.max((m_dot - one).abs());
            stiffness = stiffness.max((k_dot - w).abs());
        }
    }
    (mass, stiffness / w2.max())
}

#[test]
fn fixed_free_chain_of_1000_matches_the_closed_form() {
    // omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2N + 1))), j = 1..N
    let n = 1000;
    let (m, k) = (2.5, 4.0e4);
    let (mm, kk) = chain(&vec![m; n], &vec![k; n], &vec![0.0; n]);
    let modes = modal::undamped(&mm, &kk).unwrap();
    let omega_max = 2.0 * (k / m).sqrt();
    for j in 0..n {
        let expected = omega_max * ((2 * j + 1) as f64 * PI / (2.0 * (2 * n + 1) as f64)).sin();
        let w = modes.angular_frequencies()[j];
        // omega^2 to a few eps of its largest value: 1e-9 relative at the lowest
        assert!(
            (w * w - expected * expected).abs() < 8.0 * f64::EPSILON * omega_max * omega_max,
            "mode {j}: omega = {w}, expected {expected}"
        );
    }
    let (mass, stiffness) = orthogonality(&mm, &kk, &modes);
    assert!(mass < 1e-12 * n as f64, "phi' M phi - I: {mass:e}");
    assert!(stiffness < 1e-13, "phi' K phi: {stiffness:e}");
}

/// Masses from `low` to `low * spread` kg, springs from 1e3 to 1e6 N/m, a
/// ground spring on some masses.
fn random_chain(
    sizes: std::ops::Range<usize>,
    low: f64,
    spread: f64,
) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    sizes.prop_flat_map(move |n| {
        (
            proptest::collection::vec(0.0..1.0_f64, n),
            proptest::collection::vec(3.0..6.0_f64, n),
            proptest::collection::vec(prop_oneof![Just(0.0), 3.0..5.0_f64], n),
        )
            .prop_map(move |(m, k, g)| {
                let masses = m.iter().map(|x| low * spread.powf(*x)).collect();
                let springs = k.iter().map(|x| 10f64.powf(*x)).collect();
                let ground = g
                    .iter()
                    .map(|&x| if x == 0.0 { 0.0 } else { 10f64.powf(x) })
                    .collect();
                (masses, springs, ground)
            })
    })
}

/// The chain's modes agree with those of its renumbered copy (the dense
/// path): frequencies as backward-stable solvers do, shapes M-orthonormal.
fn agree_with_the_dense_path(masses: &[f64], springs: &[f64], ground: &[f64]) {
    let (m, k) = chain(masses, springs, ground);
    let n = masses.len();
    let modes = modal::undamped(&m, &k).unwrap();
    let (pm, order) = renumbered(&m);
    let (pk, _) = renumbered(&k);
    let dense = modal::undamped(&pm, &pk).unwrap();
    let top = dense.angular_frequencies().max().powi(2);
    for (a, b) in modes
        .angular_frequencies()
        .iter()
        .zip(dense.angular_frequencies().iter())
    {
        assert!(
            (a * a - b * b).abs() <= 64.0 * f64::EPSILON * top,
            "omega {a} against {b}"
        );
    }
    let (mass, stiffness) = orthogonality(&m, &k, &modes);
    assert!(mass < 1e-12 * n as f64, "phi' M phi - I: {mass:e}");
    assert!(stiffness < 1e-13 * n as f64, "phi' K phi: {stiffness:e}");
    // well separated modes have the same shapes, coordinate for coordinate
    let w = dense.angular_frequencies();
    for j in 0..n {
        let gap = [j.wrapping_sub(1), j + 1]
            .iter()
            .filter_map(|&i| w.get(i))
            .map(|wi| (wi * wi - w[j] * w[j]).abs())
            .fold(f64::INFINITY, f64::min);
        if gap < 1e-3 * top {
            continue;
        }
        let scale = modes.shapes().column(j).amax();
        let dot: f64 = order
            .iter()
            .enumerate()
            .map(|(p, &i)| modes.shapes()[(i, j)] * dense.shapes()[(p, j)])
            .sum();
        for (p, &i) in order.iter().enumerate() {
            let (a, b) = (
                modes.shapes()[(i, j)],
                dot.signum() * dense.shapes()[(p, j)],
            );
            assert!(
                (a - b).abs() < 1e-8 * scale,
                "mode {j}, coordinate {i}: {a} against {b}"
            );
        }
    }
}

proptest! {
    #![proptest_config(proptest_config(48, 0x7d1a_90a1_u64))]

    #[test]
    fn uniform_chains_agree_with_the_dense_path(
        (masses, springs, ground) in random_chain(2..80, 10.0, 10.0)
    ) {
        agree_with_the_dense_path(&masses, &springs, &ground);
    }
}

proptest! {
    #![proptest_config(proptest_config(12, 0x9a4d_e5c1_u64))]

    #[test]
    fn graded_chains_from_kilograms_to_tonnes_agree_with_the_dense_path(
        (masses, springs, ground) in random_chain(101..160, 1.0, 1e3)
    ) {
        // past the Jacobi path's order: both sides on the QR accuracy
        agree_with_the_dense_path(&masses, &springs, &ground);
    }
}
