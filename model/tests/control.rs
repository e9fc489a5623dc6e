//! Digital control design: pole placement (the seed paper's seat controller and
//! s-plane designs at 0.5 ms down to 5 us), DLQR against python-control,
//! integral augmentation and controllability. Reference data in
//! fixtures/ctrl_seat.json and fixtures/ctrl_dlqr.json, made by
//! fixtures/make_ctrl_fixtures.py.

use lumped_model::control::{
    Place, augment_integral, dlqr, dlqr_cross, is_controllable, place, staircase,
};
use lumped_model::{Discretization, Error, StateSpace};
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;

mod common;
use common::{fixture, matrix, paper_seat_plant};

fn c(re: f64, im: f64) -> Complex<f64> {
    Complex::new(re, im)
}

/// The 2-DoF seat plant in the seed paper's realization (PAPER-NOTES.md,
/// Part 2), force input only, output the travel Y1 = X1 - X2.
fn seat_plant() -> StateSpace {
    paper_seat_plant()
        .select(&[0], &[0])
        .expect("valid indices")
}

/// ZOH samples of the seat plant, with one integrator of the travel.
fn seat_augmented(ts: f64) -> StateSpace {
    let sysd = seat_plant()
        .discretize(ts, Discretization::Zoh)
        .expect("zoh");
    augment_integral(&sysd, &[0]).expect("discrete")
}

#[test]
fn library_zoh_of_the_seat_matches_scipy() {
    let seat = fixture("ctrl_seat.json");
    assert!((matrix(&seat["a"]) - &seat_plant().a).amax() == 0.0);
    for sample in seat["samples"].as_array().expect("samples") {
        let ts = sample["ts"].as_f64().expect("ts");
        let sysd = seat_plant()
            .discretize(ts, Discretization::Zoh)
            .expect("zoh");
        let ad = matrix(&sample["ad"]);
        let bd = matrix(&sample["bd"]).columns(0, 1).into_owned();
        assert!((&sysd.a - &ad).amax() < 1e-13 * ad.amax(), "ts = {ts}: Ad");
        assert!((&sysd.b - &bd).amax() < 1e-12 * bd.amax(), "ts = {ts}: Bd");
    }
}

/// Places well-damped s-plane poles mapped with z = exp(s ts) and maps the
/// achieved ones back with s = ln(z) / ts; returns the largest error in rad/s.
fn s_plane_error(ts: f64) -> Result<f64, Error> {
    let targets = [
        c(-3.0, 4.0),
        c(-3.0, -4.0),
        c(-15.0, 20.0),
        c(-15.0, -20.0),
        c(-8.0, 0.0),
    ];
    let z: Vec<Complex<f64>> = targets.iter().map(|s| (s * ts).exp()).collect();
    let aug = seat_augmented(ts);
    let placed = Place::default().solve(&aug.a, &aug.b, &z)?;
    let mut worst = 0.0_f64;
    for (achieved, target) in placed.achieved_poles().iter().zip(&targets) {
        let s = achieved.ln() / ts;
        worst = worst.max((s - target).norm());
    }
    // the same check without the library's own eigenvalue path: nalgebra's
    // eigenvalues of A - I - B K (subtracting I is exact here), then z = 1 + w
    let n = aug.n_states();
    let w =
        (&aug.a - DMatrix::<f64>::identity(n, n) - &aug.b * placed.gain()).complex_eigenvalues();
    for target in &targets {
        let nearest = w
            .iter()
            .map(|w| ((c(1.0, 0.0) + w).ln() / ts - target).norm())
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(nearest);
    }
    Ok(worst)
}

#[test]
fn s_plane_poles_are_placed_to_1e_7_rad_per_s_at_three_sampling_times() -> Result<(), Error> {
    for ts in [5e-4, 5e-5, 5e-6] {
        let err = s_plane_error(ts)?;
        println!("ts = {ts:e} s: largest s-plane pole error {err:.3e} rad/s");
        assert!(err < 1e-7, "ts = {ts}: {err:e} rad/s");
    }
    Ok(())
}

