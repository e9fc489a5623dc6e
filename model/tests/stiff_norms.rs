//! Norms, Lyapunov solutions and frequency responses of systems whose poles
//! spread over many decades, against closed forms and the 60-digit
//! references of `fixtures/make_stiff_norms_fixtures.py`.

use lumped_model::control::{lyap, lyap_factor};
use lumped_model::{Error, OutputMap, SecondOrderModel, SecondOrderSystem, StateSpace};
use nalgebra::{Complex, DMatrix, DVector};

mod common;
use common::{fixture, matrix};

fn diagonal(poles: &[f64]) -> StateSpace {
    let n = poles.len();
    StateSpace::new(
        DMatrix::from_diagonal(&DVector::from_column_slice(poles)),
        DMatrix::identity(n, n),
        DMatrix::identity(n, n),
        DMatrix::zeros(n, n),
    )
    .expect("valid")
}

/// `max_ij |x_ij - y_ij| / sqrt(y_ii y_jj)`: the error of a Gramian or a
/// covariance entry relative to the variances it couples.
fn graded_error(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    let mut worst = 0.0_f64;
    for i in 0..y.nrows() {
        for j in 0..y.ncols() {
            let scale = (y[(i, i)] * y[(j, j)]).sqrt();
            worst = worst.max((x[(i, j)] - y[(i, j)]).abs() / scale);
        }
    }
    worst
}

#[test]
fn a_slow_and_a_fast_real_pole_have_their_closed_form_norms() -> Result<(), Error> {
    // G = diag(1 / (s + 1e-3), 1 / (s + 1e10)): P = diag(1 / 2e-3, 1 / 2e10)
    let sys = diagonal(&[-1e-3, -1e10]);
    let h2 = sys.h2_norm()?;
    let want = (500.0_f64 + 5e-11).sqrt();
    assert!((h2 / want - 1.0).abs() < 4e-16, "H2 {h2:e}");
    let y = sys.covariance(&DMatrix::identity(2, 2))?;
    assert!((y[(0, 0)] / 500.0 - 1.0).abs() < 4e-16, "{y}");
    assert!((y[(1, 1)] / 5e-11 - 1.0).abs() < 4e-16, "{y}");
    assert!(y[(0, 1)].abs() < 1e-300);
    let x = lyap(&sys.a, &DMatrix::identity(2, 2))?;
    assert!((x[(0, 0)] / 500.0 - 1.0).abs() < 4e-16 && (x[(1, 1)] / 5e-11 - 1.0).abs() < 4e-16);
    let u = lyap_factor(&sys.a, &DMatrix::identity(2, 2))?;
    let x = &u * u.transpose();
    assert!((x[(0, 0)] / 500.0 - 1.0).abs() < 1e-15 && (x[(1, 1)] / 5e-11 - 1.0).abs() < 1e-15);
    let (peak, omega) = sys.hinf_norm()?;
    assert!((peak / 1000.0 - 1.0).abs() < 1e-15, "{peak}");
    assert!(omega.abs() < 1e-300);
    // the same spread over 18 decades
    let sys = diagonal(&[-1e-8, -1e10]);
    assert!((sys.h2_norm()? / (0.5e8_f64 + 0.5e-10).sqrt() - 1.0).abs() < 4e-16);
    assert!((sys.hinf_norm()?.0 / 1e8 - 1.0).abs() < 1e-15);
    Ok(())
}

#[test]
fn marginal_poles_of_stiff_systems_are_still_unstable() {
    // an undamped mode at 1 rad/s next to a pole at -1e10
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(3, 3, &[
        0.0, 1.0, 0.0,
        -1.0, 0.0, 0.0,
        0.0, 0.0, -1e10,
    ]);
    let sys = StateSpace::new(
        a.clone(),
        DMatrix::from_element(3, 1, 1.0),
        DMatrix::from_element(1, 3, 1.0),
        DMatrix::zeros(1, 1),
    )
    .expect("valid");
    assert!(matches!(sys.h2_norm(), Err(Error::Unstable { .. })));
    assert!(matches!(sys.hinf_norm(), Err(Error::Unstable { .. })));
    assert!(matches!(
        lyap_factor(&a, &DMatrix::from_element(3, 1, 1.0)),
        Err(Error::Unstable { .. })
    ));
    // a pole at 0, and one whose real part is 1e-20 of its modulus, beside
    // a fast stable pole
    for slow in [0.0, -1e-20] {
        let mut osc = a.clone();
        osc[(0, 0)] = slow;
        osc[(1, 1)] = slow;
        let sys = diagonal(&[0.0, -1e10]);
        assert!(matches!(
            sys.covariance(&DMatrix::identity(2, 2)),
            Err(Error::Unstable { pole, .. }) if pole == Complex::new(0.0, 0.0)
        ));
        let sys = StateSpace::new(
            osc,
            DMatrix::from_element(3, 1, 1.0),
            DMatrix::from_element(1, 3, 1.0),
            DMatrix::zeros(1, 1),
        )
        .expect("valid");
        assert!(
            matches!(sys.h2_norm(), Err(Error::Unstable { .. })),
            "{slow}"
        );
    }
    // the solver itself: eigenvalues 1e-3 and -1e-3 sum to zero
    let a = DMatrix::from_diagonal(&DVector::from_column_slice(&[1e-3, -1e-3, -1e10]));
    assert!(matches!(
        lyap(&a, &DMatrix::identity(3, 3)),
        Err(Error::Singular { .. })
    ));
}

