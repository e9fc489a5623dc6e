//! Invariant zeros: analytic examples, the seed paper's sampled plant, and
//! reference values from scipy / python-control (`fixtures/ss_zeros.json`,
//! made by `fixtures/make_ss_fixtures.py`).

use lumped_model::{Discretization, Error, StateSpace};
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;
use serde_json::Value;

mod common;
use common::{complex_list, match_error, matrix, paper_seat_plant};

/// Two masses in a chain, force on mass 1: `m1 x1'' = -k1 x1 - k2 (x1 - x2)
/// - c2 (x1' - x2') + u`, `m2 x2'' = -k2 (x2 - x1) - c2 (x2' - x1')`, states
/// `[x1, x2, x1', x2']`, outputs `[x1, x2]`.
fn two_mass_chain(m1: f64, m2: f64, k1: f64, k2: f64, c2: f64) -> StateSpace {
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
            -(k1 + k2) / m1,
            k2 / m1,
            -c2 / m1,
            c2 / m1,
            k2 / m2,
            -k2 / m2,
            c2 / m2,
            -c2 / m2,
        ],
    );
    let b = DMatrix::from_row_slice(4, 1, &[0.0, 0.0, 1.0 / m1, 0.0]);
    let c = DMatrix::from_row_slice(2, 4, &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    StateSpace::new(a, b, c, DMatrix::zeros(2, 1)).expect("valid chain")
}

/// The seed paper's check: the plant from `u` to `Y1`, sampled with a
/// zero-order hold at 0.0005 s, has the zeros printed in the paper,
/// `-0.9477, 0.9984 ± 0.0177i`, and agrees with scipy's generalized
/// eigenvalues of the Rosenbrock pencil.
#[test]
fn zeros_of_the_paper_plant_sampled_at_2_khz() -> lumped_model::Result<()> {
    let discrete = paper_seat_plant()
        .discretize(0.0005, Discretization::Zoh)?
        .select(&[0], &[0])?;
    let z = discrete.zeros()?;
    let printed = [
        Complex::new(-0.9477, 0.0),
        Complex::new(0.9984, -0.0177),
        Complex::new(0.9984, 0.0177),
    ];
    assert!(match_error(&z, &printed) < 5e-5, "{z:?}");
    // Sorted by real part, then imaginary part; the pair is exactly conjugate.
    assert!(z[0].im.abs() < 1e-12);
    assert_eq!(z[2], z[1].conj());
    let fixture: Value = common::fixture("ss_zeros.json");
    let case = fixture["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .find(|c| c["name"] == "paper plant u to Y1, zoh 0.0005")
        .expect("paper case");
    // scipy's QZ on the 6x6 pencil is itself about 5e-14 from the value
    // computed in 50 digits; lumped is closer.
    let scipy = complex_list(&case["zeros"]);
    assert!(match_error(&z, &scipy) < 1e-13, "{z:?} vs {scipy:?}");
    let exact = complex_list(&case["zeros_exact"]);
    assert!(match_error(&z, &exact) < 1e-14, "{z:?} vs {exact:?}");
    Ok(())
}

/// The continuous plant from `u` to `Y1 = X1 - X2` has the numerator
/// `(m1 + m2) s² + b2 s + k2`: at those `s` the force only moves the two
/// masses together as one body on the floor suspension.
#[test]
fn zeros_of_the_continuous_paper_plant_are_the_roots_of_the_travel_numerator()
-> lumped_model::Result<()> {
    let z = paper_seat_plant().select(&[0], &[0])?.zeros()?;
    let (m1, m2, b2, k2) = (61.0_f64, 10.0_f64, 400.0_f64, 90_000.0_f64);
    let re = -b2 / (2.0 * (m1 + m2));
    let im = (k2 / (m1 + m2) - re * re).sqrt();
    let expected = [Complex::new(re, -im), Complex::new(re, im)];
    let size = expected[0].norm();
    assert!(match_error(&z, &expected) < 2e-14 * size, "{z:?}");
    Ok(())
}

#[test]
fn zeros_match_scipy_and_python_control_fixtures() -> lumped_model::Result<()> {
    let fixture: Value = common::fixture("ss_zeros.json");
    let cases = fixture["cases"].as_array().expect("cases");
    assert!(cases.len() >= 9);
    for case in cases {
        let name = case["name"].as_str().expect("name");
        let (a, b, c, d) = (
            matrix(&case["a"]),
            matrix(&case["b"]),
            matrix(&case["c"]),
            matrix(&case["d"]),
        );
        let sys = match case["ts"].as_f64() {
            Some(ts) => StateSpace::new_discrete(a, b, c, d, ts)?,
            None => StateSpace::new(a, b, c, d)?,
        };
        let z = sys.zeros()?;
        let reference = complex_list(&case["zeros"]);
        let scale = reference.iter().map(|v| v.norm()).fold(1.0, f64::max);
        // A double zero at z = 1 (the disturbance path) is split by rounding
        // into two roots about sqrt(eps) apart, in both tools.
        let tol = if name.starts_with("paper plant U") {
            1e-6
        } else {
            1e-10 * scale
        };
        let err = match_error(&z, &reference);
        assert!(
            err < tol,
            "{name}: {err:e}\n ours {z:?}\n reference {reference:?}"
        );
    }
    Ok(())
}

/// Force on mass 1, displacement of mass 1 observed: the anti-resonance
/// `m2 s² + c2 s + k2 = 0` (undamped: `±i sqrt(k2/m2)`).
#[test]
fn collocated_mass_spring_zeros_are_the_anti_resonance() -> lumped_model::Result<()> {
    let (m1, m2, k1, k2) = (3.0, 2.0, 500.0, 800.0);
    let undamped = two_mass_chain(m1, m2, k1, k2, 0.0)
        .select(&[0], &[0])?
        .zeros()?;
    let w = (k2 / m2).sqrt();
    let expected = [Complex::new(0.0, -w), Complex::new(0.0, w)];
    assert!(
        match_error(&undamped, &expected) < 1e-11 * w,
        "{undamped:?}"
    );

    let c2 = 12.0;
    let damped = two_mass_chain(m1, m2, k1, k2, c2)
        .select(&[0], &[0])?
        .zeros()?;
    let re = -c2 / (2.0 * m2);
    let im = (k2 / m2 - re * re).sqrt();
    let expected = [Complex::new(re, -im), Complex::new(re, im)];
    assert!(match_error(&damped, &expected) < 1e-11 * w, "{damped:?}");
    assert_eq!(damped[1], damped[0].conj());
    Ok(())
}

/// Force on mass 1, displacement of mass 2: numerator `c2 s + k2`, so no
/// finite zero without the damper (relative degree four) and one at
/// `-k2 / c2` with it; with both displacements observed (non-square, 2x1)
/// the two numerators have no common root, so no zeros.
#[test]
fn non_collocated_and_tall_mass_spring_systems() -> lumped_model::Result<()> {
    let (m1, m2, k1, k2, c2) = (3.0, 2.0, 500.0, 800.0, 7.0);
    let undamped = two_mass_chain(m1, m2, k1, k2, 0.0);
    assert!(undamped.select(&[0], &[1])?.zeros()?.is_empty());
    let damped = two_mass_chain(m1, m2, k1, k2, c2);
    let z = damped.select(&[0], &[1])?.zeros()?;
    assert!(
        match_error(&z, &[Complex::new(-k2 / c2, 0.0)]) < 1e-11 * k2 / c2,
        "{z:?}"
    );
    assert!(damped.zeros()?.is_empty());
    assert!(undamped.zeros()?.is_empty());
    Ok(())
}

#[test]
fn double_integrator_has_no_finite_zeros() -> lumped_model::Result<()> {
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )?;
    assert!(sys.zeros()?.is_empty());
    Ok(())
}

