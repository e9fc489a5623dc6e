//! Discrete algebraic Riccati equation: closed forms, the DAREX benchmark
//! collection against scipy (fixtures/ctrl_dare.json, made by
//! fixtures/make_ctrl_fixtures.py), random stabilizable pairs, error variants.

use lumped_model::Error;
use lumped_model::control::{Dare, dare, dare_cross, is_stabilizable};
use nalgebra::DMatrix;
use proptest::prelude::*;
use serde_json::Value;

mod common;
use common::matrix;

fn scalar(v: f64) -> DMatrix<f64> {
    DMatrix::from_element(1, 1, v)
}

/// Stabilizing (larger) root of b^2 x^2 + (r(1 - a^2) - q b^2 + 2abs) x + s^2 - q r = 0,
/// the scalar DARE x = a^2 x - (a b x + s)^2 / (r + b^2 x) + q.
fn scalar_root(a: f64, b: f64, q: f64, r: f64, s: f64) -> f64 {
    let (qa, qb, qc) = (
        b * b,
        r * (1.0 - a * a) - q * b * b + 2.0 * a * b * s,
        s * s - q * r,
    );
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    // the larger root, written without cancellation
    if qb <= 0.0 {
        (-qb + disc) / (2.0 * qa)
    } else {
        2.0 * qc / (-qb - disc)
    }
}

#[test]
fn scalar_dare_matches_closed_form() -> Result<(), Error> {
    for &(a, b, q, r) in &[
        (1.0, 1.0, 1.0, 1.0),
        (2.0, 1.0, 1.0, 1.0),
        (0.5, 2.0, 3.0, 0.1),
        (-1.5, 0.3, 0.01, 10.0),
        (0.0, 1.0, 1.0, 1.0),
    ] {
        let x = dare(&scalar(a), &scalar(b), &scalar(q), &scalar(r))?.x()[(0, 0)];
        let expected = scalar_root(a, b, q, r, 0.0);
        assert!(
            (x - expected).abs() <= 1e-14 * expected.abs().max(1.0),
            "a={a}: {x} vs {expected}"
        );
    }
    Ok(())
}

#[test]
fn scalar_dare_with_cross_term_matches_closed_form() -> Result<(), Error> {
    for &(a, b, q, r, s) in &[
        (1.0, 1.0, 1.0, 1.0, 0.5),
        (2.0, 1.0, 1.0, 1.0, -0.8),
        (0.9, 0.5, 2.0, 1.0, 1.0),
    ] {
        let sol = Dare::default().solve_cross(
            &scalar(a),
            &scalar(b),
            &scalar(q),
            &scalar(r),
            &scalar(s),
        )?;
        let x = sol.x()[(0, 0)];
        let expected = scalar_root(a, b, q, r, s);
        assert!(
            (x - expected).abs() <= 1e-14 * expected.abs().max(1.0),
            "s={s}: {x} vs {expected}"
        );
        let k = (a * b * x + s) / (r + b * b * x);
        assert!((sol.gain()[(0, 0)] - k).abs() <= 1e-14 * k.abs().max(1.0));
        assert!((sol.closed_loop_poles()[0].re - (a - b * k)).abs() < 1e-14);
        assert!(
            dare_cross(&scalar(a), &scalar(b), &scalar(q), &scalar(r), &scalar(s))?.x()[(0, 0)] - x
                == 0.0
        );
    }
    Ok(())
}

/// Residual bound per case: ours must be within a small factor of scipy's.
fn bound(scipy: f64) -> f64 {
    (10.0 * scipy).max(1e-14)
}

