//! Poles, DC gain and the structural transformations of `StateSpace`.

use lumped_model::{Discretization, Error, StateSpace};
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;

mod common;
use common::square_matrix;

/// `m x'' + c x' + k x = u`, states `[x, x']`, output `x`.
fn oscillator(m: f64, c: f64, k: f64) -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / m, -c / m]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / m]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .expect("valid system")
}

/// Two inputs, three outputs, three states, `D ≠ 0`.
fn mimo() -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(3, 3, &[-1.0, 2.0, 0.0, 0.0, -3.0, 1.0, 0.5, 0.0, -2.0]),
        DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 2.0, 1.0, 1.0]),
        DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0]),
        DMatrix::from_row_slice(3, 2, &[0.0, 0.1, 0.2, 0.0, 0.0, 0.3]),
    )
    .expect("valid system")
}

fn close(x: Complex<f64>, y: Complex<f64>, tol: f64) -> bool {
    (x - y).norm() <= tol
}

// ---------------------------------------------------------------- poles

#[test]
fn poles_of_a_damped_oscillator_are_an_exact_conjugate_pair() -> lumped_model::Result<()> {
    let (m, c, k) = (61.0_f64, 2475.0_f64, 49_340.0_f64);
    let p = oscillator(m, c, k).poles()?;
    let sigma = c / (2.0 * m);
    let wd = (k / m - sigma * sigma).sqrt();
    assert_eq!(p.len(), 2);
    assert!(
        close(p[0], Complex::new(-sigma, -wd), 1e-12 * sigma),
        "{p:?}"
    );
    assert_eq!(p[1], p[0].conj());
    Ok(())
}

#[test]
fn poles_are_sorted_by_real_then_imaginary_part() -> lumped_model::Result<()> {
    // Block diagonal: -3, 2, -1 ± 4i, -1 (same real part as the pair).
    let mut a = DMatrix::zeros(5, 5);
    a[(0, 0)] = -3.0;
    a[(1, 1)] = 2.0;
    a[(2, 2)] = -1.0;
    a[(2, 3)] = 4.0;
    a[(3, 2)] = -4.0;
    a[(3, 3)] = -1.0;
    a[(4, 4)] = -1.0;
    let sys = StateSpace::new(
        a,
        DMatrix::zeros(5, 1),
        DMatrix::zeros(1, 5),
        DMatrix::zeros(1, 1),
    )?;
    let p = sys.poles()?;
    let expected = [
        Complex::new(-3.0, 0.0),
        Complex::new(-1.0, -4.0),
        Complex::new(-1.0, 0.0),
        Complex::new(-1.0, 4.0),
        Complex::new(2.0, 0.0),
    ];
    assert_eq!(p.len(), expected.len());
    for (got, want) in p.iter().zip(expected) {
        assert!(close(*got, want, 1e-13), "{p:?}");
    }
    Ok(())
}

#[test]
fn poles_of_a_cyclic_permutation_are_the_roots_of_unity() -> lumped_model::Result<()> {
    // The plain Francis iteration cycles on these matrices for n >= 4; the
    // retry after an orthogonal similarity must find every root.
    for n in [3, 4, 6, 8] {
        let a = DMatrix::from_fn(n, n, |i, j| if (i + 1) % n == j { 1.0 } else { 0.0 });
        let sys = StateSpace::new_discrete(
            a,
            DMatrix::zeros(n, 1),
            DMatrix::zeros(1, n),
            DMatrix::zeros(1, 1),
            0.1,
        )?;
        let p = sys.poles()?;
        assert_eq!(p.len(), n);
        for k in 0..n {
            let root = Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64);
            assert!(
                p.iter().any(|z| close(*z, root, 1e-12)),
                "{root} missing from {p:?}"
            );
        }
    }
    Ok(())
}

#[test]
fn poles_of_a_badly_scaled_plant_keep_their_relative_accuracy() -> lumped_model::Result<()> {
    // Stiffness / mass ~ 1e4 next to unit entries: balancing keeps both
    // poles of each mode accurate.
    let p = oscillator(10.0, 400.0, 90_000.0).poles()?;
    let (sigma, wd) = (20.0_f64, (9000.0_f64 - 400.0).sqrt());
    assert!(close(p[1], Complex::new(-sigma, wd), 1e-13 * wd), "{p:?}");
    Ok(())
}

