//! Simulation: discrete `lsim` against python-control, exact sampling of
//! continuous systems (zero-order and linear hold), step responses, errors.

use approx::assert_relative_eq;
use lumped_model::simulate::{self, InputHold, StepSettings};
use lumped_model::{Discretization, Error, SecondOrderModel, StateSpace};
use nalgebra::{DMatrix, DVector};

mod common;
use common::{crew_seat_model, fixture, matrix, single_dof};

fn first_order(tau: f64) -> StateSpace {
    StateSpace::new(
        DMatrix::from_element(1, 1, -1.0 / tau),
        DMatrix::from_element(1, 1, 1.0 / tau),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .unwrap()
}

#[test]
fn lsim_matches_python_control_forced_response() {
    let fx = fixture("so_forced.json");
    let ts = fx["ts"].as_f64().unwrap();
    let sys = StateSpace::new_discrete(
        matrix(&fx["a"]),
        matrix(&fx["b"]),
        matrix(&fx["c"]),
        matrix(&fx["d"]),
        ts,
    )
    .unwrap();
    let x0: Vec<f64> = serde_json::from_value(fx["x0"].clone()).unwrap();
    let r = simulate::lsim(&sys, &matrix(&fx["u"]), Some(&DVector::from_vec(x0))).unwrap();
    assert_relative_eq!(r.outputs().clone(), matrix(&fx["y"]), epsilon = 1e-12);
    assert_relative_eq!(r.states().clone(), matrix(&fx["x"]), epsilon = 1e-12);
    let t: Vec<f64> = serde_json::from_value(fx["t"].clone()).unwrap();
    assert_relative_eq!(r.time().as_slice(), t.as_slice(), epsilon = 1e-14);
    assert_relative_eq!(r.input().clone(), matrix(&fx["u"]), epsilon = 0.0);
}

#[test]
fn zero_order_hold_is_exact_for_a_piecewise_constant_input() {
    let tau = 0.3;
    let sys = first_order(tau);
    let h = 0.05;
    // u = 1 on [0, 0.5), then -2
    let steps = 21;
    let u = DMatrix::from_fn(1, steps, |_, k| if k < 10 { 1.0 } else { -2.0 });
    let r = simulate::lsim_continuous(&sys, &u, h, None, InputHold::Zoh).unwrap();
    for k in 0..steps {
        let t = k as f64 * h;
        let exact = if t <= 0.5 + 1e-12 {
            1.0 - (-t / tau).exp()
        } else {
            let y1 = 1.0 - (-0.5 / tau).exp();
            -2.0 + (y1 + 2.0) * (-(t - 0.5) / tau).exp()
        };
        assert_relative_eq!(r.outputs()[(0, k)], exact, epsilon = 1e-14);
    }
}

#[test]
fn linear_hold_is_exact_for_a_piecewise_linear_input() {
    // double integrator x'' = u with u = t: x = t^3 / 6, x' = t^2 / 2
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        DMatrix::from_column_slice(2, 1, &[0.0, 1.0]),
        DMatrix::identity(2, 2),
        DMatrix::zeros(2, 1),
    )
    .unwrap();
    let h = 0.1;
    let u = DMatrix::from_fn(1, 31, |_, k| k as f64 * h);
    let r = simulate::lsim_continuous(&sys, &u, h, None, InputHold::Linear).unwrap();
    for k in 0..31 {
        let t = k as f64 * h;
        assert_relative_eq!(r.outputs()[(0, k)], t.powi(3) / 6.0, epsilon = 1e-12);
        assert_relative_eq!(r.outputs()[(1, k)], t * t / 2.0, epsilon = 1e-12);
    }
    // the zero-order hold lags the ramp by half a step: visibly different
    let z = simulate::lsim_continuous(&sys, &u, h, None, InputHold::Zoh).unwrap();
    assert!((z.outputs()[(1, 30)] - 4.5).abs() > 0.1);
}

#[test]
fn initial_state_decays_as_the_exponential() {
    let sys = first_order(0.5);
    let x0 = DVector::from_element(1, 2.0);
    let r = simulate::lsim_continuous(&sys, &DMatrix::zeros(1, 11), 0.1, Some(&x0), InputHold::Zoh)
        .unwrap();
    for k in 0..11 {
        assert_relative_eq!(
            r.states()[(0, k)],
            2.0 * (-(k as f64) * 0.2).exp(),
            max_relative = 1e-13
        );
    }
}

