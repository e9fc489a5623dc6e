//! The continuous Riccati equation against SciPy (`fixtures/make_care_fixtures.py`:
//! the CAREX collection as SciPy's own test-suite states it, an LQR design of
//! python-control, the crew seat), closed forms and bad input.

use lumped_model::Error;
use lumped_model::control::{care, lqr};
use nalgebra::DMatrix;

mod common;
use common::{complex_list, fixture, match_error, matrix};

#[test]
fn carex_matches_scipy() {
    let fx = fixture("care.json");
    for case in fx["cases"].as_array().unwrap() {
        let m = |k: &str| matrix(&case[k]);
        let (a, b, q, r) = (m("a"), m("b"), m("q"), m("r"));
        let name = case["name"].as_str().unwrap();
        let sol = care(&a, &b, &q, &r).unwrap_or_else(|e| panic!("{name}: {e}"));
        let scipy_residual = case["residual"].as_f64().unwrap();
        let want = m("x");
        let err = (sol.x() - &want).norm() / want.norm();
        eprintln!(
            "{name} (n = {}): residual {:.2e} (scipy {scipy_residual:.2e}), |X - X_scipy| / |X_scipy| = {err:.2e}, refinements {}",
            a.nrows(),
            sol.residual(),
            sol.refinements()
        );
        // never worse than SciPy's own residual (a 10x allowance for tiny residuals)
        assert!(
            sol.residual() <= (10.0 * scipy_residual).max(1e-13),
            "{name}: residual {:e}",
            sol.residual()
        );
        // where SciPy is accurate and the problem well conditioned (closed
        // loop away from the axis: CAREX 14 has a pair 5e-13 from it, and
        // X is determined only to about eps / 5e-13 there), the two agree
        let poles = sol.closed_loop_poles();
        let abscissa = poles.iter().fold(f64::NEG_INFINITY, |m, p| m.max(p.re));
        let size = poles.iter().fold(0.0_f64, |m, p| m.max(p.norm()));
        if scipy_residual < 1e-13 && -abscissa > 1e-6 * size {
            assert!(err < 1e-8, "{name}: relative difference {err:e}");
        }
        assert!(sol.closed_loop_poles().iter().all(|p| p.re < 0.0), "{name}");
        assert_eq!(sol.x(), &sol.x().transpose(), "{name}: symmetric");
    }
}

#[test]
fn lqr_matches_python_control() {
    let fx = fixture("care.json");
    let case = fx["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "double integrator (control.lqr)")
        .unwrap();
    let m = |k: &str| matrix(&case[k]);
    let design = lqr(&m("a"), &m("b"), &m("q"), &m("r")).unwrap();
    assert!((design.gain() - m("gain")).amax() < 1e-12 * m("gain").amax());
    assert!(match_error(design.closed_loop_poles(), &complex_list(&case["poles"])) < 1e-12);
}

#[test]
fn scalar_closed_form_over_scales() {
    // a x + x a - x^2 b^2 / r + q = 0: x = r (a + sqrt(a^2 + b^2 q / r)) / b^2
    for (a, b, q, r) in [
        (1.0, 1.0, 1.0, 1.0),
        (-3.0, 0.5, 1e-6, 10.0),
        (1e3, 1e-2, 1e4, 1e-4),
        (-1e-4, 1.0, 1.0, 1e6),
    ] {
        let s = |v: f64| DMatrix::from_element(1, 1, v);
        let sol = care(&s(a), &s(b), &s(q), &s(r)).unwrap();
        // the form without cancellation: r (a + s) / b^2 = q / (s - a)
        let root = (a * a + b * b * q / r).sqrt();
        let want = if a > 0.0 {
            r * (a + root) / (b * b)
        } else {
            q / (root - a)
        };
        assert!(
            (sol.x()[(0, 0)] / want - 1.0).abs() < 1e-12,
            "{a} {b} {q} {r}: {} vs {want}",
            sol.x()[(0, 0)]
        );
    }
}

#[test]
fn bad_input_is_reported() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let r = DMatrix::identity(1, 1);
    assert!(matches!(
        care(&a, &b, &q, &DMatrix::zeros(1, 1)),
        Err(Error::NotPositiveDefinite { what: "R" })
    ));
    assert!(matches!(
        care(&a, &b, &q, &-&r),
        Err(Error::NotPositiveDefinite { what: "R" })
    ));
    assert!(matches!(
        care(&a, &DMatrix::zeros(2, 0), &q, &r),
        Err(Error::Shape { what: "B", .. })
    ));
    assert!(matches!(
        care(&a, &b, &DMatrix::identity(3, 3), &r),
        Err(Error::Shape { what: "Q", .. })
    ));
    let mut nan = a.clone();
    nan[(0, 1)] = f64::NAN;
    assert!(matches!(
        care(&nan, &b, &q, &r),
        Err(Error::NonFinite { what: "A", .. })
    ));
    // not stabilizable: the unstable mode at s = 2 is out of reach
    let a2 = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 2.0]);
    let b2 = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
    match care(&a2, &b2, &q, &r) {
        Err(Error::NoStabilizingSolution { reason }) => assert!(
            reason.contains("not stabilizable") && reason.contains("2.0"),
            "{reason}"
        ),
        other => panic!("{other:?}"),
    }
    // not detectable on the axis: an undamped oscillator that Q does not see
    let osc = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -4.0, 0.0, 0.0, 0.0, 0.0, -1.0]);
    let b3 = DMatrix::from_row_slice(3, 1, &[0.0, 1.0, 1.0]);
    let q3 = DMatrix::from_row_slice(3, 3, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    assert!(matches!(
        care(&osc, &b3, &q3, &r),
        Err(Error::NoStabilizingSolution { .. })
    ));
}

/// A deterministic standard normal stream (SplitMix64 and Box-Muller).
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[test]
fn an_inaccurate_solution_is_an_error_not_ok() {
    // Random pairs with few inputs are numerically nearly uncontrollable and
    // X is not determined in double precision. A 100 x 100 A and 100 x 3 B,
    // standard normal (this stream, seed 0), Q = R = I, returned Ok with a
    // relative residual of 3.6e-2 and ||X|| = 6e13 (SciPy: 1.3e-3, neither
    // closed loop stable); 30 Newton-Kleinman steps keep none. The smaller
    // 30 x 1 case below behaves alike and is refused, naming the threshold
    // and the smallest residual reached.
    let (n, m) = (30, 1);
    let mut normal = Normal(0);
    let a = DMatrix::from_fn(n, n, |_, _| normal.sample());
    let b = DMatrix::from_fn(n, m, |_, _| normal.sample());
    match care(&a, &b, &DMatrix::identity(n, n), &DMatrix::identity(m, m)) {
        Err(Error::NoConvergence {
            algorithm,
            residual,
            ..
        }) => {
            assert!(
                algorithm.contains("Newton-Kleinman") && algorithm.contains("1.49e-8 (sqrt eps)"),
                "{algorithm}"
            );
            assert!(residual > 1.49e-8 && residual < 1.0, "{residual:e}");
            eprintln!("30 x 1: refused with residual {residual:e}");
        }
        other => panic!("expected the inaccurate solution refused, got {other:?}"),
    }
}