#[test]
fn poles_of_a_system_with_entries_beyond_1e154_scale_with_it() -> lumped_model::Result<()> {
    // Squared norms of these entries overflow; balancing them used to loop
    // for ever. The poles of the k-scaled system are k times -1 and -2.
    let k = 2f64.powi(540);
    let p = common::time_scaled(&oscillator(1.0, 3.0, 2.0), k).poles()?;
    assert!(close(p[0], Complex::new(-2.0 * k, 0.0), 1e-14 * k), "{p:?}");
    assert!(close(p[1], Complex::new(-k, 0.0), 1e-14 * k), "{p:?}");
    Ok(())
}

#[test]
fn poles_of_an_empty_system_are_empty() -> lumped_model::Result<()> {
    let gain = StateSpace::new(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(1, 0),
        DMatrix::identity(1, 1),
    )?;
    assert!(gain.poles()?.is_empty());
    Ok(())
}

#[test]
fn poles_reject_a_system_edited_into_nan_or_bad_shape() {
    let mut sys = oscillator(1.0, 1.0, 1.0);
    sys.a[(0, 1)] = f64::NAN;
    assert!(matches!(
        sys.poles(),
        Err(Error::NonFinite {
            what: "A",
            row: 0,
            col: 1
        })
    ));
    let mut sys = oscillator(1.0, 1.0, 1.0);
    sys.a = DMatrix::zeros(2, 3);
    assert!(matches!(sys.poles(), Err(Error::Shape { what: "A", .. })));
    let mut sys = oscillator(1.0, 1.0, 1.0);
    sys.ts = Some(-1.0);
    assert!(matches!(
        sys.poles(),
        Err(Error::InvalidArgument { name: "ts", .. })
    ));
}

// ---------------------------------------------------------------- dc gain

#[test]
fn dc_gain_of_a_spring_is_its_compliance() -> lumped_model::Result<()> {
    let k = 49_340.0;
    let g = oscillator(61.0, 2475.0, k).dc_gain()?;
    assert_eq!(g.shape(), (1, 1));
    assert!((g[(0, 0)] - 1.0 / k).abs() < 1e-15 / k);
    Ok(())
}

#[test]
fn dc_gain_of_a_mimo_system_is_d_minus_c_a_inverse_b() -> lumped_model::Result<()> {
    let sys = mimo();
    let g = sys.dc_gain()?;
    let a_inv = sys.a.clone().try_inverse().expect("invertible");
    let expected = &sys.d - &sys.c * a_inv * &sys.b;
    assert!((g - expected).amax() < 1e-14);
    Ok(())
}

#[test]
fn dc_gain_of_a_discrete_system_is_d_plus_c_i_minus_a_inverse_b() -> lumped_model::Result<()> {
    let sys = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_element(1, 1, 2.0),
        DMatrix::from_element(1, 1, 3.0),
        DMatrix::from_element(1, 1, 0.25),
        0.01,
    )?;
    // 0.25 + 3 * 2 / (1 - 0.5)
    assert!((sys.dc_gain()?[(0, 0)] - 12.25).abs() < 1e-14);
    // Sampling keeps the static gain.
    let cont = mimo();
    let sampled = cont.discretize(0.0005, Discretization::Zoh)?;
    assert!((sampled.dc_gain()? - cont.dc_gain()?).amax() < 1e-10);
    Ok(())
}

#[test]
fn dc_gain_with_a_pole_at_the_origin_is_singular() -> lumped_model::Result<()> {
    let free_mass = oscillator(2.0, 0.0, 0.0);
    assert_eq!(
        free_mass.dc_gain().unwrap_err(),
        Error::Singular { what: "A" }
    );
    let sampled = free_mass.discretize(0.01, Discretization::Zoh)?;
    assert_eq!(
        sampled.dc_gain().unwrap_err(),
        Error::Singular { what: "I - A" }
    );
    // Nearly singular to working precision is singular too.
    let tiny = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + 1e-17]),
        DMatrix::from_element(2, 1, 1.0),
        DMatrix::from_element(1, 2, 1.0),
        DMatrix::zeros(1, 1),
    )?;
    assert!(matches!(tiny.dc_gain(), Err(Error::Singular { what: "A" })));
    Ok(())
}