/// `H(s) = (s + 3) / (s + 1) = 1 + 2 / (s + 1)`: a zero at -3 from `D ≠ 0`,
/// and a static gain (no states) with no zeros.
#[test]
fn feedthrough_creates_zeros() -> lumped_model::Result<()> {
    let sys = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 2.0),
        DMatrix::from_element(1, 1, 1.0),
    )?;
    let z = sys.zeros()?;
    assert!(match_error(&z, &[Complex::new(-3.0, 0.0)]) < 1e-14, "{z:?}");
    let gain = StateSpace::new(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, 2),
        DMatrix::zeros(2, 0),
        DMatrix::identity(2, 2),
    )?;
    assert!(gain.zeros()?.is_empty());
    Ok(())
}

/// Two decoupled channels `(s+2)/((s+1)(s+5))` and `(s-4)/(s+3)²`: the
/// zeros of the 2x2 system are the union, -2 and 4.
#[test]
fn block_diagonal_mimo_zeros_are_the_union() -> lumped_model::Result<()> {
    // Channel 1 controllable form: s² + 6 s + 5, numerator s + 2.
    // Channel 2 controllable form: s² + 6 s + 9, numerator s - 4.
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0, 1.0, 0.0, 0.0, -5.0, -6.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -9.0, -6.0,
        ],
    );
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    let c = DMatrix::from_row_slice(2, 4, &[2.0, 1.0, 0.0, 0.0, 0.0, 0.0, -4.0, 1.0]);
    let sys = StateSpace::new(a, b, c, DMatrix::zeros(2, 2))?;
    let z = sys.zeros()?;
    assert!(
        match_error(&z, &[Complex::new(-2.0, 0.0), Complex::new(4.0, 0.0)]) < 1e-12,
        "{z:?}"
    );
    assert!(z[0].re < z[1].re);
    Ok(())
}

