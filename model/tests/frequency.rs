//! Frequency responses: the Hessenberg evaluation of a state-space system
//! against a dense solve, and the direct second-order response against the
//! frequency response of the model's physical realization (inputs
//! `[w; w'; u]`, with `w' = j omega w`), over random models whose outputs
//! include accelerations and direct `w'` terms (which the proper realization
//! refuses).

use lumped_model::{OutputMap, SecondOrderModel, SecondOrderSystem, StateSpace};
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;

mod common;
use common::{proptest_config, transfer};

fn rect(rows: usize, cols: usize, bound: f64) -> impl Strategy<Value = DMatrix<f64>> {
    prop::collection::vec(-bound..bound, rows * cols)
        .prop_map(move |v| DMatrix::from_vec(rows, cols, v))
}

/// `X X' + shift I`: symmetric positive definite.
fn spd(x: &DMatrix<f64>, shift: f64) -> DMatrix<f64> {
    let n = x.nrows();
    x * x.transpose() + DMatrix::<f64>::identity(n, n) * shift
}

/// Random models with positive definite `M`, `C`, `K` (so stable and with no
/// pole on the axis), `n_w` displacement and `n_u` force inputs, and three
/// outputs mixing displacements, velocities, accelerations and inputs.
fn model() -> impl Strategy<Value = SecondOrderSystem> {
    (1usize..=6, 1usize..=2, 0usize..=2)
        .prop_flat_map(|(n, n_w, n_u)| {
            (
                [rect(n, n, 1.0), rect(n, n, 1.0), rect(n, n, 1.0)],
                [rect(n, n_w, 2.0), rect(n, n_w, 2.0), rect(n, n_u, 2.0)],
                [rect(3, n, 1.0), rect(3, n, 1.0), rect(3, n, 1.0)],
                [rect(3, n_w, 1.0), rect(3, n_w, 1.0), rect(3, n_u, 1.0)],
            )
        })
        .prop_map(|([xm, xc, xk], [kw, cw, fu], [q, v, a], [w, wd, u])| {
            let (n_w, n_u) = (kw.ncols(), fu.ncols());
            let out = OutputMap { q, v, a, w, wd, u };
            SecondOrderSystem::new(spd(&xm, 0.2), spd(&xc, 0.05), spd(&xk, 0.1) * 50.0)
                .and_then(|s| {
                    s.with_displacement_inputs((0..n_w).map(|i| format!("w{i}")), kw * 50.0, cw)
                })
                .and_then(|s| s.with_force_inputs((0..n_u).map(|i| format!("u{i}")), fu))
                .and_then(|s| s.with_outputs(["y0", "y1", "y2"], out))
                .expect("valid random model")
        })
}

fn close(got: Complex<f64>, want: Complex<f64>, tol: f64) -> bool {
    (got - want).norm() <= tol * want.norm().max(1e-3)
}

proptest! {
    #![proptest_config(proptest_config(64, 0x5eed_f4e9_u64))]

    #[test]
    fn direct_response_equals_that_of_the_physical_realization(
        sys in model(),
        omega in prop::collection::vec(0.0..40.0_f64, 1..6),
    ) {
        let direct = sys.frequency_response(&omega).unwrap();
        let realized = sys.physical().unwrap().frequency_response(&omega).unwrap();
        let n_w = sys.displacement_input_names().len();
        let n_u = sys.force_input_names().len();
        prop_assert_eq!(direct.n_inputs(), n_w + n_u);
        prop_assert_eq!(direct.output_names(), &sys.output_names()[..]);
        for (k, &w) in omega.iter().enumerate() {
            let (d, r) = (direct.at(k), realized.at(k));
            for i in 0..3 {
                for j in 0..n_w {
                    // w' = j omega w: the rate column folds into the displacement column
                    let want = r[(i, j)] + r[(i, n_w + j)] * Complex::new(0.0, w);
                    prop_assert!(close(d[(i, j)], want, 1e-9), "{} vs {}", d[(i, j)], want);
                }
                for j in 0..n_u {
                    prop_assert!(close(d[(i, n_w + j)], r[(i, 2 * n_w + j)], 1e-9));
                }
            }
        }
    }

    #[test]
    fn hessenberg_evaluation_equals_a_dense_solve(
        n in 1usize..=8,
        seed in prop::collection::vec(-1.0..1.0_f64, 8 * 8 + 3 * 8 + 2 * 8 + 6),
        omega in 0.0..20.0_f64,
        discrete in any::<bool>(),
    ) {
        let take = |at: usize, r: usize, c: usize| DMatrix::from_column_slice(r, c, &seed[at..at + r * c]);
        // shifted to keep the poles off the axis and inside the unit circle
        let a = take(0, n, n) * (0.9 / n as f64) - DMatrix::identity(n, n) * 0.05;
        let (b, c, d) = (take(64, n, 3), take(88, 2, n), take(104, 2, 3));
        let sys = if discrete {
            StateSpace::new_discrete(a, b, c, d, 0.05).unwrap()
        } else {
            StateSpace::new(a, b, c, d).unwrap()
        };
        let fr = sys.frequency_response(&[omega]).unwrap();
        let s = if discrete { Complex::from_polar(1.0, omega * 0.05) } else { Complex::new(0.0, omega) };
        let want = transfer(&sys, s);
        for i in 0..2 {
            for j in 0..3 {
                prop_assert!(close(fr.at(0)[(i, j)], want[(i, j)], 1e-11));
            }
        }
    }
}