#[test]
fn paper_gain_is_reproduced_to_all_printed_digits() -> Result<(), Error> {
    let seat = fixture("ctrl_seat.json");
    let ts = 5e-4;
    let plant = seat_plant().discretize(ts, Discretization::Zoh)?;
    // the three zeros of the sampled plant from force to travel, in double precision
    let re = seat["zeros_re"].as_array().expect("zeros");
    let im = seat["zeros_im"].as_array().expect("zeros");
    let zeros: Vec<Complex<f64>> = re
        .iter()
        .zip(im)
        .map(|(r, i)| c(r.as_f64().expect("re"), i.as_f64().expect("im")))
        .collect();
    let printed = [c(-0.9477, 0.0), c(0.9984, 0.0177), c(0.9984, -0.0177)];
    for (z, p) in zeros.iter().zip(&printed) {
        assert!((z - p).norm() < 1e-4, "zero {z} vs printed {p}");
    }
    let aug = augment_integral(&plant, &[0])?;
    let mut poles = zeros.clone();
    poles.extend([c(0.9992, 0.0), c(0.5, 0.0)]);
    let k = place(&aug.a, &aug.b, &poles)?;
    println!("paper design: K / 1e7 = {:.8}", k.clone() / 1e7);
    let printed_k = [0.1414, 0.0000, 2.5219, 0.0033, 5.7996];
    for (j, p) in printed_k.iter().enumerate() {
        let rounded = (k[(0, j)] / 1e7 * 1e4).round() / 1e4;
        assert!(
            (rounded - p).abs() < 1e-9,
            "K[{j}] / 1e7 = {} (printed {p})",
            k[(0, j)] / 1e7
        );
    }
    // and agrees with python-control's place far beyond the printed digits
    let reference = matrix(&seat["paper_gain"]);
    let rel = (&k - &reference).norm() / reference.norm();
    println!("paper design: |K - K_python-control| / |K| = {rel:.2e}");
    assert!(rel < 1e-7, "relative difference to python-control {rel:e}");
    Ok(())
}

#[test]
fn library_zeros_of_the_seat_match_python_control() -> Result<(), Error> {
    let seat = fixture("ctrl_seat.json");
    let plant = seat_plant().discretize(5e-4, Discretization::Zoh)?;
    let mut z = plant.zeros()?;
    z.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    let re = seat["zeros_re"].as_array().expect("zeros");
    let im = seat["zeros_im"].as_array().expect("zeros");
    let mut expected: Vec<Complex<f64>> = re
        .iter()
        .zip(im)
        .map(|(r, i)| c(r.as_f64().expect("re"), i.as_f64().expect("im")))
        .collect();
    expected.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    assert_eq!(z.len(), 3);
    for (a, b) in z.iter().zip(&expected) {
        assert!((a - b).norm() < 1e-9, "{a} vs {b}");
    }
    Ok(())
}

#[test]
fn place_rejects_unpaired_and_miscounted_poles_and_places_two_inputs() {
    let a = DMatrix::from_row_slice(2, 2, &[0.9, 0.1, 0.0, 0.8]);
    let b2 = DMatrix::identity(2, 2);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    // two inputs (once refused as unsupported): with B = I the closed loop is diag(0.1, 0.2)
    let k = place(&a, &b2, &[c(0.1, 0.0), c(0.2, 0.0)]).expect("multi-input placement");
    assert!((&a - &k - DMatrix::from_row_slice(2, 2, &[0.1, 0.0, 0.0, 0.2])).amax() < 1e-15);
    let err = place(&a, &b, &[c(0.1, 0.2), c(0.2, 0.0)]).unwrap_err();
    assert!(
        matches!(&err, Error::InvalidArgument { name: "poles", reason } if reason.contains("conjugate")),
        "{err}"
    );
    let err = place(&a, &b, &[c(0.1, 0.2), c(0.1, 0.3)]).unwrap_err();
    assert!(
        matches!(err, Error::InvalidArgument { name: "poles", .. }),
        "{err}"
    );
    let err = place(&a, &b, &[c(0.1, 0.0)]).unwrap_err();
    assert!(
        matches!(err, Error::InvalidArgument { name: "poles", .. }),
        "{err}"
    );
    let err = place(&a, &b, &[c(f64::NAN, 0.0), c(0.1, 0.0)]).unwrap_err();
    assert!(
        matches!(err, Error::InvalidArgument { name: "poles", .. }),
        "{err}"
    );
    let mut nan = a.clone();
    nan[(0, 1)] = f64::NAN;
    assert!(matches!(
        place(&nan, &b, &[c(0.1, 0.0), c(0.2, 0.0)]),
        Err(Error::NonFinite { what: "A", .. })
    ));
    assert!(matches!(
        place(&a, &DMatrix::zeros(3, 1), &[c(0.1, 0.0), c(0.2, 0.0)]),
        Err(Error::Shape { what: "B", .. })
    ));
}

