//! Multi-input pole placement: SciPy's `place_poles` test cases replayed
//! (fixtures/make_place_fixtures.py), invalid settings, and random
//! controllable pairs. Achieved poles and the conditioning of the
//! eigenvector matrix are compared, not gains (not unique with several inputs).

use lumped_model::Error;
use lumped_model::control::{Place, PlaceMethod, place};
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;

mod common;
use common::{complex_list, fixture, match_error, matrix, proptest_config};

fn method(name: &str) -> PlaceMethod {
    match name {
        "YT" => PlaceMethod::TitsYang,
        "KNV0" => PlaceMethod::Knv0,
        other => panic!("unknown method {other}"),
    }
}

/// Largest `|achieved - requested| / max(1, |requested|)` over the poles.
fn relative_error(achieved: &[Complex<f64>], requested: &[Complex<f64>]) -> f64 {
    requested
        .iter()
        .map(|p| {
            let nearest = achieved
                .iter()
                .map(|z| (z - p).norm())
                .fold(f64::INFINITY, f64::min);
            nearest / p.norm().max(1.0)
        })
        .fold(0.0, f64::max)
}

#[test]
fn scipy_place_poles_cases_are_placed_as_accurately_and_as_well_conditioned() {
    let data = fixture("ctrl_place_mimo.json");
    for case in data["cases"].as_array().expect("cases") {
        let name = format!("{} ({})", case["name"], case["method"]);
        let (a, b) = (matrix(&case["a"]), matrix(&case["b"]));
        let poles = complex_list(&case["poles"]);
        let settings = Place::default()
            .with_method(method(case["method"].as_str().expect("method")))
            .with_max_iterations(case["maxiter"].as_u64().expect("maxiter") as usize);
        let placed = settings
            .solve(&a, &b, &poles)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        // the achieved poles are eigenvalues of A - B K computed independently
        let closed = &a - &b * placed.gain();
        let eig = closed.complex_eigenvalues();
        let ours = relative_error(eig.as_slice(), &poles);
        let scipy = case["max_error"].as_f64().expect("max_error");
        let x_ours = placed.eigenvector_condition().expect("several inputs");
        let x_scipy = case["x_condition"].as_f64().expect("x_condition");
        println!(
            "{name:42} max error {ours:9.2e} (scipy {scipy:9.2e})  cond X {x_ours:10.4e} (scipy {x_scipy:10.4e})  sweeps {}",
            placed.iterations()
        );
        // within 10x of SciPy's error, or of the Bauer-Fike level eps cond(X)
        // where X is ill conditioned (a pair 2e-6 apart has cond X ~ 7e6)
        let tolerance = (10.0 * scipy).max(10.0 * f64::EPSILON * x_scipy).max(1e-12);
        assert!(ours <= tolerance, "{name}: error {ours:e}, scipy {scipy:e}");
        assert!(placed.max_error() <= tolerance, "{name}");
        assert!(
            match_error(placed.achieved_poles(), &poles) <= 1e-6 * 110.0,
            "{name}: achieved {:?}",
            placed.achieved_poles()
        );
        // no worse conditioned than SciPy's choice (KNV0 may end elsewhere, better)
        assert!(
            x_ours <= 1.5 * x_scipy,
            "{name}: cond X {x_ours:e}, scipy {x_scipy:e}"
        );
    }
}

#[test]
fn scipy_error_cases_are_refused() {
    let data = fixture("ctrl_place_mimo.json");
    let errors = data["errors"].as_array().expect("errors");
    let refused = |k: usize| {
        let e = &errors[k];
        Place::default().solve(
            &matrix(&e["a"]),
            &matrix(&e["b"]),
            &complex_list(&e["poles"]),
        )
    };
    assert!(matches!(
        refused(0),
        Err(Error::InvalidArgument { name: "poles", .. })
    ));
    assert!(matches!(refused(1), Err(Error::Uncontrollable { .. })));
}

