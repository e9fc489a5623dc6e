use std::f64::consts::PI;

use nalgebra::{DMatrix, SymmetricEigen};

use super::*;
use crate::linalg::test_uniform;

fn dense(t: &Tridiagonal) -> DMatrix<f64> {
    let n = t.diagonal.len();
    DMatrix::from_fn(n, n, |i, j| match i.abs_diff(j) {
        0 => t.diagonal[i],
        1 => t.off[i.min(j)],
        _ => 0.0,
    })
}

/// `(‖T Z - Z diag(lambda)‖_max, ‖Z' Z - I‖_max)`, the second over the
/// pairs of columns at most 16 apart (where close eigenvalues are) and
/// every eleventh column against all (`O(n^2)`, for unoptimized tests).
fn errors(t: &Tridiagonal, d: &SymmetricDecomposition) -> (f64, f64) {
    let n = t.diagonal.len();
    let z = &d.vectors;
    let mut residual = 0.0_f64;
    for j in 0..n {
        for i in 0..n {
            let mut r = (t.diagonal[i] - d.values[j]) * z[(i, j)];
            if i > 0 {
                r += t.off[i - 1] * z[(i - 1, j)];
            }
            if i + 1 < n {
                r += t.off[i] * z[(i + 1, j)];
            }
            residual = residual.max(r.abs());
        }
    }
    let mut gram = 0.0_f64;
    for j in 0..n {
        for l in j..n {
            if l - j <= 16 || j % 11 == 0 {
                let dot = z.column(j).dot(&z.column(l));
                let expected = if j == l { 1.0 } else { 0.0 };
                gram = gram.max((dot - expected).abs());
            }
        }
    }
    (residual, gram)
}

fn chain(n: usize) -> Tridiagonal {
    let mut diagonal = vec![2.0; n];
    diagonal[n - 1] = 1.0;
    Tridiagonal {
        diagonal,
        off: vec![-1.0; n - 1],
    }
}

#[test]
fn fixed_free_chain_matches_the_analytic_frequencies() {
    for n in [1, 2, 10, 100, 1000] {
        let t = chain(n);
        let d = decompose(t.clone()).expect("a chain is well separated");
        let mut worst = 0.0_f64;
        for (j, &lambda) in d.values.iter().enumerate() {
            let theta = (2 * j + 1) as f64 * PI / (2.0 * (2 * n + 1) as f64);
            let exact = 4.0 * theta.sin().powi(2);
            worst = worst.max((lambda - exact).abs() / exact);
        }
        // 3.5e-11 at n = 1000 (the dense QR path: 1.4e-11 against SciPy)
        assert!(
            worst < 1e-10,
            "n = {n}: relative eigenvalue error {worst:e}"
        );
        let (residual, gram) = errors(&t, &d);
        assert!(residual < 1e-13, "n = {n}: residual {residual:e}");
        assert!(gram < 1e-14 * n as f64, "n = {n}: orthogonality {gram:e}");
    }
}

#[test]
fn random_tridiagonal_matrices_agree_with_the_dense_solver() {
    for (seed, n) in [(1, 7), (2, 40), (3, 150), (4, 300)] {
        let mut next = test_uniform(seed);
        let t = Tridiagonal {
            diagonal: (0..n).map(|_| 10.0 * next()).collect(),
            off: (1..n).map(|_| next()).collect(),
        };
        let d = decompose(t.clone()).expect("random spectra are separated");
        let reference = SymmetricEigen::new(dense(&t));
        let mut exact: Vec<f64> = reference.eigenvalues.iter().copied().collect();
        exact.sort_by(f64::total_cmp);
        for (lambda, exact) in d.values.iter().zip(&exact) {
            assert!(
                (lambda - exact).abs() < 1e-13 * 10.0,
                "{lambda} against {exact}"
            );
        }
        let (residual, gram) = errors(&t, &d);
        assert!(residual < 1e-13, "n = {n}: residual {residual:e}");
        assert!(gram < 1e-14 * n as f64, "n = {n}: orthogonality {gram:e}");
    }
}

#[test]
fn wilkinson_pairs_of_nearly_equal_eigenvalues_stay_orthogonal() {
    // W21+: its largest eigenvalues come in pairs agreeing to 1e-14 and more
    let m = 10;
    let t = Tridiagonal {
        diagonal: (0..=2 * m).map(|i| (i as f64 - m as f64).abs()).collect(),
        off: vec![1.0; 2 * m],
    };
    let d = decompose(t.clone()).expect("clusters of two are cheap");
    let mut values: Vec<f64> = d.values.iter().copied().collect();
    values.sort_by(f64::total_cmp);
    // the top pair of W21+ (Wilkinson, The Algebraic Eigenvalue Problem)
    assert!((values[20] - 10.746_194_182_903_393).abs() < 1e-12);
    assert!((values[19] - 10.746_194_182_903_322).abs() < 1e-12);
    let (residual, gram) = errors(&t, &d);
    assert!(residual < 1e-13, "residual {residual:e}");
    assert!(gram < 1e-14 * 21.0, "orthogonality {gram:e}");
}

#[test]
fn negligible_couplings_split_the_matrix_into_blocks() {
    // a diagonal matrix, and a chain cut in two by an exact zero
    let diagonal = Tridiagonal {
        diagonal: vec![3.0, 1.0, 2.0],
        off: vec![0.0, 1e-300],
    };
    let d = decompose(diagonal.clone()).expect("blocks of one");
    assert_eq!(d.values.as_slice(), &[3.0, 1.0, 2.0]);
    assert_eq!(d.vectors, DMatrix::identity(3, 3));
    let mut cut = chain(6);
    cut.off[2] = 0.0;
    let d = decompose(cut.clone()).expect("two chains");
    let (residual, gram) = errors(&cut, &d);
    assert!(residual < 1e-14 && gram < 1e-14);
}

#[test]
fn one_large_cluster_is_left_to_the_dense_path() {
    // weak couplings: all 200 eigenvalues within 1e-3 |T| of each other,
    // whose re-orthogonalization would cost O(n^3)
    let n = 200;
    let mut next = test_uniform(9);
    let t = Tridiagonal {
        diagonal: (0..n).map(|_| 1.0 + 1e-5 * next()).collect(),
        off: (1..n).map(|_| 1e-5 * next()).collect(),
    };
    assert!(decompose(t).is_none());
}

#[test]
fn only_matrices_without_entries_outside_the_band_are_detected() {
    let t = chain(4);
    let a = dense(&t);
    assert_eq!(Tridiagonal::detect(&a), Some(t));
    let mut b = a.clone();
    b[(3, 0)] = 1e-300;
    b[(0, 3)] = 1e-300;
    assert_eq!(Tridiagonal::detect(&b), None);
    assert_eq!(
        Tridiagonal::detect(&DMatrix::from_element(1, 1, 5.0)),
        Some(Tridiagonal {
            diagonal: vec![5.0],
            off: vec![]
        })
    );
}