#[test]
fn place_names_the_uncontrollable_eigenvalue() {
    // the mode at 0.7 is neither driven nor coupled to the driven one
    let a = DMatrix::from_row_slice(3, 3, &[0.9, 0.2, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.7]);
    let b = DMatrix::from_row_slice(3, 1, &[0.0, 1.0, 0.0]);
    let err = place(&a, &b, &[c(0.1, 0.0), c(0.2, 0.0), c(0.3, 0.0)]).unwrap_err();
    assert!(
        matches!(&err, Error::Uncontrollable { reason } if reason.contains("0.7000000000")),
        "{err}"
    );
}

#[test]
fn place_gives_the_companion_form_gain() -> Result<(), Error> {
    // x[k+1] = companion(a) x + e_n u: K = coefficients(target) - coefficients(open)
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(3, 3, &[
        0.0, 1.0, 0.0,
        0.0, 0.0, 1.0,
        0.2, -0.5, 1.1,
    ]);
    let b = DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]);
    // target (z - 0.5)(z^2 - 0.6 z + 0.25) = z^3 - 1.1 z^2 + 0.55 z - 0.125
    let k = place(&a, &b, &[c(0.5, 0.0), c(0.3, 0.4), c(0.3, -0.4)])?;
    // last row of A - bK: [0.2 - k0, -0.5 - k1, 1.1 - k2] = [0.125, -0.55, 1.1]
    let expected = [0.2 - 0.125, 0.55 - 0.5, 0.0];
    for (j, e) in expected.iter().enumerate() {
        assert!(
            (k[(0, j)] - e).abs() < 1e-14,
            "K[{j}] = {} vs {e}",
            k[(0, j)]
        );
    }
    Ok(())
}

#[test]
fn dlqr_matches_python_control() -> Result<(), Error> {
    for case in fixture("ctrl_dlqr.json")["cases"]
        .as_array()
        .expect("cases")
    {
        let name = case["name"].as_str().expect("name");
        let common::LqProblem { a, b, q, r, s } = common::lq_problem(case);
        let lqr = dlqr_cross(&a, &b, &q, &r, &s)?;
        let (k_ref, x_ref) = (matrix(&case["k"]), matrix(&case["x"]));
        let dk = (lqr.gain() - &k_ref).norm() / k_ref.norm();
        let dx = (lqr.x() - &x_ref).norm() / x_ref.norm();
        let res_ref = case["residual"].as_f64().expect("residual");
        let res_slycot = case["residual_slycot"].as_f64().expect("residual");
        println!(
            "{name}: |K - K_ref|/|K| {dk:.1e}, |X - X_ref|/|X| {dx:.1e}, residual {:.1e} (python-control: scipy {res_ref:.1e}, slycot {res_slycot:.1e})",
            lqr.residual()
        );
        assert!(dk < 1e-8 && dx < 1e-8, "{name}: {dk:e} {dx:e}");
        assert!(lqr.residual() <= (10.0 * res_ref).max(1e-15), "{name}");
        assert!(lqr.residual() <= res_slycot.max(1e-15), "{name}");
        let cl = &a - &b * lqr.gain();
        let radius = lqr
            .closed_loop_poles()
            .iter()
            .fold(0.0_f64, |m, p| m.max(p.norm()));
        assert!(radius < 1.0);
        assert!(
            (cl.trace() - lqr.closed_loop_poles().iter().map(|p| p.re).sum::<f64>()).abs() < 1e-10
        );
    }
    Ok(())
}

