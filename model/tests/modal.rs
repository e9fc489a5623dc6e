//! Modal analysis: single-DoF and chain closed forms, scipy `eigh` and
//! python-control `damp` references, rigid-body modes, energy shares, errors.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use lumped_model::{Error, SecondOrderModel, SecondOrderSystem, StateSpace, modal};
use nalgebra::{DMatrix, DVector};
use serde_json::Value;

mod common;
use common::{fixture, matrix, single_dof};

fn vector(v: &Value) -> Vec<f64> {
    serde_json::from_value(v.clone()).unwrap()
}

/// Fixed-free chain of n masses m and n springs k (the first spring to the wall).
fn chain(n: usize, m: f64, k: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut kk = DMatrix::zeros(n, n);
    for i in 0..n {
        kk[(i, i)] = if i + 1 < n { 2.0 * k } else { k };
        if i + 1 < n {
            kk[(i, i + 1)] = -k;
            kk[(i + 1, i)] = -k;
        }
    }
    (DMatrix::from_diagonal_element(n, n, m), kk)
}

#[test]
fn single_dof_undamped_and_damped() {
    let (m, c, k) = (3.0, 4.2, 1200.0);
    let sys = single_dof(m, c, k);
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let modes = lumped_model::modal::undamped_of(&sys).unwrap();
    assert_relative_eq!(modes.angular_frequencies()[0], wn, max_relative = 1e-14);
    assert_relative_eq!(
        modes.frequencies_hz()[0],
        wn / (2.0 * PI),
        max_relative = 1e-14
    );
    assert_relative_eq!(modes.shapes()[(0, 0)], 1.0 / m.sqrt(), max_relative = 1e-14);

    let damped = modal::damped(&sys.physical().unwrap().a).unwrap();
    assert_eq!(damped.len(), 1);
    let mode = damped[0];
    assert_relative_eq!(mode.natural_frequency(), wn, max_relative = 1e-12);
    assert_relative_eq!(mode.damping_ratio(), zeta, max_relative = 1e-12);
    assert_relative_eq!(
        mode.eigenvalue().im,
        wn * (1.0 - zeta * zeta).sqrt(),
        max_relative = 1e-12
    );
    assert_relative_eq!(
        mode.time_constant().unwrap(),
        1.0 / (zeta * wn),
        max_relative = 1e-12
    );
    assert!(mode.is_oscillatory());
}

#[test]
fn fixed_free_chain_matches_the_closed_form() {
    let (m, k) = (2.5, 4.0e4);
    for n in [1, 2, 7, 60] {
        let (mm, kk) = chain(n, m, k);
        let modes = modal::undamped(&mm, &kk).unwrap();
        for j in 0..n {
            let expected =
                2.0 * (k / m).sqrt() * ((2 * j + 1) as f64 * PI / (2.0 * (2 * n + 1) as f64)).sin();
            assert_relative_eq!(
                modes.angular_frequencies()[j],
                expected,
                max_relative = 1e-11
            );
        }
    }
}

#[test]
fn modes_are_mass_orthonormal_and_diagonalize_stiffness() {
    let fx = fixture("so_eigh.json");
    for case in fx["cases"].as_array().unwrap() {
        let (m, k) = (matrix(&case["m"]), matrix(&case["k"]));
        let modes = modal::undamped(&m, &k).unwrap();
        let phi = modes.shapes();
        let n = m.nrows();
        let orth = phi.transpose() * &m * phi - DMatrix::<f64>::identity(n, n);
        assert!(
            orth.amax() < 1e-12,
            "{}: phi' M phi - I = {:e}",
            case["name"],
            orth.amax()
        );
        let w2 = DMatrix::from_diagonal(&modes.angular_frequencies().map(|w| w * w));
        let diag = phi.transpose() * &k * phi - &w2;
        assert!(
            diag.amax() < 1e-10 * w2.amax(),
            "{}: phi' K phi - W^2 = {:e}",
            case["name"],
            diag.amax()
        );
        let residual = &k * phi - &m * phi * &w2;
        assert!(
            residual.amax() < 1e-10 * k.amax(),
            "{}: K phi - M phi W^2 = {:e}",
            case["name"],
            residual.amax()
        );
    }
}