#[test]
fn darex_collection_matches_scipy() -> Result<(), Error> {
    let cases: Vec<Value> =
        serde_json::from_value(common::fixture("ctrl_dare.json")["cases"].clone())
            .expect("a list of cases");
    assert!(cases.len() >= 19);
    for case in &cases {
        let name = case["name"].as_str().expect("name");
        let common::LqProblem { a, b, q, r, s } = common::lq_problem(case);
        let x_ref = matrix(&case["x"]);
        let scipy = case["scipy_residual"].as_f64().expect("residual");
        let sol = Dare::default().solve_cross(&a, &b, &q, &r, &s)?;
        let diff = (sol.x() - &x_ref).norm() / x_ref.norm();
        let radius = sol
            .closed_loop_poles()
            .iter()
            .fold(0.0_f64, |m, p| m.max(p.norm()));
        println!(
            "{name:14} n={:3} residual {:.2e} (scipy {:.2e}) |X - X_scipy|/|X| {:.1e} doublings {} newton {} radius {:.10}",
            a.nrows(),
            sol.residual(),
            scipy,
            diff,
            sol.iterations(),
            sol.refinements(),
            radius
        );
        assert!(
            sol.residual() <= bound(scipy),
            "{name}: residual {:e} vs scipy {scipy:e}",
            sol.residual()
        );
        // darex12 (an entry 1e6 in A) and darex14 (closed-loop pole 1 - 2e-8, so a
        // condition number near 1e8) are ill-conditioned: agreement is limited
        // by the condition number, not by either solver (our residual is smaller)
        let agree = match name {
            "darex12" => 1e-6,
            "darex14" => 1e-7,
            _ => 1e-9,
        };
        assert!(
            diff <= agree,
            "{name}: relative difference to scipy {diff:e}"
        );
        assert!(radius < 1.0, "{name}: closed loop not stable");
        assert!(
            (sol.x() - sol.x().transpose()).amax() == 0.0,
            "{name}: X not symmetric"
        );
    }
    Ok(())
}

#[test]
fn darex_hard_cases_flagged_in_the_fixture_are_present() {
    // singular R (darex03, darex04), indefinite Q (darex04), a pole near the
    // unit circle (darex14, pole_0_99999) and n = 100 (darex15, random100)
    let cases: Vec<Value> =
        serde_json::from_value(common::fixture("ctrl_dare.json")["cases"].clone())
            .expect("a list of cases");
    let find = |n: &str| {
        cases
            .iter()
            .find(|c| c["name"] == n)
            .unwrap_or_else(|| panic!("{n} missing"))
    };
    assert!(matrix(&find("darex03")["r"]).amax() == 0.0);
    assert!(matrix(&find("darex04")["r"]).determinant().abs() < 1e-12);
    let q4 = matrix(&find("darex04")["q"]);
    assert!(q4.determinant() < 0.0, "Q of darex04 is indefinite");
    assert_eq!(matrix(&find("darex15")["a"]).nrows(), 100);
    assert_eq!(matrix(&find("random100")["a"]).nrows(), 100);
}

#[test]
fn pole_at_0_99999_is_kept_and_found() -> Result<(), Error> {
    let cases: Vec<Value> =
        serde_json::from_value(common::fixture("ctrl_dare.json")["cases"].clone())
            .expect("a list of cases");
    let case = cases
        .iter()
        .find(|c| c["name"] == "pole_0_99999")
        .expect("case");
    let sol = Dare::default().solve(
        &matrix(&case["a"]),
        &matrix(&case["b"]),
        &matrix(&case["q"]),
        &matrix(&case["r"]),
    )?;
    let p = sol.closed_loop_poles()[0];
    assert!((p.re - 0.99999).abs() < 1e-12 && p.im.abs() < 1e-12, "{p}");
    Ok(())
}

#[test]
fn unit_circle_mode_unseen_by_q_and_uncontrollable_has_no_stabilizing_solution() {
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.5]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
    let err = dare(&a, &b, &q, &scalar(1.0)).unwrap_err();
    assert!(matches!(err, Error::NoStabilizingSolution { .. }), "{err}");
    assert!(err.to_string().contains("not stabilizable"), "{err}");
}