#[test]
fn dlqr_without_cross_term_equals_cross_with_zero() -> Result<(), Error> {
    let aug = seat_augmented(5e-4);
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1.0, 1e6, 1.0, 1e8]));
    let r = DMatrix::from_element(1, 1, 1e-6);
    let a = dlqr(&aug.a, &aug.b, &q, &r)?;
    let b = dlqr_cross(&aug.a, &aug.b, &q, &r, &DMatrix::zeros(5, 1))?;
    assert!((a.gain() - b.gain()).amax() == 0.0);
    Ok(())
}

#[test]
fn integral_augmentation_has_the_documented_structure() -> Result<(), Error> {
    let ts = 0.01;
    let sys = StateSpace::new_discrete(
        DMatrix::from_row_slice(2, 2, &[0.9, 0.1, 0.0, 0.8]),
        DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.5, 1.0]),
        DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
        DMatrix::from_row_slice(3, 2, &[0.0, 0.0, 0.0, 2.0, 0.0, 0.0]),
        ts,
    )?;
    let aug = augment_integral(&sys, &[1, 0])?;
    assert_eq!((aug.n_states(), aug.n_inputs(), aug.n_outputs()), (4, 2, 5));
    assert_eq!(aug.ts, Some(ts));
    // integrator of output 1 first: row 2 = [ts*C[1], 1, 0], B row = ts*D[1]
    let expected_a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.9, 0.1, 0.0, 0.0, 0.0, 0.8, 0.0, 0.0, 0.0, ts, 1.0, 0.0, ts, 0.0, 0.0, 1.0,
        ],
    );
    assert!((&aug.a - expected_a).amax() < 1e-16);
    let expected_b = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.5, 1.0, 0.0, 2.0 * ts, 0.0, 0.0]);
    assert!((&aug.b - expected_b).amax() < 1e-16);
    assert!(
        (aug.c.view((3, 2), (2, 2)).into_owned() - DMatrix::<f64>::identity(2, 2)).amax() == 0.0
    );
    assert!((aug.c.view((0, 0), (3, 2)).into_owned() - &sys.c).amax() == 0.0);
    assert!((aug.d.view((0, 0), (3, 2)).into_owned() - &sys.d).amax() == 0.0);
    assert!(aug.d.view((3, 0), (2, 2)).amax() == 0.0);
    Ok(())
}

#[test]
fn integral_augmentation_rejects_continuous_systems_and_bad_indices() {
    let cont = seat_plant();
    assert!(matches!(
        augment_integral(&cont, &[0]),
        Err(Error::InvalidArgument { name: "sys", .. })
    ));
    let disc = cont.discretize(5e-4, Discretization::Zoh).expect("zoh");
    assert!(matches!(
        augment_integral(&disc, &[1]),
        Err(Error::InvalidArgument {
            name: "outputs",
            ..
        })
    ));
    assert!(matches!(
        augment_integral(&disc, &[]),
        Err(Error::InvalidArgument {
            name: "outputs",
            ..
        })
    ));
    assert!(matches!(
        augment_integral(&disc, &[0, 0]),
        Err(Error::InvalidArgument {
            name: "outputs",
            ..
        })
    ));
}

#[test]
fn integral_augmentation_rejects_a_system_edited_into_a_bad_shape() -> Result<(), Error> {
    let mut sys = seat_plant().discretize(5e-4, Discretization::Zoh)?;
    sys.b = DMatrix::zeros(3, 1);
    assert!(matches!(
        augment_integral(&sys, &[0]),
        Err(Error::Shape { what: "B", .. })
    ));
    Ok(())
}

#[test]
fn staircase_of_a_pair_with_entries_beyond_1e154_is_scale_invariant() -> Result<(), Error> {
    // Their Frobenius norm overflows when squared; the rank tolerance must not.
    let k = 2f64.powi(540);
    let plant = seat_plant();
    assert_eq!(
        staircase(&(&plant.a * k), &(&plant.b * k))?.controllable_dim(),
        4
    );
    Ok(())
}