#[test]
fn undamped_modes_match_scipy_eigh() {
    let fx = fixture("so_eigh.json");
    for case in fx["cases"].as_array().unwrap() {
        let modes = modal::undamped(&matrix(&case["m"]), &matrix(&case["k"])).unwrap();
        let omega = DVector::from_vec(vector(&case["omega"]));
        assert_relative_eq!(
            modes.angular_frequencies().clone(),
            omega,
            max_relative = 1e-11
        );
        // shapes: same mass normalization and the same sign convention
        assert_relative_eq!(
            modes.shapes().clone(),
            matrix(&case["shapes"]),
            epsilon = 1e-9
        );
    }
}

#[test]
fn energy_shares_sum_to_one_and_locate_the_modes() {
    // body (100 kg) on a soft suspension, wheel (10 kg) on a stiff tyre
    let m = DMatrix::from_row_slice(2, 2, &[100.0, 0.0, 0.0, 10.0]);
    let k = DMatrix::from_row_slice(2, 2, &[1e4, -1e4, -1e4, 1e4 + 2e5]);
    let sys = SecondOrderSystem::new(m.clone(), DMatrix::zeros(2, 2), k.clone())
        .unwrap()
        .with_coordinate_names(["body", "wheel"])
        .unwrap();
    let modes = modal::undamped_of(&sys).unwrap();
    for j in 0..2 {
        assert_relative_eq!(modes.energy_shares().column(j).sum(), 1.0, epsilon = 1e-13);
    }
    // diagonal M: shares are m_i phi_ij^2 >= 0
    let phi = modes.shapes();
    assert_relative_eq!(
        modes.energy_share(0, 0).unwrap(),
        100.0 * phi[(0, 0)].powi(2),
        max_relative = 1e-13
    );
    assert!(
        modes.energy_share(0, 0).unwrap() > 0.95,
        "body bounce is mostly body"
    );
    assert_eq!(modes.dominant(0), Some(0));
    assert_eq!(modes.dominant(1), Some(1));
    assert_eq!(modes.dominant_name(0), Some("body"));
    assert_eq!(modes.mode_for_name("body").unwrap(), 0);
    assert_eq!(modes.mode_for_name("wheel").unwrap(), 1);
    assert_eq!(modes.mode_for(2), None);
    assert_eq!(modes.dominant(2), None);
    assert!(matches!(
        modes.mode_for_name("pitch"),
        Err(Error::UnknownName {
            kind: "coordinate",
            ..
        })
    ));
    // body bounce near sqrt(k_s / m_b) / 2 pi = 1.59 Hz (quarter-car estimate, within 5 %)
    let estimate = (1e4_f64 * 2e5 / (1e4 + 2e5) / 100.0).sqrt() / (2.0 * PI);
    assert_relative_eq!(modes.frequencies_hz()[0], estimate, max_relative = 0.05);
}

#[test]
fn energy_shares_with_a_coupled_mass_matrix_sum_to_one() {
    let fx = fixture("so_eigh.json");
    for case in fx["cases"].as_array().unwrap() {
        let m = matrix(&case["m"]);
        let modes = modal::undamped(&m, &matrix(&case["k"])).unwrap();
        let phi = modes.shapes();
        for j in 0..modes.len() {
            assert_relative_eq!(modes.energy_shares().column(j).sum(), 1.0, epsilon = 1e-12);
            let expected = phi.column(j).component_mul(&(&m * phi.column(j)));
            assert_relative_eq!(
                modes.energy_shares().column(j).into_owned(),
                expected,
                epsilon = 1e-14
            );
        }
    }
}

#[test]
fn rigid_body_modes_are_reported_at_zero_hertz() {
    // free-free chain of 4 masses: one rigid-body mode
    let n = 4;
    let (m, mut k) = chain(n, 1.5, 300.0);
    k[(0, 0)] = 300.0;
    let modes = modal::undamped(&m, &k).unwrap();
    assert_eq!(modes.angular_frequencies()[0].to_bits(), 0.0_f64.to_bits());
    assert!(modes.angular_frequencies()[1] > 1.0);
    // the rigid-body shape is uniform and mass-normalized: 1 / sqrt(total mass)
    let rigid = modes.shape(0).unwrap();
    for i in 0..n {
        assert_relative_eq!(rigid[i], 1.0 / (1.5 * n as f64).sqrt(), epsilon = 1e-10);
    }
    // free-free closed form: w_j = 2 sqrt(k/m) sin(j pi / (2 n))
    for j in 1..n {
        let expected = 2.0 * (300.0_f64 / 1.5).sqrt() * (j as f64 * PI / (2.0 * n as f64)).sin();
        assert_relative_eq!(
            modes.angular_frequencies()[j],
            expected,
            max_relative = 1e-11
        );
    }
    // two free masses, no springs at all: K = 0, both modes rigid
    let modes = modal::undamped(&DMatrix::identity(2, 2), &DMatrix::zeros(2, 2)).unwrap();
    assert_relative_eq!(modes.angular_frequencies().amax(), 0.0, epsilon = 0.0);
}