#[test]
fn continuous_simulation_equals_lsim_of_the_discretized_system() {
    let sys = StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -400.0, -8.0]),
        DMatrix::from_column_slice(2, 1, &[0.0, 400.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::from_element(1, 1, 0.1),
    )
    .unwrap();
    let u = DMatrix::from_fn(1, 200, |_, k| ((k as f64) * 0.05).sin());
    let a = simulate::lsim_continuous(&sys, &u, 1e-3, None, InputHold::Zoh).unwrap();
    let d = sys.discretize(1e-3, Discretization::Zoh).unwrap();
    let b = simulate::lsim(&d, &u, None).unwrap();
    assert_eq!(a, b);
}

#[test]
fn crew_seat_floor_step_matches_python_control() {
    let fx = fixture("so_crew_seat.json");
    let sys = crew_seat_model();
    let ts = fx["ts"].as_f64().unwrap();
    let amplitude = fx["amplitude"].as_f64().unwrap();
    let ss = sys.proper().unwrap();
    let r = simulate::step(
        &ss,
        &StepSettings::new(0, 2.0)
            .with_amplitude(amplitude)
            .with_time_step(ts),
    )
    .unwrap();
    assert_eq!(r.len(), 4001);
    let reference: Vec<f64> = serde_json::from_value(fx["travel"].clone()).unwrap();
    let stride = fx["stride"].as_u64().unwrap() as usize;
    let ours = r.output_at(0).unwrap();
    let scale = reference.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    let worst = reference
        .iter()
        .enumerate()
        .map(|(i, y)| (ours[i * stride] - y).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-9 * scale,
        "largest deviation {worst:e} of {scale:e}"
    );
    // the same through the discretized system and lsim
    let d = ss.discretize(ts, Discretization::Zoh).unwrap();
    assert_relative_eq!(d.a, matrix(&fx["ad"]), epsilon = 1e-12);
    assert_relative_eq!(d.b, matrix(&fx["bd"]), epsilon = 1e-12);
}

#[test]
fn step_uses_the_sampling_time_of_a_discrete_system() {
    let sys = StateSpace::new_discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_row_slice(1, 2, &[1.0, 10.0]),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_row_slice(1, 2, &[0.0, 1.0]),
        0.25,
    )
    .unwrap();
    let r = simulate::step(
        &sys,
        &StepSettings::new(0, 1.0)
            .with_amplitude(2.0)
            .with_time_step(99.0),
    )
    .unwrap();
    assert_eq!(r.len(), 5);
    assert_relative_eq!(r.time()[4], 1.0, epsilon = 1e-15);
    // y[k] = sum over j < k of 0.5^j * 2 = 4 (1 - 0.5^k); input 1 stays zero
    for k in 0..5 {
        assert_relative_eq!(
            r.outputs()[(0, k)],
            4.0 * (1.0 - 0.5_f64.powi(k as i32)),
            epsilon = 1e-14
        );
    }
    assert_relative_eq!(r.input().row(1).amax(), 0.0, epsilon = 0.0);
    // a zero duration records only t = 0
    assert_eq!(
        simulate::step(&sys, &StepSettings::new(1, 0.0))
            .unwrap()
            .len(),
        1
    );
}