#[test]
fn unstable_uncontrollable_mode_has_no_stabilizing_solution() {
    let a = DMatrix::from_row_slice(2, 2, &[1.5, 0.0, 0.3, 0.5]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    assert!(!is_stabilizable(&a, &b).expect("finite"));
    let err = dare(&a, &b, &DMatrix::identity(2, 2), &scalar(1.0)).unwrap_err();
    assert!(matches!(err, Error::NoStabilizingSolution { .. }), "{err}");
    assert!(err.to_string().contains("1.5"), "{err}");
}

#[test]
fn unit_circle_pair_seen_by_q_is_solved_but_a_rotation_unseen_is_not() {
    // a rotation on the unit circle, controllable: stabilizing solution exists
    let (c, s) = (0.3_f64.cos(), 0.3_f64.sin());
    let a = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let sol = Dare::default()
        .solve(&a, &b, &DMatrix::identity(2, 2), &scalar(1.0))
        .expect("controllable");
    assert!(sol.residual() < 1e-14);
    // with Q = 0 the optimal loop would keep the rotation: no stabilizing solution
    let err = dare(&a, &b, &DMatrix::zeros(2, 2), &scalar(1.0)).unwrap_err();
    assert!(matches!(err, Error::NoStabilizingSolution { .. }), "{err}");
}

#[test]
fn singular_r_plus_bxb_is_reported() {
    // the second input does not act and costs nothing: R + B'XB is singular for every X
    let a = DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.0, 0.7]);
    let b = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
    let r = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
    let err = dare(&a, &b, &DMatrix::identity(2, 2), &r).unwrap_err();
    assert_eq!(err, Error::Singular { what: "R + B'XB" });
}

#[test]
fn bad_arguments_are_rejected() {
    let a = DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.0, 0.7]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let r = scalar(1.0);
    let mut nan = a.clone();
    nan[(1, 0)] = f64::NAN;
    assert!(matches!(
        dare(&nan, &b, &q, &r),
        Err(Error::NonFinite {
            what: "A",
            row: 1,
            col: 0
        })
    ));
    let inf_r = scalar(f64::INFINITY);
    assert!(matches!(
        dare(&a, &b, &q, &inf_r),
        Err(Error::NonFinite { what: "R", .. })
    ));
    assert!(matches!(
        dare(&DMatrix::zeros(2, 3), &b, &q, &r),
        Err(Error::Shape { what: "A", .. })
    ));
    assert!(matches!(
        dare(&a, &DMatrix::zeros(3, 1), &q, &r),
        Err(Error::Shape { what: "B", .. })
    ));
    assert!(matches!(
        dare(&a, &DMatrix::zeros(2, 0), &q, &r),
        Err(Error::Shape { what: "B", .. })
    ));
    assert!(matches!(
        dare(&a, &b, &DMatrix::identity(3, 3), &r),
        Err(Error::Shape { what: "Q", .. })
    ));
    assert!(matches!(
        dare(&a, &b, &q, &DMatrix::identity(2, 2)),
        Err(Error::Shape { what: "R", .. })
    ));
    let s = DMatrix::zeros(1, 2);
    assert!(matches!(
        dare_cross(&a, &b, &q, &r, &s),
        Err(Error::Shape { what: "S", .. })
    ));
    let q_asym = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
    assert!(matches!(
        dare(&a, &b, &q_asym, &r),
        Err(Error::NotSymmetric { what: "Q", .. })
    ));
    let r_asym = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
    let b2 = DMatrix::identity(2, 2);
    assert!(matches!(
        dare(&a, &b2, &q, &r_asym),
        Err(Error::NotSymmetric { what: "R", .. })
    ));
}

#[test]
fn too_few_doublings_report_no_convergence() {
    // darex14-like: the pole at 1 - 1e-8 needs about 31 doublings
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 0)] = 1.0 - 1e-8;
    a[(1, 0)] = 1.0;
    a[(2, 1)] = 1.0;
    a[(3, 2)] = 1.0;
    let mut b = DMatrix::zeros(4, 1);
    b[(0, 0)] = 1e-8;
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.0, 0.0, 0.0, 1.0]));
    let err = Dare::default()
        .with_max_iterations(10)
        .solve(&a, &b, &q, &scalar(0.25))
        .unwrap_err();
    assert!(
        matches!(err, Error::NoConvergence { iterations: 10, .. }),
        "{err}"
    );
}

/// A random pair with spectral radius up to about 1.5 and generic B (hence
/// controllable), a positive semidefinite Q plus a small definite part, R > 0.
fn random_problem()
-> impl Strategy<Value = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
    (1usize..=5, 1usize..=3).prop_flat_map(|(n, m)| {
        (
            prop::collection::vec(-1.0..1.0f64, n * n),
            prop::collection::vec(-1.0..1.0f64, n * m),
            prop::collection::vec(-1.0..1.0f64, n * n),
            prop::collection::vec(0.1..2.0f64, m),
        )
            .prop_map(move |(a, b, c, r)| {
                let a = DMatrix::from_vec(n, n, a) * 1.5;
                let b = DMatrix::from_vec(n, m, b);
                let c = DMatrix::from_vec(n, n, c);
                let q = c.transpose() * &c + DMatrix::identity(n, n) * 1e-3;
                let r = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(r));
                (a, b, q, r)
            })
    })
}