#[test]
fn indefinite_stiffness_is_an_error() {
    let m = DMatrix::identity(2, 2);
    let k = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1e-3]);
    assert_eq!(
        modal::undamped(&m, &k).unwrap_err(),
        Error::NotPositiveDefinite { what: "K" }
    );
}

#[test]
fn undamped_rejects_bad_input() {
    let i2 = DMatrix::<f64>::identity(2, 2);
    let singular = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
    assert_eq!(
        modal::undamped(&singular, &i2).unwrap_err(),
        Error::NotPositiveDefinite { what: "M" }
    );
    let err = modal::undamped(&i2, &DMatrix::identity(3, 3)).unwrap_err();
    assert!(matches!(err, Error::Shape { what: "K", .. }));
    let err = modal::undamped(&DMatrix::zeros(2, 3), &i2).unwrap_err();
    assert!(matches!(err, Error::Shape { what: "M", .. }));
    let err = modal::undamped(&DMatrix::zeros(0, 0), &DMatrix::zeros(0, 0)).unwrap_err();
    assert!(matches!(err, Error::Shape { what: "M", .. }));
    let mut nan = i2.clone();
    nan[(1, 0)] = f64::NAN;
    assert_eq!(
        modal::undamped(&i2, &nan).unwrap_err(),
        Error::NonFinite {
            what: "K",
            row: 1,
            col: 0
        }
    );
    assert_eq!(
        modal::undamped(&nan, &i2).unwrap_err(),
        Error::NonFinite {
            what: "M",
            row: 1,
            col: 0
        }
    );
    let asym = DMatrix::from_row_slice(2, 2, &[2.0, -1.0, -0.5, 1.0]);
    assert!(matches!(
        modal::undamped(&i2, &asym).unwrap_err(),
        Error::NotSymmetric { what: "K", .. }
    ));
    assert!(matches!(
        modal::undamped(&asym, &i2).unwrap_err(),
        Error::NotSymmetric { what: "M", .. }
    ));
}

/// Our modes against python-control's `damp`, which lists both members of a pair.
fn assert_damp_matches(modes: &[modal::DampedMode], reference: &Value) {
    let wn = vector(&reference["wn"]);
    let zeta = vector(&reference["zeta"]);
    let im = vector(&reference["poles_im"]);
    let mut expected: Vec<(f64, f64)> = wn
        .iter()
        .zip(&zeta)
        .zip(&im)
        .filter(|(_, im)| **im >= 0.0)
        .map(|((w, z), _)| (*w, *z))
        .collect();
    expected.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(modes.len(), expected.len());
    for (mode, (w, z)) in modes.iter().zip(&expected) {
        assert_relative_eq!(mode.natural_frequency(), *w, max_relative = 1e-9);
        assert_relative_eq!(
            mode.damping_ratio(),
            *z,
            max_relative = 1e-9,
            epsilon = 1e-12
        );
    }
}

#[test]
fn damped_modes_match_python_control_damp() {
    let fx = fixture("so_damp.json");
    let c = &fx["continuous"];
    let modes = modal::damped(&matrix(&c["a"])).unwrap();
    assert_damp_matches(&modes, c);
    // sorted by natural frequency: the pair at 26.6 rad/s, then the real poles at 37.7 and 273 rad/s
    assert!(
        modes
            .windows(2)
            .all(|w| w[0].natural_frequency() <= w[1].natural_frequency())
    );
    assert_eq!(modes.iter().filter(|m| m.is_oscillatory()).count(), 1);

    let d = &fx["discrete"];
    let ts = d["ts"].as_f64().unwrap();
    let dmodes = modal::damped_discrete(&matrix(&d["a"]), ts).unwrap();
    assert_damp_matches(&dmodes, d);
    // ZOH maps s to z = exp(s ts): the discrete modes are the continuous ones
    for (a, b) in modes.iter().zip(&dmodes) {
        assert_relative_eq!(
            a.natural_frequency(),
            b.natural_frequency(),
            max_relative = 1e-9
        );
        assert_relative_eq!(
            a.continuous_eigenvalue().re,
            b.continuous_eigenvalue().re,
            max_relative = 1e-9
        );
    }

    let neg = &fx["negative_real"];
    let nmodes = modal::damped_discrete(&matrix(&neg["a"]), neg["ts"].as_f64().unwrap()).unwrap();
    assert_damp_matches(&nmodes, neg);
    let nyquist = nmodes.iter().find(|m| m.eigenvalue().re < 0.0).unwrap();
    assert_relative_eq!(
        nyquist.continuous_eigenvalue().im,
        PI / 0.1,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        nyquist.continuous_eigenvalue().re,
        0.5_f64.ln() / 0.1,
        max_relative = 1e-12
    );
}