#[test]
fn simulation_rejects_bad_input() {
    let c = first_order(1.0);
    let d = c.discretize(0.1, Discretization::Zoh).unwrap();
    assert!(matches!(
        simulate::lsim(&c, &DMatrix::zeros(1, 3), None).unwrap_err(),
        Error::Unsupported { .. }
    ));
    let err = simulate::lsim_continuous(&d, &DMatrix::zeros(1, 3), 0.1, None, InputHold::Zoh)
        .unwrap_err();
    assert!(matches!(err, Error::Unsupported { .. }));
    assert!(matches!(
        simulate::lsim(&d, &DMatrix::zeros(2, 3), None).unwrap_err(),
        Error::Shape { what: "u", .. }
    ));
    assert!(matches!(
        simulate::lsim(&d, &DMatrix::zeros(1, 0), None).unwrap_err(),
        Error::Shape { what: "u", .. }
    ));
    let mut u = DMatrix::zeros(1, 3);
    u[(0, 2)] = f64::NAN;
    assert_eq!(
        simulate::lsim(&d, &u, None).unwrap_err(),
        Error::NonFinite {
            what: "u",
            row: 0,
            col: 2
        }
    );
    let x0 = DVector::zeros(2);
    assert!(matches!(
        simulate::lsim(&d, &DMatrix::zeros(1, 3), Some(&x0)).unwrap_err(),
        Error::Shape { what: "x0", .. }
    ));
    let x0 = DVector::from_element(1, f64::INFINITY);
    assert_eq!(
        simulate::lsim(&d, &DMatrix::zeros(1, 3), Some(&x0)).unwrap_err(),
        Error::NonFinite {
            what: "x0",
            row: 0,
            col: 0
        }
    );
    for h in [0.0, -0.1, f64::NAN] {
        let err = simulate::lsim_continuous(&c, &DMatrix::zeros(1, 3), h, None, InputHold::Linear)
            .unwrap_err();
        assert!(matches!(err, Error::InvalidArgument { name: "ts", .. }));
    }
    let err = simulate::step(&d, &StepSettings::new(1, 1.0)).unwrap_err();
    assert!(matches!(err, Error::InvalidArgument { name: "input", .. }));
    let err = simulate::step(&c, &StepSettings::new(0, 1.0)).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidArgument {
            name: "time_step",
            ..
        }
    ));
    let err = simulate::step(&d, &StepSettings::new(0, -1.0)).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidArgument {
            name: "duration",
            ..
        }
    ));
    let err = simulate::step(&d, &StepSettings::new(0, 1e12)).unwrap_err();
    assert!(matches!(err, Error::TooLarge { .. }));
    let err = simulate::step(&d, &StepSettings::new(0, 1.0).with_amplitude(f64::NAN)).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidArgument {
            name: "amplitude",
            ..
        }
    ));
}

#[test]
fn physical_realization_step_in_the_force_input() {
    // x'' + 2 zeta wn x' + wn^2 x = f / m: static deflection f / k
    let (m, c, k) = (1.0, 4.0, 400.0);
    let sys = single_dof(m, c, k)
        .with_force_inputs(["f"], DMatrix::from_element(1, 1, 1.0))
        .unwrap();
    let r = simulate::step(
        &sys.physical().unwrap(),
        &StepSettings::new(0, 6.0)
            .with_amplitude(40.0)
            .with_time_step(1e-3),
    )
    .unwrap();
    assert_relative_eq!(r.outputs()[(0, r.len() - 1)], 40.0 / k, epsilon = 1e-6);
}

/// `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]` written out plainly:
/// the oracle for the loops of every size.
fn plain_recursion(sys: &StateSpace, u: &DMatrix<f64>, x0: &DVector<f64>) -> DMatrix<f64> {
    let mut x = x0.clone();
    let mut y = DMatrix::zeros(sys.n_outputs(), u.ncols());
    for k in 0..u.ncols() {
        y.set_column(k, &(&sys.c * &x + &sys.d * u.column(k)));
        x = &sys.a * &x + &sys.b * u.column(k);
    }
    y
}

#[test]
fn every_loop_size_matches_the_plain_recursion() {
    // orders on both sides of the unrolled loops (up to 8 states), with and
    // without feedthrough
    for n in [1, 2, 5, 8, 9, 13] {
        for feedthrough in [0.0, 0.7] {
            let nf = n as f64;
            let a = DMatrix::from_fn(n, n, |i, j| 0.9 / nf * ((i * 7 + j * 3) as f64).sin());
            let b = DMatrix::from_fn(n, 2, |i, j| ((i + 2 * j) as f64).cos());
            let c = DMatrix::from_fn(3, n, |i, j| ((i * n + j) as f64 * 0.37).sin());
            let d = DMatrix::from_fn(3, 2, |i, j| feedthrough * (i as f64 - j as f64));
            let sys = StateSpace::new_discrete(a, b, c, d, 0.01).unwrap();
            let u = DMatrix::from_fn(2, 50, |i, k| ((k * (i + 1)) as f64 * 0.3).sin());
            let x0 = DVector::from_fn(n, |i, _| 1.0 - 0.1 * i as f64);
            let r = simulate::lsim(&sys, &u, Some(&x0)).unwrap();
            let want = plain_recursion(&sys, &u, &x0);
            assert_relative_eq!(r.outputs().clone(), want, epsilon = 1e-12);
            assert_relative_eq!(r.states().column(0).into_owned(), x0, epsilon = 0.0);
        }
    }
}