#[test]
fn a_pole_repeated_beyond_rank_b_is_named_as_requested() {
    // Four states, two inputs, -1 asked three times. The placement works on
    // A - sigma I (sigma = -1.25, the mean of the poles), where -1 becomes
    // 0.25: the error names -1, the pole the caller gave.
    let a = DMatrix::from_fn(4, 4, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    let poles = [-1.0, -1.0, -1.0, -2.0].map(|re| Complex::new(re, 0.0));
    match Place::default().solve(&a, &b, &poles) {
        Err(Error::InvalidArgument {
            name: "poles",
            reason,
        }) => {
            assert!(
                reason.contains("pole -1.0000000000 is requested 3 times, more than rank B = 2"),
                "{reason}"
            );
            assert!(
                !reason.contains("0.25") && !reason.contains("shifted"),
                "{reason}"
            );
        }
        other => panic!("expected the repeated pole refused, got {other:?}"),
    }
}

#[test]
fn knv0_refuses_complex_poles_and_yt_places_them() {
    // the linearized car of SciPy's test_complex
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        0.0, 7.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 7.0 / 3.0,
        0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0,
    ]);
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
    let poles = [
        Complex::new(-3.0, 0.0),
        Complex::new(-1.0, 0.0),
        Complex::new(-2.0, 1.0),
        Complex::new(-2.0, -1.0),
    ];
    let knv = Place::default()
        .with_method(PlaceMethod::Knv0)
        .solve(&a, &b, &poles);
    assert!(matches!(
        knv,
        Err(Error::InvalidArgument { name: "method", .. })
    ));
    let k = place(&a, &b, &poles).expect("Tits-Yang places complex pairs");
    let closed = &a - &b * &k;
    assert!(relative_error(closed.complex_eigenvalues().as_slice(), &poles) < 1e-12);
}

#[test]
fn dependent_inputs_are_placed_through_their_independent_combinations() {
    let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -1.0, -2.0, -3.0]);
    let poles = [
        Complex::new(-1.0, 0.0),
        Complex::new(-2.0, 0.0),
        Complex::new(-3.5, 0.0),
    ];
    // the second column is twice the first: rank 1, the single-input gain is unique
    let b = DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 0.0, 0.0, 1.0, 2.0]);
    let k = place(&a, &b, &poles).expect("rank one is enough");
    let single = place(&a, &b.columns(0, 1).into_owned(), &poles).expect("single input");
    assert!((&b * &k - b.columns(0, 1) * &single).amax() < 1e-13);
    // three inputs of rank two, with a double pole
    let b3 = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0]);
    let double = [poles[0], poles[0], poles[2]];
    let placed = Place::default().solve(&a, &b3, &double).expect("rank two");
    let closed = &a - &b3 * placed.gain();
    assert!(relative_error(closed.complex_eigenvalues().as_slice(), &double) < 1e-12);
    // a triple pole needs rank three
    assert!(matches!(
        place(&a, &b3, &[poles[0]; 3]),
        Err(Error::InvalidArgument { name: "poles", .. })
    ));
}

#[test]
fn every_invalid_setting_is_refused_by_name() {
    let one = DMatrix::from_element(1, 1, 1.0);
    let pole = [Complex::new(0.5, 0.0)];
    let cases: [(Place, &str); 9] = [
        (
            Place::default().with_backward_tolerance(f64::NAN),
            "backward_tolerance",
        ),
        (
            Place::default().with_backward_tolerance(-1e-10),
            "backward_tolerance",
        ),
        (
            Place::default().with_backward_tolerance(0.0),
            "backward_tolerance",
        ),
        (
            Place::default().with_forward_tolerance(f64::NAN),
            "forward_tolerance",
        ),
        (
            Place::default().with_forward_tolerance(-1.0),
            "forward_tolerance",
        ),
        (
            Place::default().with_forward_tolerance(f64::INFINITY),
            "forward_tolerance",
        ),
        (Place::default().with_max_iterations(0), "max_iterations"),
        (
            Place::default().with_convergence_tolerance(f64::NAN),
            "convergence_tolerance",
        ),
        (
            Place::default().with_convergence_tolerance(-1e-3),
            "convergence_tolerance",
        ),
    ];
    for (settings, setting) in cases {
        match settings.solve(&one, &one, &pole) {
            Err(Error::InvalidArgument { name, .. }) => assert_eq!(name, setting),
            other => panic!("{setting}: {other:?}"),
        }
    }
    assert!(matches!(
        Place::default()
            .with_convergence_tolerance(2.0)
            .solve(&one, &one, &pole),
        Err(Error::InvalidArgument {
            name: "convergence_tolerance",
            ..
        })
    ));
    // the valid extremes are accepted
    let placed = Place::default()
        .with_convergence_tolerance(0.0)
        .with_max_iterations(1)
        .solve(&one, &one, &pole)
        .expect("valid settings");
    assert!((placed.gain()[(0, 0)] - 0.5).abs() < 1e-15);
}