/// The mount model of the fixture case as a second-order system, body force
/// to the velocities the case's `C` selects.
fn mount_model(case: &serde_json::Value) -> SecondOrderSystem {
    let c = matrix(&case["c"]);
    let p = c.nrows();
    let mut out = OutputMap::zeros(p, 2, 0, 1);
    for i in 0..p {
        for j in 0..2 {
            out.v[(i, j)] = c[(i, 2 + j)];
        }
    }
    let names: Vec<String> = (0..p).map(|i| format!("v{i}")).collect();
    SecondOrderSystem::new(
        matrix(&case["m"]),
        matrix(&case["damping"]),
        matrix(&case["k"]),
    )
    .and_then(|s| s.with_force_inputs(["f"], DMatrix::from_column_slice(2, 1, &[1.0, 0.0])))
    .and_then(|s| s.with_outputs(names, out))
    .expect("valid model")
}

#[test]
fn stiff_mounts_match_sixty_digit_references() -> Result<(), Error> {
    let fx = fixture("stiff_norms.json");
    for (index, case) in fx["systems"].as_array().expect("cases").iter().enumerate() {
        let name = case["name"].as_str().expect("name");
        let (a, b, c) = (matrix(&case["a"]), matrix(&case["b"]), matrix(&case["c"]));
        let d = DMatrix::zeros(c.nrows(), b.ncols());
        let sys = StateSpace::new(a.clone(), b.clone(), c.clone(), d)?;
        let mut systems = vec![("fixture", sys)];
        if case.get("m").is_some() {
            // the realizations of the second-order model carry the same
            // f64 matrices, up to the rounding of M^-1 K and M^-1 C
            let model = mount_model(case);
            let realized = if index == 0 {
                model.physical()?
            } else {
                model.proper()?
            };
            let err = (&realized.a - &a).abs().max() / a.amax();
            assert!(err < 1e-15, "{name}: realization A differs by {err:e}");
            systems.push(("realization", realized));
        }
        let (p_want, y_want) = (matrix(&case["p"]), matrix(&case["y"]));
        let h2_want = case["h2"].as_f64().expect("h2");
        let hinf_want = case["hinf"].as_f64().expect("hinf");
        let omega_want = case["hinf_omega"].as_f64().expect("omega");
        for (how, sys) in &systems {
            let h2 = sys.h2_norm()?;
            let y = sys.covariance(&DMatrix::identity(1.max(sys.n_inputs()), sys.n_inputs()))?;
            let (peak, omega) = sys.hinf_norm()?;
            let h2_err = (h2 / h2_want - 1.0).abs();
            let y_err = graded_error(&y, &y_want);
            let hinf_err = (peak / hinf_want - 1.0).abs();
            eprintln!(
                "{name} ({how}): H2 {h2_err:.1e}, covariance {y_err:.1e}, Hinf {hinf_err:.1e} \
                 (SciPy: H2 {:.1e})",
                case["scipy_err_h2"].as_f64().expect("scipy")
            );
            // measured: H2 and covariance 2.2e-16 or 0 for every case (before
            // the exact-residual refinement: 5.9e-11 and 1.2e-10 at 1.8 N/m,
            // 1.7e-6 and 6.6e-6 at 0.18 N/m); Hinf 1.9e-10 and 3.8e-11, 1.4e-9
            // (the gains of the Hessenberg frequency response), 0. SciPy's
            // H2: 1.0e-5, 2.5e-3.
            let (tol_h2, tol_y, tol_hinf) = [
                (2e-15, 2e-15, 1e-9),
                (2e-15, 2e-15, 1e-8),
                (2e-15, 2e-15, 1e-15),
            ][index];
            assert!(
                h2_err < tol_h2,
                "{name} ({how}): H2 {h2:e}, error {h2_err:e}"
            );
            assert!(y_err < tol_y, "{name} ({how}): covariance error {y_err:e}");
            assert!(
                hinf_err < tol_hinf,
                "{name} ({how}): Hinf {peak:e}, error {hinf_err:e}"
            );
            if omega_want == 0.0 {
                assert!(omega.abs() < 1e-300);
            } else {
                assert!(
                    (omega / omega_want - 1.0).abs() < 1e-5,
                    "{name}: {omega} vs {omega_want}"
                );
            }
        }
        let p = lyap(&a, &(&b * b.transpose()))?;
        let p_err = graded_error(&p, &p_want);
        let u = lyap_factor(&a, &b)?;
        let pf_err = graded_error(&(&u * u.transpose()), &p_want);
        eprintln!(
            "{name}: lyap {p_err:.1e}, lyap_factor {pf_err:.1e} (SciPy {:.1e} of max |P|)",
            case["scipy_err_p"].as_f64().expect("scipy")
        );
        // lyap: 1.1e-16, 2.2e-16, 0. lyap_factor (Hammarling, no
        // refinement) 3.1e-7 and 8.1e-6: the position entries of P hang on
        // the soft stiffness, the difference K_11 + K_12 of two entries of
        // A 1e9 larger, which the Schur form's rounding moves
        let tol = [3e-6, 3e-5, 1e-15][index];
        assert!(p_err < 2e-15, "{name}: Gramian error {p_err:e}");
        assert!(pf_err < tol, "{name}: factor error {pf_err:e}");
    }
    Ok(())
}

