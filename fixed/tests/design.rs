//! The compile-time design steps against the run-time implementations of
//! lumped-model and against the 50- and 60-digit references of its
//! fixtures (model/tests/fixtures).

use lumped_fixed::{dlqr, is_stable_discrete, zoh};
use lumped_model::control;
use lumped_model::{Discretization, StateSpace};
use nalgebra::{DMatrix, SMatrix};
use serde_json::Value;

fn fixture(name: &str) -> Value {
    let path = format!(
        "{}/../model/tests/fixtures/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("json")
}

/// A matrix stored as a list of rows.
fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect();
    let ncols = rows.first().map_or(0, Vec::len);
    DMatrix::from_fn(rows.len(), ncols, |i, j| rows[i][j])
}

fn fixed<const R: usize, const C: usize>(m: &DMatrix<f64>) -> SMatrix<f64, R, C> {
    assert_eq!(m.shape(), (R, C));
    SMatrix::from_column_slice(m.as_slice())
}

fn dynamic<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

/// Largest absolute error over the largest absolute entry of `want`.
fn relative_error(got: &DMatrix<f64>, want: &DMatrix<f64>) -> f64 {
    (got - want).amax() / want.amax()
}

#[test]
fn zoh_of_a_stiff_mount_matches_the_60_digit_reference_as_the_runtime_does() {
    // 18 t body on a 0.3 Hz mount carrying parts at 500 Hz and 5 kHz:
    // eigenvalues over ten decades, ts from 1e-4 to 1 s (up to ~40 squarings)
    let mut failures = Vec::new();
    for case in fixture("stiff_zoh.json")["cases"]
        .as_array()
        .expect("cases")
    {
        let (a, b) = (matrix(&case["a"]), matrix(&case["b"]));
        let ts = case["ts"].as_f64().expect("ts");
        let (ad_exact, bd_exact) = (matrix(&case["ad_exact"]), matrix(&case["bd_exact"]));
        let d = zoh(
            &fixed::<6, 6>(&a),
            &fixed::<6, 2>(&b),
            &SMatrix::<f64, 1, 6>::zeros(),
            &SMatrix::<f64, 1, 2>::zeros(),
            ts,
        );
        let sys = StateSpace::new(a, b, DMatrix::zeros(1, 6), DMatrix::zeros(1, 2)).expect("sys");
        let run = sys.discretize(ts, Discretization::Zoh).expect("zoh");
        let (ad, bd) = (dynamic(&d.a), dynamic(&d.b));
        let (err_ad, err_bd) = (
            relative_error(&ad, &ad_exact),
            relative_error(&bd, &bd_exact),
        );
        let (run_ad, run_bd) = (
            relative_error(&run.a, &ad_exact),
            relative_error(&run.b, &bd_exact),
        );
        let vs_run = relative_error(&ad, &run.a).max(relative_error(&bd, &run.b));
        println!(
            "ts = {ts:e}: const Ad {err_ad:.1e} Bd {err_bd:.1e}; run-time Ad {run_ad:.1e} Bd {run_bd:.1e}; const vs run-time {vs_run:.1e}"
        );
        // as accurate as the run-time exponential (within a factor 2 or 1e-15)
        if err_ad > (2.0 * run_ad).max(1e-15) || err_bd > (2.0 * run_bd).max(1e-15) {
            failures.push(format!(
                "ts = {ts:e}: Ad {err_ad:e} ({run_ad:e}), Bd {err_bd:e} ({run_bd:e})"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The const DLQR gain against `lumped_model::control::dlqr` for one case.
fn dlqr_case<const N: usize, const M: usize>(case: &Value) -> (f64, f64) {
    let (a, b, q, r) = (
        matrix(&case["a"]),
        matrix(&case["b"]),
        matrix(&case["q"]),
        matrix(&case["r"]),
    );
    let k = dlqr(
        &fixed::<N, N>(&a),
        &fixed::<N, M>(&b),
        &fixed::<N, N>(&q),
        &fixed::<M, M>(&r),
    );
    let run = control::dlqr(&a, &b, &q, &r).expect("run-time dlqr");
    let k_run = run.gain();
    let relative = |got: &DMatrix<f64>, want: &DMatrix<f64>| {
        let e = (got - want).amax();
        if want.amax() > 0.0 {
            e / want.amax()
        } else {
            e
        }
    };
    let vs_run = relative(&dynamic(&k), k_run);
    // the gain the 50-digit X gives
    let x = matrix(&case["x"]);
    let s = &r + b.transpose() * &x * &b;
    let k_ref = s.lu().solve(&(b.transpose() * &x * &a)).expect("solve");
    let vs_ref = relative(&dynamic(&k), &k_ref);
    (vs_run, vs_ref)
}

#[test]
fn dlqr_matches_the_runtime_dlqr_on_the_darex_cases_that_fit() {
    // the DAREX collection (Benner, Laub, Mehrmann) cases with R > 0 and no
    // cross term; the gain from the reference solution X (50 digits) as well
    let fx = fixture("ctrl_dare.json");
    let cases = fx["cases"].as_array().expect("cases");
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for case in cases {
        let name = case["name"].as_str().expect("name");
        let (n, m) = (matrix(&case["b"]).nrows(), matrix(&case["b"]).ncols());
        let (vs_run, vs_ref) = match (name, n, m) {
            ("darex01", 2, 1) | ("darex05", 2, 1) | ("darex12", 2, 1) => dlqr_case::<2, 1>(case),
            ("darex02", 2, 2) => dlqr_case::<2, 2>(case),
            ("darex06", 4, 2) | ("darex07", 4, 2) | ("pole_0_99999", 4, 2) => {
                dlqr_case::<4, 2>(case)
            }
            ("darex08", 4, 4) => dlqr_case::<4, 4>(case),
            ("darex09", 5, 2) => dlqr_case::<5, 2>(case),
            ("darex10", 6, 2) => dlqr_case::<6, 2>(case),
            ("darex11", 9, 3) => dlqr_case::<9, 3>(case),
            ("darex13", 3, 3) => dlqr_case::<3, 3>(case),
            ("darex14", 4, 1) => dlqr_case::<4, 1>(case),
            _ => continue,
        };
        report.push(format!(
            "{name}: vs run-time {vs_run:.1e}, vs 50-digit {vs_ref:.1e}"
        ));
        // darex12 is ill-conditioned (cond ~1e12 by design): both solvers
        // are then only as good as the problem allows
        let limit = if name == "darex12" { 1e-5 } else { 1e-9 };
        if vs_run.is_nan() || vs_run > limit {
            failures.push(format!("{name}: {vs_run:e} against the run-time gain"));
        }
    }
    println!("{}", report.join("\n"));
    assert_eq!(report.len(), 13, "{report:#?}");
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn dlqr_matches_the_runtime_on_the_slow_and_badly_scaled_dares() {
    // dare_stress.json: closed-loop poles at 0.9999 and 0.999999, weights
    // from 1e-8 to 1e8 (only the R > 0, Q >= 0 cases)
    let fx = fixture("dare_stress.json");
    let mut checked = 0;
    for case in fx["cases"].as_array().expect("cases") {
        let name = case["name"].as_str().expect("name");
        let (q, r) = (matrix(&case["q"]), matrix(&case["r"]));
        let positive = |m: &DMatrix<f64>| m.symmetric_eigenvalues().min() > 0.0;
        let semidefinite = q.symmetric_eigenvalues().min() >= 0.0;
        if !positive(&r) || !semidefinite || matrix(&case["s"]).amax() > 0.0 {
            continue;
        }
        let b = matrix(&case["b"]);
        if name.starts_with("graded") {
            // Q diag(1e-8, 1, 1e8), R diag(1e8, 1e-8): I + G H has condition
            // ~1e16 at the first doubling and the iterates lose every digit;
            // the residual and stability checks reject the result (in a
            // const item, a compile error) rather than return a wrong gain
            let caught = std::panic::catch_unwind(|| dlqr_case::<3, 2>(case));
            assert!(caught.is_err(), "{name}: expected the checks to reject it");
            println!("{name}: rejected by the checks");
            continue;
        }
        let (vs_run, vs_ref) = match (b.nrows(), b.ncols()) {
            (2, 1) => dlqr_case::<2, 1>(case),
            (3, 1) => dlqr_case::<3, 1>(case),
            (3, 2) => dlqr_case::<3, 2>(case),
            other => panic!("{name}: unexpected size {other:?}"),
        };
        println!("{name}: vs run-time {vs_run:.1e}, vs 50-digit {vs_ref:.1e}");
        assert!(vs_run <= 1e-9, "{name}: {vs_run:e}");
        checked += 1;
    }
    assert!(checked >= 8, "{checked}");
}

#[test]
fn stability_agrees_with_the_eigenvalues_away_from_the_circle() {
    // random 4x4 matrices scaled to spectral radii from 0.5 to 1.5 (a
    // linear congruential generator keeps the test deterministic)
    let mut seed: u64 = 12345;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    };
    let mut decided = 0;
    for trial in 0..200 {
        let a = DMatrix::from_fn(4, 4, |_, _| next());
        let radius = a
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let target = 0.5 + trial as f64 / 200.0;
        let a = a * (target / radius);
        let rho = a
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let got = is_stable_discrete(&fixed::<4, 4>(&a));
        if (rho - 1.0).abs() > 1e-6 {
            assert_eq!(got, rho < 1.0, "trial {trial}: radius {rho}");
            decided += 1;
        }
    }
    assert!(decided >= 198);
}

#[test]
fn stability_near_the_circle_is_decided_to_a_stated_margin() {
    // a rotation by 0.1 rad scaled to radius 1 - delta: non-real poles
    let rot = |r: f64| {
        let (s, c) = (0.1f64.sin(), 0.1f64.cos());
        SMatrix::<f64, 2, 2>::new(r * c, -r * s, r * s, r * c)
    };
    for delta in [1e-3, 1e-6, 1e-9, 1e-11] {
        assert!(is_stable_discrete(&rot(1.0 - delta)), "1 - {delta:e}");
    }
    // within rounding of the circle, on it, outside it: false
    for r in [1.0 - 1e-15, 1.0, 1.0 + 1e-12, 1.0 + 1e-3, 2.0] {
        assert!(!is_stable_discrete(&rot(r)), "radius {r}");
    }
    // a Jordan block at 0.999 is stable (strongly non-normal, P ~ 1e9)
    assert!(is_stable_discrete(&SMatrix::<f64, 2, 2>::new(
        0.999, 1.0, 0.0, 0.999
    )));
    assert!(!is_stable_discrete(&SMatrix::<f64, 2, 2>::new(
        f64::NAN,
        0.0,
        0.0,
        0.5
    )));
    assert!(is_stable_discrete(&SMatrix::<f64, 0, 0>::zeros()));
}

#[test]
fn dlqr_rejects_an_unweighted_unstable_mode_the_runtime_solves() {
    // x[k+1] = 1.5 x + u with Q = 0: the stabilizing solution is X = 1.25
    // (K = 1.5 X / (1 + X), the pole mirrored to 1 / 1.5); the doubling stays at X = 0
    let (a, b, q, r) = (
        DMatrix::from_element(1, 1, 1.5),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 0.0),
        DMatrix::from_element(1, 1, 1.0),
    );
    let run = control::dlqr(&a, &b, &q, &r).expect("run-time");
    let pole = 1.5 - run.gain()[(0, 0)];
    assert!((pole - 1.0 / 1.5).abs() < 1e-12, "{pole}");
    let caught = std::panic::catch_unwind(|| {
        dlqr(
            &fixed::<1, 1>(&a),
            &fixed::<1, 1>(&b),
            &fixed::<1, 1>(&q),
            &fixed::<1, 1>(&r),
        )
    });
    assert!(caught.is_err());
}