#[test]
fn linear_hold_is_exact_for_more_states_than_the_unrolled_loops() {
    // five double integrators x_i'' = u side by side (ten states), u = t:
    // every position is t^3 / 6 and every velocity t^2 / 2
    let n = 10;
    let a = DMatrix::from_fn(
        n,
        n,
        |i, j| if i % 2 == 0 && j == i + 1 { 1.0 } else { 0.0 },
    );
    let b = DMatrix::from_fn(n, 1, |i, _| (i % 2) as f64);
    let sys = StateSpace::new(a, b, DMatrix::identity(n, n), DMatrix::zeros(n, 1)).unwrap();
    let h = 0.1;
    let u = DMatrix::from_fn(1, 31, |_, k| k as f64 * h);
    let r = simulate::lsim_continuous(&sys, &u, h, None, InputHold::Linear).unwrap();
    for k in 0..31 {
        let t = k as f64 * h;
        for i in (0..n).step_by(2) {
            assert_relative_eq!(r.outputs()[(i, k)], t.powi(3) / 6.0, epsilon = 1e-12);
            assert_relative_eq!(r.outputs()[(i + 1, k)], t * t / 2.0, epsilon = 1e-12);
        }
    }
}

#[test]
fn a_step_equals_lsim_of_its_input_record() {
    // the step path forms the input terms once; lsim forms them every
    // sample: both must give the same response, for every loop size
    for n in [1, 3, 8, 9] {
        for feedthrough in [0.0, 0.7] {
            let nf = n as f64;
            let a = DMatrix::from_fn(n, n, |i, j| 0.9 / nf * ((i * 5 + j * 2) as f64).sin());
            let b = DMatrix::from_fn(n, 2, |i, j| ((i + 3 * j) as f64).cos());
            let c = DMatrix::from_fn(3, n, |i, j| ((i * n + j) as f64 * 0.41).sin());
            let d = DMatrix::from_fn(3, 2, |i, j| feedthrough * (1.0 + i as f64 - j as f64));
            let discrete = StateSpace::new_discrete(a, b, c, d, 0.02).unwrap();
            let settings = StepSettings::new(1, 1.0).with_amplitude(-1.5);
            let r = simulate::step(&discrete, &settings).unwrap();
            let u = DMatrix::from_fn(2, 51, |i, _| if i == 1 { -1.5 } else { 0.0 });
            let want = simulate::lsim(&discrete, &u, None).unwrap();
            assert_relative_eq!(r.outputs().clone(), want.outputs().clone(), epsilon = 1e-12);
            assert_relative_eq!(r.states().clone(), want.states().clone(), epsilon = 1e-12);
            assert_eq!(r.input(), &u);
            assert_eq!(r.time(), want.time());
            // the step keeps its record as one column until it is read: a
            // copy taken before the first read still forms the same record
            let outputs_only = simulate::step(&discrete, &settings.without_states()).unwrap();
            let copy = outputs_only.clone();
            assert_eq!(outputs_only.input(), &u);
            assert_eq!(copy.input(), &u);
            assert_eq!(copy, outputs_only);
            assert_ne!(copy, r);
            assert!(format!("{copy:?}").contains("input"));
            // and the response moves: the comparison is not vacuous
            assert!(r.states().column(50).amax() > 1e-3);
        }
    }
    // a continuous system through the exact zero-order hold
    let sys = first_order(0.2);
    let r = simulate::step(
        &sys,
        &StepSettings::new(0, 1.0)
            .with_amplitude(2.0)
            .with_time_step(0.01),
    )
    .unwrap();
    let u = DMatrix::from_element(1, 101, 2.0);
    let want = simulate::lsim_continuous(&sys, &u, 0.01, None, InputHold::Zoh).unwrap();
    assert_relative_eq!(r.outputs().clone(), want.outputs().clone(), epsilon = 1e-14);
    assert_relative_eq!(
        r.outputs()[(0, 100)],
        2.0 * (1.0 - (-5.0_f64).exp()),
        epsilon = 1e-12
    );
}

/// A discrete system of `n` decoupled states `x_i[k+1] = 0.5 x_i[k] + u[k]`
/// with one output per state.
fn decoupled(n: usize) -> StateSpace {
    StateSpace::new_discrete(
        DMatrix::from_diagonal_element(n, n, 0.5),
        DMatrix::from_element(n, 1, 1.0),
        DMatrix::identity(n, n),
        DMatrix::zeros(n, 1),
        1e-3,
    )
    .unwrap()
}