/// `1 / (s - p)` for a real pole `p` at `s = j omega`.
fn first_order(p: f64, omega: f64) -> Complex<f64> {
    Complex::new(1.0, 0.0) / Complex::new(-p, omega)
}

#[test]
fn widely_spread_poles_have_a_response_at_zero() -> Result<(), Error> {
    // A has condition number 1e16, G(0) = diag(1e8, 1e-8)
    let poles = [-1e-8, -1e8];
    let sys = diagonal(&poles);
    let omega = [0.0, 1e-8, 1.0, 1e8, 1e12];
    let fr = sys.frequency_response(&omega)?;
    for (k, &w) in omega.iter().enumerate() {
        for (i, &p) in poles.iter().enumerate() {
            let want = first_order(p, w);
            let got = fr.at(k)[(i, i)];
            assert!(
                (got - want).norm() <= 4e-16 * want.norm(),
                "{w}: {got} vs {want}"
            );
        }
    }
    let g = sys.dc_gain()?;
    assert!((g[(0, 0)] / 1e8 - 1.0).abs() < 4e-16 && (g[(1, 1)] / 1e-8 - 1.0).abs() < 4e-16);
    assert!(g[(0, 1)].abs() < 1e-300 && g[(1, 0)].abs() < 1e-300);

    // 100 poles from -1e-6 to -1e8, by rows (B = C = I) and by columns (one
    // input to every state, p > m)
    let poles: Vec<f64> = (0..100)
        .map(|i| -(10f64.powf(-6.0 + 14.0 * f64::from(i) / 99.0)))
        .collect();
    let sys = diagonal(&poles);
    let columns = StateSpace::new(
        sys.a.clone(),
        DMatrix::from_element(100, 1, 1.0),
        DMatrix::identity(100, 100),
        DMatrix::zeros(100, 1),
    )?;
    let omega = [0.0, 1e-6, 1.0, 1e3, 1e8];
    let rows = sys.frequency_response(&omega)?;
    let cols = columns.frequency_response(&omega)?;
    let mut worst = 0.0_f64;
    for (k, &w) in omega.iter().enumerate() {
        for (i, &p) in poles.iter().enumerate() {
            let want = first_order(p, w);
            for got in [rows.at(k)[(i, i)], cols.at(k)[(i, 0)]] {
                worst = worst.max((got - want).norm() / want.norm());
            }
        }
    }
    assert!(worst < 1e-15, "100 poles: relative error {worst:e}");
    let g = sys.dc_gain()?;
    for (i, &p) in poles.iter().enumerate() {
        assert!((g[(i, i)] * -p - 1.0).abs() < 4e-16, "{i}: {}", g[(i, i)]);
    }
    // the H-infinity norm of the first system peaks at 0
    let (peak, omega) = diagonal(&[-1e-8, -1e8]).hinf_norm()?;
    assert!(
        (peak / 1e8 - 1.0).abs() < 1e-15 && omega.abs() < 1e-300,
        "{peak} at {omega}"
    );
    Ok(())
}

