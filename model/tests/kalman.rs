//! Stationary Kalman filters against python-control (`fixtures/make_kalman_fixtures.py`:
//! `dlqe` and `lqe` on small systems and the seed paper's crew seat), closed
//! forms, and the typed errors of bad data.

use lumped_model::Error;
use lumped_model::control::{dlqe, lqe};
use nalgebra::DMatrix;

mod common;
use common::{complex_list, fixture, match_error, matrix, relative_error};

#[test]
fn matches_python_control() {
    let fx = fixture("kalman.json");
    for case in fx["cases"].as_array().unwrap() {
        let m = |k: &str| matrix(&case[k]);
        let (a, g, c, qn, rn) = (m("a"), m("g"), m("c"), m("qn"), m("rn"));
        let name = format!(
            "{} ({})",
            case["name"].as_str().unwrap(),
            case["kind"].as_str().unwrap()
        );
        let discrete = case["kind"] == "discrete";
        let kf = if discrete {
            dlqe(&a, &g, &c, &qn, &rn)
        } else {
            lqe(&a, &g, &c, &qn, &rn)
        }
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let gain_err = relative_error(kf.gain(), &m("gain"));
        let p_err = relative_error(kf.covariance(), &m("p"));
        let want_poles = complex_list(&case["poles"]);
        let size = want_poles.iter().fold(0.0_f64, |s, p| s.max(p.norm()));
        let pole_err = match_error(kf.closed_loop_poles(), &want_poles) / size;
        eprintln!(
            "{name}: |L - L_pc| {gain_err:.1e}, |P - P_pc| {p_err:.1e}, poles {pole_err:.1e}, residual {:.1e}",
            kf.residual()
        );
        assert!(gain_err < 1e-9, "{name}: gain {gain_err:e}");
        assert!(p_err < 1e-9, "{name}: covariance {p_err:e}");
        assert!(pole_err < 1e-9, "{name}: poles {pole_err:e}");
        if discrete {
            let m_err = relative_error(kf.filter_gain().unwrap(), &m("filter_gain"));
            assert!(m_err < 1e-9, "{name}: filter gain {m_err:e}");
            // the predictor gain is A times the current-estimator gain
            assert!(relative_error(&(&a * kf.filter_gain().unwrap()), kf.gain()) < 1e-12);
            assert!(
                kf.closed_loop_poles().iter().all(|z| z.norm() < 1.0),
                "{name}"
            );
        } else {
            assert!(kf.filter_gain().is_none());
            assert!(kf.closed_loop_poles().iter().all(|s| s.re < 0.0), "{name}");
        }
        // the poles are those of A - L C
        let closed = &a - kf.gain() * &c;
        let eig = closed.complex_eigenvalues();
        let eig: Vec<_> = eig.iter().copied().collect();
        assert!(
            match_error(kf.closed_loop_poles(), &eig) < 1e-8 * size,
            "{name}"
        );
        assert_eq!(kf.covariance(), &kf.covariance().transpose(), "{name}");
    }
}

#[test]
fn scalar_closed_forms() {
    let s = |v: f64| DMatrix::from_element(1, 1, v);
    // x[k+1] = a x + w, y = x + v: p = a^2 p - a^2 p^2 / (p + r) + q, i.e.
    // p^2 + (r - a^2 r - q) p - q r = 0
    for (a, q, r) in [(0.9, 1.0, 1.0), (1.5, 0.2, 3.0), (-0.4, 2.0, 0.1)] {
        let kf = dlqe(&s(a), &s(1.0), &s(1.0), &s(q), &s(r)).unwrap();
        let bb = r - a * a * r - q;
        let p = (-bb + (bb * bb + 4.0 * q * r).sqrt()) / 2.0;
        let err = (kf.covariance()[(0, 0)] - p).abs() / p;
        assert!(err < 1e-14, "p {err:e}");
        assert!((kf.gain()[(0, 0)] - a * p / (p + r)).abs() < 1e-14 * a.abs().max(1.0));
        assert!((kf.filter_gain().unwrap()[(0, 0)] - p / (p + r)).abs() < 1e-14);
        assert!((kf.closed_loop_poles()[0].re - a * r / (p + r)).abs() < 1e-14);
    }
    // x' = a x + w, y = x + v: 2 a p - p^2 / r + q = 0, p = r (a + sqrt(a^2 + q / r))
    for (a, q, r) in [(-1.0, 1.0, 1.0), (2.0, 0.5, 4.0), (0.0, 3.0, 0.01)] {
        let kf = lqe(&s(a), &s(1.0), &s(1.0), &s(q), &s(r)).unwrap();
        let p = r * (a + (a * a + q / r).sqrt());
        assert!((kf.covariance()[(0, 0)] - p).abs() < 1e-13 * p);
        assert!((kf.gain()[(0, 0)] - p / r).abs() < 1e-13 * p / r);
        assert!((kf.closed_loop_poles()[0].re - (a - p / r)).abs() < 1e-13 * (p / r));
    }
}