#[test]
fn memory_is_bounded_by_what_the_response_stores() {
    // 64 states and 64 outputs over 1e8 samples: (64 + 1 + 64 + 1) * 8 bytes
    // a sample, 1.04e11 bytes; refused before anything is allocated
    let sys = decoupled(64);
    let settings = StepSettings::new(0, (1e8 - 1.0) * 1e-3);
    match simulate::step(&sys, &settings).unwrap_err() {
        Error::TooLarge {
            what,
            bytes,
            limit,
            reason,
        } => {
            assert_eq!(what, "simulation response");
            assert_eq!(bytes, 130 * 8 * 100_000_000);
            assert_eq!(limit, 1 << 32);
            assert!(reason.contains("64 states"), "{reason}");
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
    // the limit counts the states: one state is 4 numbers a sample, so the
    // same system of one state runs (a short record keeps the test quick)
    let small = decoupled(1);
    let r = simulate::step(&small, &StepSettings::new(0, 0.999)).unwrap();
    assert_eq!(r.len(), 1000);
    assert_relative_eq!(r.outputs()[(0, 999)], 2.0, epsilon = 1e-12);
    // one sample more than 4 GiB / (130 * 8 bytes) is refused
    let per_sample = 130 * 8;
    let most = (1u128 << 32) / per_sample;
    let over = StepSettings::new(0, most as f64 * 1e-3);
    assert!(matches!(
        simulate::step(&sys, &over).unwrap_err(),
        Error::TooLarge { .. }
    ));
    // lsim counts its record too
    let u = DMatrix::zeros(1, 10);
    assert_eq!(simulate::lsim(&sys, &u, None).unwrap().len(), 10);
}

#[test]
fn edited_systems_are_errors_not_panics() {
    let good = decoupled(3);
    let u = DMatrix::from_element(1, 5, 1.0);
    let settings = StepSettings::new(0, 0.004);
    let mut wrong_b = good.clone();
    wrong_b.b = DMatrix::zeros(2, 1);
    let mut nan_a = good.clone();
    nan_a.a[(1, 2)] = f64::NAN;
    let mut wrong_d = good.clone();
    wrong_d.d = DMatrix::zeros(3, 2);
    let mut bad_ts = good.clone();
    bad_ts.ts = Some(-1.0);
    for (sys, what) in [(&wrong_b, "B"), (&nan_a, "A"), (&wrong_d, "D")] {
        for err in [
            simulate::lsim(sys, &u, None).unwrap_err(),
            simulate::step(sys, &settings).unwrap_err(),
        ] {
            let named = match &err {
                Error::Shape { what, .. } | Error::NonFinite { what, .. } => *what,
                other => panic!("unexpected {other:?}"),
            };
            assert_eq!(named, what);
        }
    }
    assert!(matches!(
        simulate::lsim(&bad_ts, &u, None).unwrap_err(),
        Error::InvalidArgument { name: "ts", .. }
    ));
    let mut continuous = good.clone();
    continuous.ts = None;
    continuous.c = DMatrix::zeros(3, 4);
    assert!(matches!(
        simulate::lsim_continuous(&continuous, &u, 0.1, None, InputHold::Zoh).unwrap_err(),
        Error::Shape { what: "C", .. }
    ));
}

#[test]
fn every_order_from_1_to_70_matches_the_plain_recursion() {
    // every tile height of the blocked loop, one and several tiles, with
    // feedthrough and two inputs, for lsim, a step and a linear hold
    for n in 1..=70 {
        let nf = n as f64;
        let a = DMatrix::from_fn(n, n, |i, j| 0.9 / nf * ((i * 7 + j * 3) as f64).sin());
        let b = DMatrix::from_fn(n, 2, |i, j| ((i + 2 * j) as f64).cos());
        let c = DMatrix::from_fn(2, n, |i, j| ((i * n + j) as f64 * 0.37).sin());
        let d = DMatrix::from_fn(2, 2, |i, j| 0.3 * (i as f64 - j as f64 + 0.5));
        let sys = StateSpace::new_discrete(a, b, c, d, 0.01).unwrap();
        let u = DMatrix::from_fn(2, 40, |i, k| ((k * (i + 1)) as f64 * 0.3).sin());
        let x0 = DVector::from_fn(n, |i, _| 1.0 - 0.01 * i as f64);
        let r = simulate::lsim(&sys, &u, Some(&x0)).unwrap();
        let want = plain_recursion(&sys, &u, &x0);
        assert_relative_eq!(r.outputs().clone(), want, epsilon = 1e-12);
        let settings = StepSettings::new(1, 0.39).with_amplitude(0.5);
        let step = simulate::step(&sys, &settings).unwrap();
        let record = DMatrix::from_fn(2, 40, |i, _| if i == 1 { 0.5 } else { 0.0 });
        let want = plain_recursion(&sys, &record, &DVector::zeros(n));
        assert_relative_eq!(step.outputs().clone(), want, epsilon = 1e-12);
    }
}