// ---------------------------------------------------------------- select

#[test]
fn select_picks_the_chosen_rows_and_columns() -> lumped_model::Result<()> {
    let sys = mimo();
    let sub = sys.select(&[1], &[2, 0])?;
    assert_eq!((sub.n_states(), sub.n_inputs(), sub.n_outputs()), (3, 1, 2));
    assert_eq!(sub.a, sys.a);
    assert_eq!(sub.b.column(0), sys.b.column(1));
    assert_eq!(sub.c.row(0), sys.c.row(2));
    assert_eq!(sub.c.row(1), sys.c.row(0));
    assert!((sub.d[(0, 0)] - 0.3).abs() < 1e-15 && (sub.d[(1, 0)] - 0.1).abs() < 1e-15);
    // The DC gain of the subsystem is the sub-block of the DC gain.
    let (g, gs) = (sys.dc_gain()?, sub.dc_gain()?);
    assert!((gs[(0, 0)] - g[(2, 1)]).abs() < 1e-14 && (gs[(1, 0)] - g[(0, 1)]).abs() < 1e-14);
    // The sampling time is kept.
    let d = sys
        .discretize(0.01, Discretization::Tustin)?
        .select(&[0], &[0])?;
    assert_eq!(d.ts, Some(0.01));
    Ok(())
}

#[test]
fn select_rejects_out_of_range_indices() {
    let sys = mimo();
    assert!(matches!(
        sys.select(&[2], &[0]),
        Err(Error::InvalidArgument { name: "inputs", .. })
    ));
    assert!(matches!(
        sys.select(&[0], &[0, 3]),
        Err(Error::InvalidArgument {
            name: "outputs",
            ..
        })
    ));
}

// ---------------------------------------------------------------- feedback

#[test]
fn state_feedback_closes_the_loop() -> lumped_model::Result<()> {
    let sys = mimo();
    let k = DMatrix::from_row_slice(2, 3, &[1.0, 0.5, -0.25, 0.0, 2.0, 1.0]);
    let closed = sys.state_feedback(&k)?;
    assert!((&closed.a - (&sys.a - &sys.b * &k)).amax() < 1e-15);
    assert!((&closed.c - (&sys.c - &sys.d * &k)).amax() < 1e-15);
    assert_eq!(
        (closed.b.clone(), closed.d.clone()),
        (sys.b.clone(), sys.d.clone())
    );
    // u = -K x on the double integrator places the poles at the roots of s² + k2 s + k1.
    let di = oscillator(1.0, 0.0, 0.0);
    let p = di
        .state_feedback(&DMatrix::from_row_slice(1, 2, &[6.0, 5.0]))?
        .poles()?;
    assert!(
        close(p[0], Complex::new(-3.0, 0.0), 1e-14) && close(p[1], Complex::new(-2.0, 0.0), 1e-14),
        "{p:?}"
    );
    Ok(())
}

#[test]
fn state_feedback_rejects_bad_gains() {
    let sys = mimo();
    assert!(matches!(
        sys.state_feedback(&DMatrix::zeros(3, 3)),
        Err(Error::Shape { what: "K", .. })
    ));
    let mut k = DMatrix::zeros(2, 3);
    k[(1, 2)] = f64::INFINITY;
    assert!(matches!(
        sys.state_feedback(&k),
        Err(Error::NonFinite {
            what: "K",
            row: 1,
            col: 2
        })
    ));
}

// ---------------------------------------------------------------- similarity

#[test]
fn similarity_keeps_dc_gain_and_maps_states() -> lumped_model::Result<()> {
    let sys = mimo();
    let t = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, 0.0, 0.0, 1.0, -1.0, 1.0, 0.0, 3.0]);
    let z = sys.similarity(&t)?;
    assert!((&t * &z.a - &sys.a * &t).amax() < 1e-13);
    assert!((&t * &z.b - &sys.b).amax() < 1e-14);
    assert!((&z.c - &sys.c * &t).amax() < 1e-15);
    assert!((z.dc_gain()? - sys.dc_gain()?).amax() < 1e-13);
    Ok(())
}