/// An undamped mode exactly on a requested frequency (the double nearest
/// each modal frequency) is an error at every scale of mass and stiffness,
/// never an `Ok` holding the inverted rounding residual of `K - w^2 M`.
#[test]
fn an_undamped_mode_on_a_frequency_is_an_error_at_every_scale() {
    let mut wrong = Vec::new();
    for mass in [1e-3, 1.0, 1e3] {
        for stiffness in [1e-3, 1.0, 1e6] {
            for ratio in [1.0, 0.37, 3.3] {
                let m =
                    DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![mass, ratio * mass]));
                let (k1, k2) = (8.0 * stiffness, 3.0 * stiffness);
                let k = DMatrix::from_row_slice(2, 2, &[k1 + k2, -k2, -k2, k2]);
                let mut out = OutputMap::zeros(1, 2, 0, 1);
                out.q[(0, 1)] = 1.0;
                let sys = SecondOrderSystem::new(m, DMatrix::zeros(2, 2), k)
                    .and_then(|s| {
                        s.with_force_inputs(["u"], DMatrix::from_column_slice(2, 1, &[1.0, 0.0]))
                    })
                    .and_then(|s| s.with_outputs(["x2"], out))
                    .expect("model");
                let modes = lumped_model::modal::undamped_of(&sys).expect("modes");
                for &omega in modes.angular_frequencies().iter() {
                    if let Ok(r) = sys.frequency_response(&[omega]) {
                        wrong.push(format!(
                            "m {mass:e} x [1, {ratio}], k {stiffness:e} x [8, 3] at {omega}: {}",
                            r.response(0, 0)[0]
                        ));
                    }
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} cases:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

/// Deep roll-off (docs/reliability.md): a chain of 40 unit masses on unit
/// springs (grounded at the first), a force on the last, the displacement
/// of the first, at 1000 rad/s, where the transfer is about 1e-240. The
/// reference is the tridiagonal solve of `K - w^2 M` by forward
/// elimination, exact to a few ulps here because every pivot is
/// `-w^2 + 2` against couplings of 1. The second-order path keeps the
/// digits, and so does the physical realization (its `A = [0 I; -K -C]`
/// is solved on the coordinates, see `StateSpace::frequency_response`).
#[test]
fn deep_roll_off_keeps_its_digits_on_the_second_order_path() {
    let (n, w) = (40, 1000.0_f64);
    let mut k = DMatrix::zeros(n, n);
    for i in 0..n {
        k[(i, i)] = if i + 1 < n { 2.0 } else { 1.0 };
        if i + 1 < n {
            k[(i, i + 1)] = -1.0;
            k[(i + 1, i)] = -1.0;
        }
    }
    let mut fu = DMatrix::zeros(n, 1);
    fu[(n - 1, 0)] = 1.0;
    let mut out = OutputMap::zeros(1, n, 0, 1);
    out.q[(0, 0)] = 1.0;
    let chain = SecondOrderSystem::new(DMatrix::identity(n, n), DMatrix::zeros(n, n), k.clone())
        .and_then(|s| s.with_force_inputs(["f"], fu))
        .and_then(|s| s.with_outputs(["x1"], out))
        .expect("valid chain");
    // reference: x solves (K - w^2 I) x = e_n. Eliminating from the first
    // row down leaves pivots d_i and x_i = x_(i+1) / d_i (the coupling is
    // -1), with x_n = 1 / d_n: x_1 is the product of the 1 / d_i.
    let mut d = vec![0.0; n];
    d[0] = k[(0, 0)] - w * w;
    for i in 1..n {
        d[i] = k[(i, i)] - w * w - 1.0 / d[i - 1];
    }
    let reference: f64 = d.iter().map(|v| 1.0 / v).product();
    let direct = chain.frequency_response(&[w]).expect("regular").at(0)[(0, 0)];
    let rel = (direct - Complex::new(reference, 0.0)).norm() / reference.abs();
    let ss = chain
        .physical()
        .and_then(|p| p.frequency_response(&[w]))
        .map(|fr| (fr.at(0)[(0, 0)] - Complex::new(reference, 0.0)).norm() / reference.abs())
        .expect("regular");
    assert!(reference.abs() > 0.0 && reference.is_finite());
    assert!(rel < 1e-13, "second-order path: {rel:e}");
    assert!(ss < 1e-13, "physical realization: {ss:e}");
}

/// A damped fixed-free chain of 100 unit masses on 1e4 N/m springs (Rayleigh
/// damping 0.1 M + 1e-4 K, every mode damped), force on the last mass to
/// the first mass's displacement: regular at every frequency up to past the
/// chain's cut-off 200 rad/s. The pivots of the Hessenberg elimination were
/// once judged against a bound that grew by up to 2 a step, and 32
/// frequencies from 138 to 185 rad/s came out singular.
#[test]
fn a_long_damped_chain_is_regular_across_its_pass_band() {
    let n = 100;
    let (mass, k, alpha, beta) = (1.0, 1.0e4, 0.1, 1e-4);
    let stiffness = DMatrix::from_fn(n, n, |i, j| match (i == j, i.abs_diff(j) == 1) {
        (true, _) if i + 1 == n => k,
        (true, _) => 2.0 * k,
        (false, true) => -k,
        _ => 0.0,
    });
    let damping = DMatrix::from_diagonal_element(n, n, alpha * mass) + &stiffness * beta;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&stiffness / mass));
    a.view_mut((n, n), (n, n)).copy_from(&(-&damping / mass));
    let mut b = DMatrix::zeros(2 * n, 1);
    b[(2 * n - 1, 0)] = 1.0 / mass;
    let mut c = DMatrix::zeros(1, 2 * n);
    c[(0, 0)] = 1.0;
    let sys = StateSpace::new(a.clone(), b.clone(), c.clone(), DMatrix::zeros(1, 1)).unwrap();
    let omega: Vec<f64> = (0..1000)
        .map(|i| 10f64.powf(-1.0 + 4.0 * i as f64 / 999.0))
        .collect();
    let response = sys.frequency_response(&omega).unwrap();
    // against a dense complex solve of (jw I - A) x = B at frequencies of the
    // pass band, where the first mass's response is not lost in that solve's
    // rounding (beyond the cut-off it is 1e-22 of the other states')
    for &i in &[0, 500, 785, 790, 800, 810, 816] {
        let s = Complex::new(0.0, omega[i]);
        let z = DMatrix::from_fn(2 * n, 2 * n, |r, q| {
            let d = if r == q { s } else { Complex::new(0.0, 0.0) };
            d - Complex::new(a[(r, q)], 0.0)
        });
        let x = z.lu().solve(&b.map(|v| Complex::new(v, 0.0))).unwrap();
        let expected = x[0];
        let got = response.at(i)[(0, 0)];
        assert!(
            (got - expected).norm() <= 1e-8 * expected.norm(),
            "{i}: {got} vs {expected}"
        );
    }
    // the second-order path (complex LU of K - w^2 M + jw C) on the same chain
    let mut fu = DMatrix::zeros(n, 1);
    fu[(n - 1, 0)] = 1.0;
    let mut out = OutputMap::zeros(1, n, 0, 1);
    out.q[(0, 0)] = 1.0;
    let chain = SecondOrderSystem::new(DMatrix::identity(n, n) * mass, damping, stiffness)
        .and_then(|s| s.with_force_inputs(["f"], fu))
        .and_then(|s| s.with_outputs(["x1"], out))
        .unwrap();
    let direct = chain.frequency_response(&omega).unwrap();
    for i in [0, 500, 785, 790, 800, 810, 816] {
        let (got, expected) = (direct.at(i)[(0, 0)], response.at(i)[(0, 0)]);
        assert!(
            (got - expected).norm() <= 1e-8 * expected.norm(),
            "{i}: {got} vs {expected}"
        );
    }
}