#[test]
fn a_sweep_through_an_undamped_mode_names_only_that_frequency() {
    // x'' + 4 x = u: a pole at 2 rad/s; 0 and 1e-8 stay regular beside a
    // pole at -1e10
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(3, 3, &[
        0.0, 1.0, 0.0,
        -4.0, 0.0, 0.0,
        0.0, 0.0, -1e10,
    ]);
    let sys = StateSpace::new(
        a,
        DMatrix::from_column_slice(3, 1, &[0.0, 1.0, 1.0]),
        DMatrix::from_row_slice(1, 3, &[1.0, 0.0, 1.0]),
        DMatrix::zeros(1, 1),
    )
    .expect("valid");
    let omega = [0.0, 1.0, 2.0, 3.0];
    let err = sys.frequency_response(&omega).unwrap_err();
    assert_eq!(
        err,
        Error::SingularFrequencies {
            what: "sI - A",
            indices: vec![2],
            omega: vec![2.0],
            regular: 3,
        }
    );
    assert!(
        err.to_string()
            .contains("the other 3 frequencies are regular"),
        "{err}"
    );
    // the rest of the sweep, without it
    let fr = sys.frequency_response(&[0.0, 1.0, 3.0]).expect("regular");
    for (k, w) in [0.0_f64, 1.0, 3.0].into_iter().enumerate() {
        let want = 1.0 / (4.0 - w * w) + first_order(-1e10, w);
        let got = fr.at(k)[(0, 0)];
        assert!(
            (got - want).norm() < 1e-15 * want.norm(),
            "{w}: {got} vs {want}"
        );
    }
    // two singular frequencies are both named; the second-order path alike
    assert!(matches!(
        sys.frequency_response(&[2.0, 1.0, 2.0]),
        Err(Error::SingularFrequencies { indices, regular: 1, .. }) if indices == [0, 2]
    ));
    let one = |v| DMatrix::from_element(1, 1, v);
    let mut out = OutputMap::zeros(1, 1, 0, 1);
    out.q[(0, 0)] = 1.0;
    let model = SecondOrderSystem::new(one(1.0), one(0.0), one(4.0))
        .and_then(|s| s.with_force_inputs(["u"], one(1.0)))
        .and_then(|s| s.with_outputs(["x"], out))
        .expect("valid");
    assert_eq!(
        model.frequency_response(&omega).unwrap_err(),
        Error::SingularFrequencies {
            what: "K - w^2 M + j w C",
            indices: vec![2],
            omega: vec![2.0],
            regular: 3,
        }
    );
}

#[test]
fn a_fast_sampled_mode_keeps_its_digits() -> Result<(), Error> {
    // a 1 Hz mode sampled at 1 GHz: A = I + O(1e-9), z = 1 + O(1e-9)
    let fx = fixture("stiff_norms.json");
    for case in fx["discrete"].as_array().expect("cases") {
        let name = case["name"].as_str().expect("name");
        let ts = case["ts"].as_f64().expect("ts");
        let (a, b, c) = (matrix(&case["a"]), matrix(&case["b"]), matrix(&case["c"]));
        let sys = StateSpace::new_discrete(a, b, c, DMatrix::zeros(1, 1), ts)?;
        let omega: Vec<f64> = case["omega"]
            .as_array()
            .expect("omega")
            .iter()
            .map(|w| w.as_f64().expect("omega"))
            .collect();
        let want = common::complex_list(&case["g"]);
        let fr = sys.frequency_response(&omega)?;
        let mut worst = 0.0_f64;
        for (k, want) in want.iter().enumerate() {
            worst = worst.max((fr.at(k)[(0, 0)] - want).norm() / want.norm());
        }
        let numpy = case["numpy_rel_err"]
            .as_array()
            .expect("errors")
            .iter()
            .map(|e| e.as_f64().expect("error"))
            .fold(0.0, f64::max);
        eprintln!("{name}: relative error {worst:.1e} (numpy with z = exp(j w ts): {numpy:.1e})");
        assert!(worst < 1e-12, "{name}: relative error {worst:e}");
        // the static gain is G(z = 1), the first frequency
        let g = sys.dc_gain()?;
        let err = (g[(0, 0)] - want[0].re).abs() / want[0].norm();
        assert!(
            err < 1e-12,
            "{name}: dc gain {} vs {}, {err:e}",
            g[(0, 0)],
            want[0]
        );
        // and the H-infinity norm is reached near the mode
        let (peak, _) = sys.hinf_norm()?;
        let best = want.iter().map(|g| g.norm()).fold(0.0, f64::max);
        assert!(peak >= best * (1.0 - 1e-12), "{name}: {peak} below {best}");
    }
    Ok(())
}