/// A mode that the input cannot reach is an (input-decoupling) invariant zero.
#[test]
fn uncontrollable_mode_is_an_invariant_zero() -> lumped_model::Result<()> {
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
        DMatrix::from_row_slice(2, 1, &[1.0, 0.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
        DMatrix::zeros(1, 1),
    )?;
    let z = sys.zeros()?;
    assert!(match_error(&z, &[Complex::new(-2.0, 0.0)]) < 1e-14, "{z:?}");
    Ok(())
}

#[test]
fn degenerate_system_is_reported() -> lumped_model::Result<()> {
    // B = 0: the pencil has rank n for every s.
    let sys = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )?;
    assert!(matches!(sys.zeros(), Err(Error::Unsupported { .. })));
    // Two identical inputs into one output: the pencil keeps its full
    // normal rank n + 1 = min(n+m, n+p), so this one is not degenerate.
    let twin = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 2),
    )?;
    assert!(twin.zeros()?.is_empty());
    Ok(())
}

#[test]
fn zeros_of_a_system_with_entries_beyond_1e154_scale_with_it() -> lumped_model::Result<()> {
    // H(s) = (s + 3) / (s^2 + 3 s + 2), time-scaled by k: one zero at -3 k.
    // Squared norms of these entries overflow; balancing them used to loop.
    let k = 2f64.powi(540);
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[3.0, 1.0]),
        DMatrix::zeros(1, 1),
    )?;
    let z = common::time_scaled(&sys, k).zeros()?;
    assert!(
        match_error(&z, &[Complex::new(-3.0 * k, 0.0)]) < 1e-12 * k,
        "{z:?}"
    );
    Ok(())
}

#[test]
fn zeros_reject_a_system_edited_into_nan() {
    let mut sys = paper_seat_plant();
    sys.d[(0, 1)] = f64::NAN;
    assert!(matches!(
        sys.zeros(),
        Err(Error::NonFinite {
            what: "D",
            row: 0,
            col: 1
        })
    ));
}

/// A random square system with 2 inputs, 2 outputs and `n` states.
fn random_system() -> impl Strategy<Value = StateSpace> {
    (3usize..=5).prop_flat_map(|n| {
        proptest::collection::vec(-2.0..2.0f64, n * n + 4 * n).prop_map(move |v| {
            let a = DMatrix::from_fn(n, n, |i, j| v[i * n + j]);
            let b = DMatrix::from_fn(n, 2, |i, j| v[n * n + 2 * i + j]);
            let c = DMatrix::from_fn(2, n, |i, j| v[n * n + 2 * n + i * n + j]);
            StateSpace::new(a, b, c, DMatrix::zeros(2, 2)).expect("valid")
        })
    })
}

proptest! {
    #![proptest_config(common::proptest_config(32, 0x5eed_2e05))]

    /// Zeros do not depend on the state coordinates, nor on state feedback
    /// `u = -K x + v`, and are the eigenvalues where the pencil drops rank.
    #[test]
    fn zeros_are_invariant_under_similarity_and_state_feedback(
        sys in random_system(),
        t_entries in proptest::collection::vec(-1.0..1.0f64, 25),
        k_entries in proptest::collection::vec(-1.0..1.0f64, 10),
    ) {
        let n = sys.n_states();
        let t = DMatrix::from_fn(n, n, |i, j| t_entries[i * 5 + j]) + DMatrix::identity(n, n) * 3.0;
        let k = DMatrix::from_fn(2, n, |i, j| k_entries[i * 5 + j]);
        let z = sys.zeros().expect("zeros");
        // Generic 2x2 systems with C B invertible have n - 2 finite zeros.
        prop_assert_eq!(z.len(), n - 2);
        let scale = z.iter().map(|v| v.norm()).fold(1.0, f64::max);
        let transformed = sys.similarity(&t).expect("T invertible").zeros().expect("zeros");
        prop_assert!(match_error(&transformed, &z) < 1e-8 * scale);
        let fed_back = sys.state_feedback(&k).expect("K fits").zeros().expect("zeros");
        prop_assert!(match_error(&fed_back, &z) < 1e-8 * scale);
        // Each zero makes the square system pencil singular.
        for zero in &z {
            let pencil = rosenbrock(&sys, *zero);
            let svd = pencil.svd(false, false);
            let smallest = svd.singular_values.min();
            prop_assert!(smallest < 1e-8 * svd.singular_values.max(), "{} at {}", smallest, zero);
        }
    }
}

/// `[[A - s I, B], [C, D]]` at a complex `s`.
fn rosenbrock(sys: &StateSpace, s: Complex<f64>) -> DMatrix<Complex<f64>> {
    let (n, m, p) = (sys.n_states(), sys.n_inputs(), sys.n_outputs());
    DMatrix::from_fn(n + p, n + m, |i, j| {
        let v = match (i < n, j < n) {
            (true, true) => sys.a[(i, j)],
            (true, false) => sys.b[(i, j - n)],
            (false, true) => sys.c[(i - n, j)],
            (false, false) => sys.d[(i - n, j - n)],
        };
        let shift = if i == j && i < n {
            s
        } else {
            Complex::new(0.0, 0.0)
        };
        Complex::new(v, 0.0) - shift
    })
}