proptest! {
    #![proptest_config(common::proptest_config(48, 20261213))]

    #[test]
    fn random_stabilizable_pairs_give_small_residual_and_stable_loop((a, b, q, r) in random_problem()) {
        prop_assume!(is_stabilizable(&a, &b).unwrap_or(false));
        let sol = Dare::default().solve(&a, &b, &q, &r).expect("stabilizable");
        prop_assert!(sol.residual() < 1e-13, "residual {:e}", sol.residual());
        let radius = sol.closed_loop_poles().iter().fold(0.0_f64, |m, p| m.max(p.norm()));
        prop_assert!(radius < 1.0);
        // X is positive semidefinite for Q >= 0, R > 0
        let eig = nalgebra::SymmetricEigen::new(sol.x().clone()).eigenvalues;
        prop_assert!(eig.min() > -1e-10 * eig.amax().max(1.0));
    }
}

#[test]
fn empty_state_space_is_solved_without_panic() -> Result<(), Error> {
    let sol = Dare::default().solve(
        &DMatrix::zeros(0, 0),
        &DMatrix::zeros(0, 1),
        &DMatrix::zeros(0, 0),
        &scalar(1.0),
    )?;
    assert_eq!(sol.x().shape(), (0, 0));
    assert_eq!(sol.gain().shape(), (1, 0));
    Ok(())
}

proptest! {
    #![proptest_config(common::proptest_config(32, 1995))]

    /// R = 0 (singular) with Q > 0 and B of full column rank: R + B'XB = B'XB is
    /// invertible at the solution, which the shifted doubling must find.
    #[test]
    fn singular_r_random_pairs_are_solved((a, b, q, _r) in random_problem()) {
        prop_assume!(b.ncols() <= b.nrows());
        prop_assume!(is_stabilizable(&a, &b).unwrap_or(false));
        let svd = b.clone().svd(false, false);
        prop_assume!(svd.singular_values.min() > 1e-3);
        let q = q + DMatrix::identity(a.nrows(), a.nrows());
        let r = DMatrix::zeros(b.ncols(), b.ncols());
        let sol = Dare::default().solve(&a, &b, &q, &r).expect("solvable");
        prop_assert!(sol.residual() < 1e-13, "residual {:e}", sol.residual());
        let radius = sol.closed_loop_poles().iter().fold(0.0_f64, |m, p| m.max(p.norm()));
        prop_assert!(radius < 1.0);
    }
}

#[test]
fn unweighted_unstable_modes_are_stabilized_as_scipy_does() -> Result<(), Error> {
    // a controllable unstable mode has a stabilizing solution whatever Q
    // weights; doubling from H0 = Q = 0 stays at the non-stabilizing X = 0
    let cases = common::fixture("dare_unweighted.json");
    for case in cases["cases"].as_array().expect("a list of cases") {
        let name = case["name"].as_str().expect("a name");
        let [a, b, q, r, x, k] = ["a", "b", "q", "r", "x", "k"].map(|key| matrix(&case[key]));
        let sol = Dare::default().solve(&a, &b, &q, &r)?;
        let tol = 1e-12 * x.amax().max(1.0);
        assert!((sol.x() - &x).amax() < tol, "{name}: X = {}", sol.x());
        assert!((sol.gain() - &k).amax() < tol, "{name}: K = {}", sol.gain());
        assert!(
            sol.residual() < 1e-14,
            "{name}: residual {}",
            sol.residual()
        );
        assert!(sol.closed_loop_poles().iter().all(|p| p.norm() < 1.0));
    }
    Ok(())
}