#[test]
fn sampled_seat_is_controllable_even_at_5_us() -> Result<(), Error> {
    for ts in [5e-4, 5e-5, 5e-6] {
        let aug = seat_augmented(ts);
        assert!(is_controllable(&aug.a, &aug.b)?, "ts = {ts}");
        let st = staircase(&aug.a, &aug.b)?;
        assert_eq!(st.block_sizes(), &[1, 1, 1, 1, 1]);
        // controller-Hessenberg form, reached orthogonally
        let u = st.transformation();
        assert!((u.transpose() * u - DMatrix::<f64>::identity(5, 5)).amax() < 1e-14);
        assert!((u.transpose() * &aug.a * u - st.a()).amax() < 1e-13);
        for i in 2..5 {
            for j in 0..i - 1 {
                assert!(st.a()[(i, j)] == 0.0);
            }
        }
        assert!(st.b().rows(1, 4).amax() == 0.0);
    }
    Ok(())
}

#[test]
fn staircase_finds_the_controllable_dimension() -> Result<(), Error> {
    // two inputs reaching a 3-dimensional subspace of a 4-state system
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        0.5, 1.0, 0.0, 0.0,
        0.0, 0.3, 0.0, 0.0,
        0.0, 0.0, 0.2, 0.0,
        0.0, 0.0, 0.0, 0.9,
    ]);
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    let st = staircase(&a, &b)?;
    assert_eq!(st.controllable_dim(), 3);
    assert_eq!(st.block_sizes(), &[2, 1]);
    let modes = st.uncontrollable_poles()?;
    assert_eq!(modes.len(), 1);
    assert!((modes[0].re - 0.9).abs() < 1e-15);
    assert!(!is_controllable(&a, &b)?);
    assert!(matches!(
        staircase(&a, &DMatrix::zeros(3, 2)),
        Err(Error::Shape { what: "B", .. })
    ));
    Ok(())
}

/// A random single-input pair and a random conjugate-closed pole set inside the unit disk.
fn random_placement() -> impl Strategy<Value = (DMatrix<f64>, DMatrix<f64>, Vec<Complex<f64>>)> {
    (1usize..=6).prop_flat_map(|n| {
        (
            prop::collection::vec(-1.0..1.0f64, n * n),
            prop::collection::vec(-1.0..1.0f64, n),
            prop::collection::vec((0.05..0.95f64, 0.0..std::f64::consts::PI), n),
        )
            .prop_map(move |(a, b, polar)| {
                let mut poles = Vec::with_capacity(n);
                for (r, phi) in polar {
                    if poles.len() + 2 <= n && phi > 1.0 {
                        poles.push(Complex::from_polar(r, phi));
                        poles.push(Complex::from_polar(r, -phi));
                    } else if poles.len() < n {
                        poles.push(Complex::new(r * phi.cos(), 0.0));
                    }
                }
                (
                    DMatrix::from_vec(n, n, a),
                    DMatrix::from_vec(n, 1, b),
                    poles,
                )
            })
    })
}

proptest! {
    #![proptest_config(common::proptest_config(48, 7))]

    #[test]
    fn random_placements_reach_the_requested_poles((a, b, poles) in random_placement()) {
        let placed = Place::default().solve(&a, &b, &poles);
        // a random pair is controllable, but it may be nearly uncontrollable;
        // then the check must say so instead of returning a wrong gain
        match placed {
            Ok(p) => prop_assert!(p.max_error() < 1e-4),
            Err(e) => prop_assert!(matches!(e, Error::Uncontrollable { .. }), "{}", e),
        }
        if let Ok(p) = Place::default().solve(&a, &b, &poles) {
            let cl = &a - &b * p.gain();
            let sum: f64 = poles.iter().map(|z| z.re).sum();
            prop_assert!((cl.trace() - sum).abs() < 1e-8 * (1.0 + p.gain().norm() * b.norm()));
        }
    }
}

#[test]
fn empty_state_space_places_nothing() -> Result<(), Error> {
    let k = place(&DMatrix::zeros(0, 0), &DMatrix::zeros(0, 1), &[])?;
    assert_eq!(k.shape(), (1, 0));
    Ok(())
}