#[test]
fn damped_handles_special_poles() {
    // s = 0: natural frequency 0, damping ratio -1 (as MATLAB), no time constant
    let modes = modal::damped(&DMatrix::zeros(1, 1)).unwrap();
    assert_relative_eq!(modes[0].natural_frequency(), 0.0, epsilon = 0.0);
    assert_relative_eq!(modes[0].damping_ratio(), -1.0, epsilon = 0.0);
    assert_eq!(modes[0].time_constant(), None);
    // unstable real pole: damping ratio -1
    let modes = modal::damped(&DMatrix::from_element(1, 1, 2.0)).unwrap();
    assert_relative_eq!(modes[0].damping_ratio(), -1.0, epsilon = 1e-15);
    // deadbeat z = 0: infinite natural frequency, damping ratio 1
    let modes = modal::damped_discrete(&DMatrix::zeros(2, 2), 0.01).unwrap();
    assert_eq!(modes.len(), 2);
    assert!(modes[0].natural_frequency().is_infinite());
    assert_relative_eq!(modes[0].damping_ratio(), 1.0, epsilon = 0.0);
    assert_eq!(modes[0].time_constant(), Some(0.0));
    // empty matrix: no modes
    assert!(modal::damped(&DMatrix::zeros(0, 0)).unwrap().is_empty());
}

#[test]
fn damped_system_dispatches_on_the_sampling_time() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -100.0, -2.0]);
    let b = DMatrix::from_column_slice(2, 1, &[0.0, 1.0]);
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let sys = StateSpace::new(a.clone(), b.clone(), c.clone(), DMatrix::zeros(1, 1)).unwrap();
    assert_eq!(
        modal::damped_of(&sys).unwrap().modes(),
        modal::damped(&a).unwrap().as_slice()
    );
    let dsys = StateSpace::new_discrete(a.clone() * 0.01, b, c, DMatrix::zeros(1, 1), 0.5).unwrap();
    assert_eq!(
        modal::damped_of(&dsys).unwrap().modes(),
        modal::damped_discrete(&dsys.a, 0.5).unwrap().as_slice()
    );
}

#[test]
fn damped_rejects_bad_input() {
    assert!(matches!(
        modal::damped(&DMatrix::zeros(2, 3)).unwrap_err(),
        Error::Shape { what: "A", .. }
    ));
    let mut nan = DMatrix::<f64>::identity(2, 2);
    nan[(0, 1)] = f64::NAN;
    assert_eq!(
        modal::damped(&nan).unwrap_err(),
        Error::NonFinite {
            what: "A",
            row: 0,
            col: 1
        }
    );
    for ts in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = modal::damped_discrete(&DMatrix::identity(2, 2), ts).unwrap_err();
        assert!(matches!(err, Error::InvalidArgument { name: "ts", .. }));
    }
}

#[test]
fn undamped_model_carries_names_and_checks_the_model() {
    let (m, k) = chain(3, 1.0, 1.0);
    let sys = SecondOrderSystem::new(m, DMatrix::zeros(3, 3), k)
        .unwrap()
        .with_coordinate_names(["a", "b", "c"])
        .unwrap();
    let modes = modal::undamped_of(&sys).unwrap();
    assert_eq!(modes.coordinate_names().unwrap(), ["a", "b", "c"]);
    assert_eq!(modes, lumped_model::modal::undamped_of(&sys).unwrap());
    // the lowest mode of a fixed-free chain lives at the free end
    assert_eq!(modes.dominant_name(0), Some("c"));
    assert_eq!(modes.len(), 3);
}