/// Random pairs with `n` in 2..=7 and `m` in 2..=min(n, 3), entries in (-2, 2),
/// and random stable real or complex-pair poles in the unit disc.
fn mimo_case() -> impl Strategy<Value = (DMatrix<f64>, DMatrix<f64>, Vec<Complex<f64>>)> {
    (2usize..=7)
        .prop_flat_map(|n| (Just(n), 2usize..=n.min(3)))
        .prop_flat_map(|(n, m)| {
            (
                prop::collection::vec(-2.0..2.0_f64, n * n),
                prop::collection::vec(-2.0..2.0_f64, n * m),
                prop::collection::vec(
                    (0.05..0.95_f64, 0.0..std::f64::consts::PI, any::<bool>()),
                    n,
                ),
                Just((n, m)),
            )
        })
        .prop_map(|(a, b, p, (n, m))| {
            let mut poles = Vec::with_capacity(n);
            let mut k = 0;
            while poles.len() < n {
                let (r, phi, pair) = p[k];
                k += 1;
                if pair && poles.len() + 2 <= n {
                    poles.push(Complex::from_polar(r, phi));
                    poles.push(Complex::from_polar(r, -phi));
                } else {
                    poles.push(Complex::new(r * phi.cos(), 0.0));
                }
            }
            (
                DMatrix::from_vec(n, n, a),
                DMatrix::from_vec(n, m, b),
                poles,
            )
        })
}

proptest! {
    #![proptest_config(proptest_config(64, 0x9_1ace))]

    #[test]
    fn random_controllable_mimo_pairs_get_their_poles(case in mimo_case()) {
        let (a, b, poles) = case;
        let placed = Place::default().with_forward_tolerance(1e-8).solve(&a, &b, &poles);
        let placed = placed.map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let closed = &a - &b * placed.gain();
        let err = relative_error(closed.complex_eigenvalues().as_slice(), &poles);
        prop_assert!(err <= 1e-8, "error {err:e} for {poles:?}");
        prop_assert!(placed.eigenvector_condition().is_some_and(f64::is_finite));
    }
}

#[test]
fn two_input_seat_plant_keeps_its_digits_at_fast_sampling() {
    let data = fixture("ctrl_place_mimo.json");
    for case in data["fast_sampling"].as_array().expect("fast_sampling") {
        let (a, b) = (matrix(&case["a"]), matrix(&case["b"]));
        let poles = complex_list(&case["poles"]);
        let placed = Place::default()
            .solve(&a, &b, &poles)
            .expect("controllable");
        // eigenvalues of A - B K without the identity part, so that only the gain is judged
        let n = a.nrows();
        let sigma = poles.iter().map(|p| p.re).sum::<f64>() / n as f64;
        let shifted = &a - DMatrix::identity(n, n) * sigma - &b * placed.gain();
        // p - sigma is exact (Sterbenz): compare in the shifted coordinates
        let eig: Vec<Complex<f64>> = shifted.complex_eigenvalues().iter().copied().collect();
        let targets: Vec<Complex<f64>> = poles.iter().map(|p| p - sigma).collect();
        let worst = match_error(&eig, &targets) / (1.0 - poles[0].re);
        let scipy = case["scipy_error_of_one_minus_z"].as_f64().expect("scipy");
        println!(
            "ts {}: error / (1 - z) {worst:.2e} (scipy {scipy:.2e})",
            case["ts"]
        );
        assert!(
            worst <= scipy.max(1e-12),
            "ts {}: {worst:e} vs scipy {scipy:e}",
            case["ts"]
        );
    }
}