#[test]
fn a_floating_body_on_a_stiff_part_is_unstable_in_every_realization() -> Result<(), Error> {
    // no mount: the body floats, a pole at exactly 0 in exact arithmetic,
    // which the QR iteration puts at -6.5e-9 (1e9 N/m) or +1.6e-8
    // (4.9e9 N/m) beside the part's poles of modulus 3e4
    for k_part in [1e9_f64, 3e9, 4.9e9, 7e9] {
        let c_part = 0.04 * (k_part * 5.0).sqrt();
        let m = DMatrix::from_row_slice(2, 2, &[18000.0, 0.0, 0.0, 5.0]);
        let k = DMatrix::from_row_slice(2, 2, &[k_part, -k_part, -k_part, k_part]);
        let c = DMatrix::from_row_slice(2, 2, &[36.0 + c_part, -c_part, -c_part, c_part]);
        let mut out = OutputMap::zeros(1, 2, 0, 1);
        out.q[(0, 0)] = 1.0; // the body's position sees the rigid mode
        out.v[(0, 1)] = 1.0;
        let sys = SecondOrderSystem::new(m, c, k)?
            .with_force_inputs(["f"], DMatrix::from_column_slice(2, 1, &[1.0, 0.0]))?
            .with_outputs(["y"], out)?
            .physical()?;
        let dual = StateSpace::new(
            sys.a.transpose(),
            sys.c.transpose(),
            sys.b.transpose(),
            sys.d.clone(),
        )?;
        for s in [sys, dual] {
            assert!(
                matches!(s.h2_norm(), Err(Error::Unstable { .. })),
                "{k_part:e}: {:?}",
                s.h2_norm()
            );
            assert!(matches!(
                s.covariance(&DMatrix::identity(1, 1)),
                Err(Error::Unstable { .. })
            ));
            assert!(matches!(s.hinf_norm(), Err(Error::Unstable { .. })));
            assert!(matches!(
                lyap_factor(&s.a, &s.b),
                Err(Error::Unstable { .. })
            ));
        }
    }
    Ok(())
}

/// Covariance and H2 are linear in `W` and in `(B, D)`: a noise intensity
/// near `f64::MAX`, or a tiny `B`, is solved after an exact power-of-two
/// scaling. The fuzz found `W = diag(0, 6.7e299)` on a pole at -1.25e-8
/// giving `Ok(NaN)` (the state covariance overflowed, and `C = 0` times it).
#[test]
fn covariance_and_h2_scale_the_noise_and_refuse_only_what_overflows() -> Result<(), Error> {
    let one = |v| DMatrix::from_element(1, 1, v);
    let a = -1.250_930_668_021_093_3e-8;
    let blind = StateSpace::new(
        one(a),
        DMatrix::from_row_slice(1, 2, &[0.0, 9.931_740_623_906_29]),
        one(0.0),
        DMatrix::zeros(1, 2),
    )?;
    let w = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 6.737_013_879_483_703e299]);
    assert_eq!(blind.covariance(&w)?[(0, 0)].abs().to_bits(), 0);
    // y = x, x' = a x + b v: variance b^2 W / (2 |a|), here 1e-300 * 2^-k scales
    let seen = StateSpace::new(one(-2.0), one(1.0), one(1.0), one(0.0))?;
    for w in [1e-310, 1e-300, 1.0, 1e300, f64::MAX / 2.0] {
        let y = seen.covariance(&one(w))?[(0, 0)];
        assert!((y / (w / 4.0) - 1.0).abs() < 1e-15, "{w}: {y:e}");
    }
    // beyond f64: 2 |a| below 1 makes the variance exceed MAX
    let slow = StateSpace::new(one(-0.25), one(1.0), one(1.0), one(0.0))?;
    assert!(matches!(
        slow.covariance(&one(f64::MAX)),
        Err(Error::Unsupported { .. })
    ));
    // H2 = |b| / sqrt(2 |a|) for B from 1e-200 to 1e200
    for b in [1e-200, 1.0, 1e200] {
        let sys = StateSpace::new(one(-2.0), one(b), one(1.0), one(0.0))?;
        assert!((sys.h2_norm()? / (b / 2.0) - 1.0).abs() < 1e-15, "{b}");
    }
    let huge = StateSpace::new(one(-1e-10), one(1e300), one(1e10), one(0.0))?;
    assert!(matches!(huge.h2_norm(), Err(Error::Unsupported { .. })));
    Ok(())
}