#[test]
fn scalar_unweighted_unstable_mode_gives_x_3_and_k_1_5() -> Result<(), Error> {
    // x = 4x - 4x^2/(1 + x): x (x - 3) = 0, the stabilizing root is 3,
    // k = 2x/(1 + x) = 1.5 and the closed loop 2 - 1.5 = 0.5
    let lqr = lumped_model::control::dlqr(&scalar(2.0), &scalar(1.0), &scalar(0.0), &scalar(1.0))?;
    assert!((lqr.x()[(0, 0)] - 3.0).abs() < 1e-14);
    assert!((lqr.gain()[(0, 0)] - 1.5).abs() < 1e-14);
    assert!((lqr.closed_loop_poles()[0].re - 0.5).abs() < 1e-14);
    Ok(())
}

#[test]
fn unit_circle_mode_unweighted_but_controllable_is_still_refused() {
    // a = 1, q = 0: the only solution x = 0 leaves the pole at 1, and every
    // x > 0 moves it inside but does not solve the equation
    let err = dare(&scalar(1.0), &scalar(1.0), &scalar(0.0), &scalar(1.0)).unwrap_err();
    assert!(
        matches!(err, Error::NoStabilizingSolution { .. }),
        "{err:?}"
    );
}

#[test]
fn indefinite_weights_without_a_solution_say_so() {
    // a = b = q = 1, r = -1: x = x - x^2/(x - 1) + 1 gives x^2 - x + 1 = 0,
    // which has no real root
    let err = dare(&scalar(1.0), &scalar(1.0), &scalar(1.0), &scalar(-1.0)).unwrap_err();
    match err {
        Error::NoStabilizingSolution { reason } => {
            assert!(reason.contains("R is indefinite"), "{reason}")
        }
        other => panic!("expected NoStabilizingSolution, got {other:?}"),
    }
    // q = -1, r = 1: x = x - x^2/(1 + x) - 1 gives x^2 + x + 1 = 0, no real root
    let err = dare(&scalar(1.0), &scalar(1.0), &scalar(-1.0), &scalar(1.0)).unwrap_err();
    assert!(
        matches!(&err, Error::NoStabilizingSolution { reason } if reason.contains("Q is indefinite")),
        "{err:?}"
    );
}

#[test]
fn cross_term_and_its_indefinite_form_fail_alike() {
    // J = sum x'Qx + 2x'Su + u'Ru with q = r = 1 and s^2 > q r: the joint
    // weight [q s; s r] is indefinite. The same problem without cross term
    // has q - s^2 / r < 0 and a - b s / r; either way x^2 + c x + d = 0 has
    // no real root (c = 2 - a'^2, d = -q'), and both must say the same
    use lumped_model::control::{dlqr, dlqr_cross};
    for (a, s) in [(1.0, 2f64.sqrt()), (0.5, 3.0)] {
        let (b, q, r) = (1.0, 1.0, 1.0);
        let cross = dlqr_cross(&scalar(a), &scalar(b), &scalar(q), &scalar(r), &scalar(s));
        let (a_i, q_i) = (a - b * s / r, q - s * s / r);
        let plain = dlqr(&scalar(a_i), &scalar(b), &scalar(q_i), &scalar(r));
        match (cross, plain) {
            (
                Err(Error::NoStabilizingSolution { reason: cross }),
                Err(Error::NoStabilizingSolution { reason: plain }),
            ) => {
                assert!(
                    cross.contains("the cost weight [Q S; S' R] is indefinite"),
                    "{cross}"
                );
                assert!(plain.contains("Q is indefinite"), "{plain}");
            }
            other => panic!("a = {a}, s = {s}: expected both refused alike, got {other:?}"),
        }
    }
}

#[test]
fn tolerances_that_are_not_positive_and_finite_are_refused() {
    let one = scalar(1.0);
    for tol in [f64::NAN, -1e-12, 0.0, f64::INFINITY, 1.0] {
        let err = Dare::default()
            .with_tolerance(tol)
            .solve(&one, &one, &one, &one)
            .unwrap_err();
        assert!(
            matches!(
                err,
                Error::InvalidArgument {
                    name: "tolerance",
                    ..
                }
            ),
            "{tol}: {err:?}"
        );
    }
    // a valid one still solves
    let sol = Dare::default()
        .with_tolerance(1e-10)
        .solve(&one, &one, &one, &one);
    assert!(sol.is_ok());
}