#[test]
fn typed_errors_name_the_matrix() {
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
    let g = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let qn = DMatrix::from_element(1, 1, 1.0);
    let rn = DMatrix::from_element(1, 1, 0.01);
    let shape = |e: Error| match e {
        Error::Shape {
            what, rows, cols, ..
        } => (what, rows, cols),
        other => panic!("{other:?}"),
    };
    assert_eq!(
        shape(dlqe(&DMatrix::zeros(2, 3), &g, &c, &qn, &rn).unwrap_err()),
        ("A", 2, 3)
    );
    assert_eq!(
        shape(dlqe(&a, &DMatrix::zeros(3, 1), &c, &qn, &rn).unwrap_err()),
        ("G", 3, 1)
    );
    assert_eq!(
        shape(lqe(&a, &g, &DMatrix::zeros(1, 3), &qn, &rn).unwrap_err()),
        ("C", 1, 3)
    );
    assert_eq!(
        shape(dlqe(&a, &g, &DMatrix::zeros(0, 2), &qn, &rn).unwrap_err()),
        ("C", 0, 2)
    );
    assert_eq!(
        shape(dlqe(&a, &g, &c, &DMatrix::identity(2, 2), &rn).unwrap_err()),
        ("Qn", 2, 2)
    );
    assert_eq!(
        shape(lqe(&a, &g, &c, &qn, &DMatrix::identity(2, 2)).unwrap_err()),
        ("Rn", 2, 2)
    );
    let mut bad = g.clone();
    bad[(1, 0)] = f64::NAN;
    assert_eq!(
        dlqe(&a, &bad, &c, &qn, &rn).unwrap_err(),
        Error::NonFinite {
            what: "G",
            row: 1,
            col: 0
        }
    );
    let zero = DMatrix::zeros(1, 1);
    assert_eq!(
        dlqe(&a, &g, &c, &qn, &zero).unwrap_err(),
        Error::NotPositiveDefinite { what: "Rn" }
    );
    assert_eq!(
        lqe(&a, &g, &c, &qn, &(-&rn)).unwrap_err(),
        Error::NotPositiveDefinite { what: "Rn" }
    );
    let c2 = DMatrix::identity(2, 2);
    let asym = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
    assert!(matches!(
        dlqe(&a, &g, &c2, &qn, &asym).unwrap_err(),
        Error::NotSymmetric { what: "Rn", .. }
    ));
}

#[test]
fn undetectable_mode_is_named() {
    // discrete: an unobservable unstable mode at z = 1.2
    let a = DMatrix::from_row_slice(2, 2, &[0.5, 0.0, 0.0, 1.2]);
    let g = DMatrix::identity(2, 2);
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let qn = DMatrix::identity(2, 2);
    let rn = DMatrix::from_element(1, 1, 1.0);
    match dlqe(&a, &g, &c, &qn, &rn).unwrap_err() {
        Error::NoStabilizingSolution { reason } => {
            assert!(reason.contains("(A, C) is not detectable"), "{reason}");
            assert!(reason.contains("z = 1.2000000000"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // continuous: an unobservable mode at s = 0.5
    let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 0.5]);
    match lqe(&a, &g, &c, &qn, &rn).unwrap_err() {
        Error::NoStabilizingSolution { reason } => {
            assert!(reason.contains("(A, C) is not detectable"), "{reason}");
            assert!(reason.contains("s = 0.5000000000"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // an unobservable but stable mode is fine
    let a = DMatrix::from_row_slice(2, 2, &[0.5, 0.0, 0.0, 0.3]);
    let kf = dlqe(&a, &g, &c, &qn, &rn).unwrap();
    assert!(
        kf.closed_loop_poles()
            .iter()
            .any(|z| (z.re - 0.3).abs() < 1e-12)
    );
}

#[test]
fn unexcited_mode_on_the_boundary_is_explained() {
    // x[k+1] = x[k] (a mode on the unit circle) with no process noise: the
    // filter would converge to P = 0 and never correct, L C = 0
    let one = DMatrix::from_element(1, 1, 1.0);
    let zero = DMatrix::zeros(1, 1);
    match dlqe(&one, &zero, &one, &one, &one).unwrap_err() {
        Error::NoStabilizingSolution { reason } => {
            assert!(reason.contains("G w does not excite"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // x' = 0 x likewise in continuous time
    match lqe(&zero, &zero, &one, &one, &one).unwrap_err() {
        Error::NoStabilizingSolution { reason } => {
            assert!(reason.contains("G w does not excite"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}