#[test]
fn similarity_rejects_singular_or_misshaped_t() {
    let sys = mimo();
    let singular = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0]);
    assert_eq!(
        sys.similarity(&singular).unwrap_err(),
        Error::Singular { what: "T" }
    );
    let nearly =
        DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0 + 1e-17]);
    assert_eq!(
        sys.similarity(&nearly).unwrap_err(),
        Error::Singular { what: "T" }
    );
    assert!(matches!(
        sys.similarity(&DMatrix::identity(2, 2)),
        Err(Error::Shape { what: "T", .. })
    ));
    let mut t = DMatrix::identity(3, 3);
    t[(0, 0)] = f64::NAN;
    assert!(matches!(
        sys.similarity(&t),
        Err(Error::NonFinite { what: "T", .. })
    ));
}

// ---------------------------------------------------------------- outputs

#[test]
fn with_outputs_replaces_c_and_d() -> lumped_model::Result<()> {
    let sys = oscillator(1.0, 0.5, 4.0);
    let full = sys.with_outputs(DMatrix::identity(2, 2), DMatrix::zeros(2, 1))?;
    assert_eq!(full.n_outputs(), 2);
    assert_eq!(full.a, sys.a);
    // Static gains: position 1/k, velocity 0.
    let g = full.dc_gain()?;
    assert!((g[(0, 0)] - 0.25).abs() < 1e-15 && g[(1, 0)].abs() < 1e-15);
    assert!(matches!(
        sys.with_outputs(DMatrix::zeros(1, 3), DMatrix::zeros(1, 1)),
        Err(Error::Shape { what: "C", .. })
    ));
    assert!(matches!(
        sys.with_outputs(DMatrix::zeros(2, 2), DMatrix::zeros(1, 1)),
        Err(Error::Shape { what: "D", .. })
    ));
    assert!(matches!(
        sys.with_outputs(DMatrix::from_element(1, 2, f64::NAN), DMatrix::zeros(1, 1)),
        Err(Error::NonFinite { what: "C", .. })
    ));
    Ok(())
}

// ---------------------------------------------------------------- properties

proptest! {
    #![proptest_config(common::proptest_config(48, 0x5eed_0055))]

    /// Poles are invariant under a change of state coordinates, their sum
    /// is the trace and their product the determinant, and pairs are exact
    /// conjugates in a deterministic order.
    #[test]
    fn poles_are_similarity_invariants(a in square_matrix(6, 5.0), t_entries in proptest::collection::vec(-1.0..1.0f64, 36)) {
        let n = a.nrows();
        let sys = StateSpace::new(a.clone(), DMatrix::zeros(n, 1), DMatrix::zeros(1, n), DMatrix::zeros(1, 1)).expect("valid");
        let p = sys.poles().expect("poles");
        prop_assert_eq!(p.len(), n);
        let trace: Complex<f64> = p.iter().sum();
        let det: Complex<f64> = p.iter().product();
        let scale = a.amax().max(1.0);
        prop_assert!((trace.re - a.trace()).abs() < 1e-11 * scale * n as f64 && trace.im.abs() < 1e-11 * scale);
        let exact_det = a.determinant();
        prop_assert!((det.re - exact_det).abs() < 1e-9 * scale.powi(n as i32));
        for w in p.windows(2) {
            prop_assert!(w[0].re < w[1].re || (w[0].re <= w[1].re && w[0].im <= w[1].im));
        }
        for z in p.iter().filter(|z| z.im != 0.0) {
            prop_assert!(p.contains(&z.conj()));
        }
        let t = DMatrix::from_fn(n, n, |i, j| t_entries[i * 6 + j]) + DMatrix::identity(n, n) * 3.0;
        let q = sys.similarity(&t).expect("T invertible").poles().expect("poles");
        for z in &p {
            let nearest = q.iter().map(|w| (w - z).norm()).fold(f64::INFINITY, f64::min);
            prop_assert!(nearest < 1e-7 * scale, "{} not in {:?}", z, q);
        }
    }
}