#[test]
fn rigid_body_tolerance_separates_rounding_from_soft_modes() {
    let m = DMatrix::identity(3, 3);
    // a soft mode at 1e-5 of the highest frequency is resolved ...
    let soft = DMatrix::from_diagonal(&DVector::from_vec(vec![1e8, 1e-2, 5e7]));
    let modes = modal::undamped(&m, &soft).unwrap();
    assert_relative_eq!(modes.angular_frequencies()[0], 0.1, max_relative = 1e-12);
    // ... while a rounding-size negative eigenvalue is a rigid-body mode at 0 Hz
    let rounding = DMatrix::from_diagonal(&DVector::from_vec(vec![1e8, -1e-7, 5e7]));
    let modes = modal::undamped(&m, &rounding).unwrap();
    assert_eq!(modes.angular_frequencies()[0].to_bits(), 0.0_f64.to_bits());
    assert_eq!(modes.dominant(0), Some(1));
    // and a clearly negative one is refused
    let negative = DMatrix::from_diagonal(&DVector::from_vec(vec![1e8, -1e-2, 5e7]));
    assert_eq!(
        modal::undamped(&m, &negative).unwrap_err(),
        Error::NotPositiveDefinite { what: "K" }
    );
}

#[test]
fn an_overflowing_reduction_is_reported_as_non_finite() {
    // a mass of 1e-300 on a spring of 1e300: omega^2 = 1e600 overflows
    let m = DMatrix::from_diagonal(&DVector::from_vec(vec![1e-300, 1.0]));
    let k = DMatrix::from_diagonal(&DVector::from_vec(vec![1e300, 1.0]));
    assert!(matches!(
        modal::undamped(&m, &k),
        Err(Error::NonFinite { what: "M^-1 K", .. })
    ));
    // the same through the coupled-mass path
    let mut coupled = m.clone();
    coupled[(0, 1)] = 1e-301;
    coupled[(1, 0)] = 1e-301;
    assert!(matches!(
        modal::undamped(&coupled, &k),
        Err(Error::NonFinite { what: "M^-1 K", .. })
    ));
}

#[test]
fn diagonal_and_coupled_mass_paths_agree() {
    // the same diagonal M, once recognized as diagonal and once with an
    // off-diagonal entry too small to change the modes beyond rounding
    let (m, k) = chain(6, 2.0, 300.0);
    let diagonal = modal::undamped(&m, &k).unwrap();
    let mut nearly = m.clone();
    nearly[(0, 5)] = 1e-300;
    nearly[(5, 0)] = 1e-300;
    let coupled = modal::undamped(&nearly, &k).unwrap();
    assert_relative_eq!(
        diagonal.angular_frequencies().clone(),
        coupled.angular_frequencies().clone(),
        max_relative = 1e-13
    );
    assert_relative_eq!(
        diagonal.shapes().clone(),
        coupled.shapes().clone(),
        epsilon = 1e-12
    );
    assert_relative_eq!(
        diagonal.energy_shares().clone(),
        coupled.energy_shares().clone(),
        epsilon = 1e-12
    );
}

#[test]
fn fixed_free_chain_of_200_matches_the_closed_form() {
    // large enough for the faster eigensolver of large models: frequencies
    // omega_j = 2 sqrt(k/m) sin((2j+1) pi / (2(2n+1))), shapes
    // phi_ij proportional to sin((2j+1) pi (i+1) / (2n+1))
    let (n, m, k) = (200, 2.5, 4.0e4);
    let (mm, kk) = chain(n, m, k);
    let modes = modal::undamped(&mm, &kk).unwrap();
    let omega_max = 2.0 * (k / m).sqrt();
    for j in 0..n {
        let theta = (2 * j + 1) as f64 * PI / (2 * n + 1) as f64;
        let expected = omega_max * (theta / 2.0).sin();
        let w = modes.angular_frequencies()[j];
        // backward stable: omega^2 to a few eps of its largest value
        assert!(
            (w * w - expected * expected).abs() < 1e-13 * omega_max * omega_max,
            "mode {j}: omega = {w}, expected {expected}"
        );
        assert_relative_eq!(w, expected, max_relative = 1e-10);

        let exact = DVector::from_fn(n, |i, _| (theta * (i + 1) as f64).sin());
        let exact = &exact / (m * exact.norm_squared()).sqrt();
        let shape = modes.shapes().column(j);
        let sign = shape.dot(&exact).signum();
        let gap = (shape - &exact * sign).amax();
        assert!(gap < 1e-10 * exact.amax(), "mode {j}: shape off by {gap:e}");
        // sign convention: the largest-magnitude entry is positive
        assert!(shape[shape.iamax()] > 0.0, "mode {j}: sign convention");
    }
}
