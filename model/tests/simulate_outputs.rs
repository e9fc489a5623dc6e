//! The outputs-only responses (`lsim_outputs`, `lsim_continuous_outputs`,
//! `StepSettings::without_states`) against the full record of `lsim` and
//! `step`: the same outputs to rounding on stable, marginally stable and
//! growing systems, the same error on diverging ones, and the shapes.

use lumped_model::simulate::{self, InputHold, StepSettings};
use lumped_model::{Error, StateSpace};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

mod common;
use common::proptest_config;

/// Largest difference between two output records, relative to the larger
/// of the reference's largest entry and 1e-300.
fn relative_gap(got: &DMatrix<f64>, want: &DMatrix<f64>) -> f64 {
    assert_eq!(got.shape(), want.shape());
    let scale = want.amax().max(1e-300);
    (got - want).amax() / scale
}

fn discrete(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>, d: DMatrix<f64>) -> StateSpace {
    StateSpace::new_discrete(a, b, c, d, 1e-3).unwrap()
}

/// Compares `lsim_outputs` with `lsim` and returns the relative gap.
fn lsim_gap(sys: &StateSpace, u: &DMatrix<f64>, x0: Option<&DVector<f64>>) -> f64 {
    let full = simulate::lsim(sys, u, x0).unwrap();
    let only = simulate::lsim_outputs(sys, u, x0).unwrap();
    assert_eq!(only.states().shape(), (sys.n_states(), 0));
    assert_eq!(only.time(), full.time());
    assert_eq!(only.input(), full.input());
    relative_gap(only.outputs(), full.outputs())
}

/// Compares a step without states with the full step and returns the relative gap.
fn step_gap(sys: &StateSpace, settings: &StepSettings) -> f64 {
    let full = simulate::step(sys, settings).unwrap();
    let only = simulate::step(sys, &settings.without_states()).unwrap();
    assert_eq!(only.states().shape(), (sys.n_states(), 0));
    assert_eq!(only.time(), full.time());
    relative_gap(only.outputs(), full.outputs())
}

/// A random `n x n` matrix scaled to Frobenius norm `radius` (so spectral
/// radius at most `radius`).
fn scaled(values: Vec<f64>, n: usize, radius: f64) -> DMatrix<f64> {
    let a = DMatrix::from_vec(n, n, values);
    let norm = a.norm().max(1e-300);
    a * (radius / norm)
}

#[derive(Debug)]
struct Case {
    sys: StateSpace,
    u: DMatrix<f64>,
    x0: DVector<f64>,
}

/// Random stable discrete systems of 1 to 64 states, 1 to 3 inputs, 1 to
/// `n + 3` outputs (more outputs than states included), records of 1 to
/// 700 samples.
fn stable_case() -> impl Strategy<Value = Case> {
    (1usize..=64, 1usize..=3, 0usize..=3, 1usize..=700)
        .prop_flat_map(|(n, m, extra, len)| {
            let p = 1 + (n + extra) % (n + 3);
            (
                prop::collection::vec(-1.0..1.0_f64, n * n),
                0.3..0.999_f64,
                prop::collection::vec(-2.0..2.0_f64, n * m),
                prop::collection::vec(-2.0..2.0_f64, p * n),
                prop::collection::vec(-2.0..2.0_f64, p * m),
                prop::collection::vec(-1.0..1.0_f64, m * len),
                prop::collection::vec(-1.0..1.0_f64, n),
                Just((n, m, p, len)),
            )
        })
        .prop_map(|(a, radius, b, c, d, u, x0, (n, m, p, len))| Case {
            sys: discrete(
                scaled(a, n, radius),
                DMatrix::from_vec(n, m, b),
                DMatrix::from_vec(p, n, c),
                DMatrix::from_vec(p, m, d),
            ),
            u: DMatrix::from_vec(m, len, u),
            x0: DVector::from_vec(x0),
        })
}

proptest! {
    #![proptest_config(proptest_config(40, 0x5eed_0051_u64))]

    #[test]
    fn lsim_outputs_are_those_of_lsim(case in stable_case()) {
        let gap = lsim_gap(&case.sys, &case.u, Some(&case.x0));
        prop_assert!(gap < 1e-12, "relative gap {gap:e}");
    }

    #[test]
    fn steps_without_states_are_those_of_the_full_step(case in stable_case(), input in 0usize..3) {
        let input = input % case.sys.n_inputs();
        // a long step: the block size is well above 1
        let settings = StepSettings::new(input, 2.0).with_amplitude(0.7);
        let gap = step_gap(&case.sys, &settings);
        prop_assert!(gap < 1e-12, "relative gap {gap:e}");
    }

    #[test]
    fn continuous_outputs_are_those_of_lsim_continuous(
        case in stable_case(), linear in any::<bool>()
    ) {
        // the discrete case's A as a stable continuous matrix: A - 1.5 I
        let n = case.sys.n_states();
        let a = &case.sys.a * 40.0 - DMatrix::<f64>::identity(n, n) * 60.0;
        let sys = StateSpace::new(a, case.sys.b.clone(), case.sys.c.clone(), case.sys.d.clone())
            .unwrap();
        let hold = if linear { InputHold::Linear } else { InputHold::Zoh };
        let full = simulate::lsim_continuous(&sys, &case.u, 1e-3, Some(&case.x0), hold).unwrap();
        let only =
            simulate::lsim_continuous_outputs(&sys, &case.u, 1e-3, Some(&case.x0), hold).unwrap();
        assert_eq!(only.states().shape(), (n, 0));
        let gap = relative_gap(only.outputs(), full.outputs());
        prop_assert!(gap < 1e-12, "relative gap {gap:e}");
    }
}

/// A rotation by `angle` scaled by `radius`, as a 2 x 2 block.
fn rotation(angle: f64, radius: f64) -> DMatrix<f64> {
    let (s, c) = angle.sin_cos();
    DMatrix::from_row_slice(2, 2, &[c, -s, s, c]) * radius
}

/// Block-diagonal matrix of the given blocks.
fn block_diagonal(blocks: &[DMatrix<f64>]) -> DMatrix<f64> {
    let n: usize = blocks.iter().map(DMatrix::nrows).sum();
    let mut a = DMatrix::zeros(n, n);
    let mut at = 0;
    for b in blocks {
        a.view_mut((at, at), b.shape()).copy_from(b);
        at += b.nrows();
    }
    a
}

/// A system with the given `A`, every input on every state and every
/// state seen, with a dense random-looking but fixed mixing.
fn mixed(a: DMatrix<f64>, m: usize, p: usize) -> StateSpace {
    let n = a.nrows();
    // mix the modes with a fixed well-conditioned similarity T = I + 0.3 S
    let t = DMatrix::from_fn(n, n, |i, j| {
        f64::from(i == j) + 0.3 * (((i * 7 + j * 13) % 11) as f64 / 11.0 - 0.5)
    });
    let t_inv = t.clone().try_inverse().unwrap();
    let a = &t * a * t_inv;
    let b = DMatrix::from_fn(n, m, |i, j| ((i + 2 * j) % 5) as f64 - 2.0);
    let c = DMatrix::from_fn(p, n, |i, j| ((3 * i + j) % 7) as f64 / 3.0 - 1.0);
    let d = DMatrix::from_fn(p, m, |i, j| (i + j) as f64 * 0.25);
    discrete(a, b, c, d)
}

#[test]
fn marginally_stable_systems_agree_over_long_records() {
    // Undamped modes keep every rounding error of either computation: each
    // drifts from the exact response by about N eps relative (5000 samples,
    // 1e-12), so the bound is a few times that. Undamped rotations and a double integrator (a Jordan block at 1),
    // 1 to 64 states' worth of them
    for modes in [1, 3, 8, 16, 32] {
        let mut blocks: Vec<DMatrix<f64>> = (0..modes)
            .map(|k| rotation(0.01 + 0.37 * k as f64, 1.0))
            .collect();
        blocks.push(DMatrix::from_row_slice(2, 2, &[1.0, 1e-3, 0.0, 1.0]));
        let a = block_diagonal(&blocks);
        let sys = mixed(a, 2, 3);
        let n = sys.n_states();
        let len = 5000;
        let u = DMatrix::from_fn(2, len, |i, k| ((k * (i + 3)) % 17) as f64 / 17.0 - 0.5);
        let x0 = DVector::from_fn(n, |i, _| (i as f64 * 0.7).sin());
        let bound = 5.0 * len as f64 * f64::EPSILON;
        let gap = lsim_gap(&sys, &u, Some(&x0));
        assert!(gap < bound, "{n} states: relative gap {gap:e}");
        let gap = step_gap(&sys, &StepSettings::new(1, 5.0));
        assert!(gap < bound, "{n} states, step: relative gap {gap:e}");
    }
}

#[test]
fn growing_systems_agree_while_they_stay_finite() {
    // unstable modes (radius 1.002) that grow by e^10 over the record
    for modes in [1, 4, 12, 30] {
        let blocks: Vec<DMatrix<f64>> = (0..modes)
            .map(|k| rotation(0.05 + 0.29 * k as f64, 1.002 - 0.004 * (k % 2) as f64))
            .collect();
        let sys = mixed(block_diagonal(&blocks), 1, 2);
        let u = DMatrix::from_fn(1, 5000, |_, k| (k as f64 * 0.01).cos());
        let gap = lsim_gap(&sys, &u, None);
        assert!(
            gap < 1e-12,
            "{} states: relative gap {gap:e}",
            sys.n_states()
        );
        let gap = step_gap(&sys, &StepSettings::new(0, 4.999));
        assert!(
            gap < 1e-12,
            "{} states, step: relative gap {gap:e}",
            sys.n_states()
        );
    }
}

#[test]
fn powers_that_overflow_fall_back_to_shorter_blocks() {
    // x[k+1] = 1e10 x[k] + u: x[30] is about 1e290, finite, while A^32 is
    // not; the blocks shrink until the stacked matrix is finite
    let sys = discrete(
        DMatrix::from_element(1, 1, 1e10),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(2, 1, 1.0),
        DMatrix::zeros(2, 1),
    );
    let settings = StepSettings::new(0, 29e-3);
    let gap = step_gap(&sys, &settings);
    assert!(gap < 1e-12, "relative gap {gap:e}");
    let u = DMatrix::from_fn(1, 30, |_, k| 1.0 + k as f64);
    let gap = lsim_gap(&sys, &u, None);
    assert!(gap < 1e-12, "relative gap {gap:e}");
}

/// Both calls fail with `Error::Unsupported` (the response overflows f64).
fn both_refuse(sys: &StateSpace, u: &DMatrix<f64>) {
    let full = simulate::lsim(sys, u, None);
    let only = simulate::lsim_outputs(sys, u, None);
    assert!(matches!(full, Err(Error::Unsupported { .. })), "{full:?}");
    assert!(matches!(only, Err(Error::Unsupported { .. })), "{only:?}");
    let duration = (u.ncols() - 1) as f64 * 1e-3;
    let settings = StepSettings::new(0, duration);
    let full = simulate::step(sys, &settings);
    let only = simulate::step(sys, &settings.without_states());
    assert!(matches!(full, Err(Error::Unsupported { .. })), "{full:?}");
    assert!(matches!(only, Err(Error::Unsupported { .. })), "{only:?}");
}

#[test]
fn diverging_systems_are_refused_like_lsim_refuses_them() {
    // an observable mode at 3: 3^700 overflows
    for n in [1, 5, 20, 64] {
        let a = DMatrix::from_fn(n, n, |i, j| if i == j { 3.0 } else { 0.01 });
        let sys = discrete(
            a,
            DMatrix::from_element(n, 1, 1.0),
            DMatrix::from_element(1, n, 1.0),
            DMatrix::zeros(1, 1),
        );
        both_refuse(&sys, &DMatrix::from_element(1, 1000, 1.0));
    }
    // a mode at 3 that the output does not see: the states overflow, the
    // outputs stay finite; lsim refuses it, so must the outputs-only path,
    // whether the overflow falls in the last block or before it
    let sys = discrete(
        DMatrix::from_row_slice(2, 2, &[0.5, 0.0, 0.0, 3.0]),
        DMatrix::from_element(2, 1, 1.0),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    );
    for len in [700, 701, 1000, 5000] {
        both_refuse(&sys, &DMatrix::from_element(1, len, 1.0));
    }
    // just below the overflow (3^645 is about 1e307): both succeed
    let u = DMatrix::from_element(1, 640, 1.0);
    assert!(simulate::lsim(&sys, &u, None).is_ok());
    assert!(simulate::lsim_outputs(&sys, &u, None).is_ok());
}

#[test]
fn input_terms_that_overflow_are_refused_like_lsim_refuses_them() {
    // B u = 1e300 * 1e10 overflows: x[1] is infinite in the recursion
    let sys = discrete(
        DMatrix::from_element(1, 1, 0.5),
        DMatrix::from_element(1, 1, 1e300),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    );
    let settings = StepSettings::new(0, 1.0).with_amplitude(1e10);
    let full = simulate::step(&sys, &settings);
    let only = simulate::step(&sys, &settings.without_states());
    assert!(matches!(full, Err(Error::Unsupported { .. })), "{full:?}");
    assert!(matches!(only, Err(Error::Unsupported { .. })), "{only:?}");
    // one sample: x[1] is never formed, y[0] = 0 for both
    let settings = StepSettings::new(0, 0.0).with_amplitude(1e10);
    let full = simulate::step(&sys, &settings).unwrap();
    let only = simulate::step(&sys, &settings.without_states()).unwrap();
    assert_eq!(full.outputs(), only.outputs());
    let u = DMatrix::from_element(1, 50, 1e10);
    let full = simulate::lsim(&sys, &u, None);
    let only = simulate::lsim_outputs(&sys, &u, None);
    assert!(matches!(full, Err(Error::Unsupported { .. })), "{full:?}");
    assert!(matches!(only, Err(Error::Unsupported { .. })), "{only:?}");
}

#[test]
fn one_sample_and_no_samples() {
    let sys = mixed(DMatrix::from_diagonal_element(3, 3, 0.5), 2, 4);
    let x0 = DVector::from_row_slice(&[1.0, -2.0, 0.5]);
    // one sample: y[0] = C x0 + D u[0]
    let u = DMatrix::from_column_slice(2, 1, &[0.3, -0.4]);
    let r = simulate::lsim_outputs(&sys, &u, Some(&x0)).unwrap();
    let want = &sys.c * &x0 + &sys.d * u.column(0);
    assert_eq!(r.len(), 1);
    assert!((r.outputs().column(0) - want).amax() < 1e-15);
    // a step of duration 0 is one sample at rest: y[0] = D u
    let r = simulate::step(&sys, &StepSettings::new(1, 0.0).without_states()).unwrap();
    assert_eq!(r.outputs().shape(), (4, 1));
    let want = sys.d.column(1).into_owned();
    assert!((r.outputs().column(0) - want).amax() < 1e-15);
    // no samples: the same error as lsim's
    let empty = DMatrix::zeros(2, 0);
    let full = simulate::lsim(&sys, &empty, None).unwrap_err();
    let only = simulate::lsim_outputs(&sys, &empty, None).unwrap_err();
    assert!(matches!(only, Error::Shape { what: "u", .. }), "{only:?}");
    assert_eq!(format!("{full}"), format!("{only}"));
}

#[test]
fn systems_without_inputs_or_outputs() {
    // no inputs: the free response from x0
    let a = rotation(0.3, 0.99);
    let sys = discrete(
        a,
        DMatrix::zeros(2, 0),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.5]),
        DMatrix::zeros(1, 0),
    );
    let x0 = DVector::from_row_slice(&[1.0, 0.0]);
    let gap = lsim_gap(&sys, &DMatrix::zeros(0, 3000), Some(&x0));
    assert!(gap < 1e-12, "relative gap {gap:e}");
    // no outputs: an empty record, and the states are still checked
    let sys = discrete(
        DMatrix::from_element(1, 1, 3.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(0, 1),
    );
    let r = simulate::lsim_outputs(&sys, &DMatrix::from_element(1, 10, 1.0), None).unwrap();
    assert_eq!(r.outputs().shape(), (0, 10));
    both_refuse(&sys, &DMatrix::from_element(1, 1000, 1.0));
}

#[test]
fn outputs_only_of_a_continuous_system_is_discrete_only_where_it_should_be() {
    let continuous = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let u = DMatrix::from_element(1, 5, 1.0);
    assert!(matches!(
        simulate::lsim_outputs(&continuous, &u, None),
        Err(Error::Unsupported { .. })
    ));
    let sampled = continuous
        .discretize(0.1, lumped_model::Discretization::Zoh)
        .unwrap();
    assert!(matches!(
        simulate::lsim_continuous_outputs(&sampled, &u, 0.1, None, InputHold::Zoh),
        Err(Error::Unsupported { .. })
    ));
    // a continuous step without states is the exact response 1 - e^-t
    let r = simulate::step(
        &continuous,
        &StepSettings::new(0, 3.0)
            .with_time_step(1e-3)
            .without_states(),
    )
    .unwrap();
    let t = r.time()[3000];
    assert!((r.outputs()[(0, 3000)] - (1.0 - (-t).exp())).abs() < 1e-12);
}

#[test]
fn a_static_gain_without_states() {
    // n = 0: y = D u
    let sys = discrete(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, 2),
        DMatrix::zeros(1, 0),
        DMatrix::from_row_slice(1, 2, &[2.0, -1.0]),
    );
    let u = DMatrix::from_fn(2, 300, |i, k| (i + k) as f64);
    let r = simulate::lsim_outputs(&sys, &u, None).unwrap();
    assert!((r.outputs()[(0, 7)] - (2.0 * 7.0 - 8.0)).abs() < 1e-15);
    let gap = lsim_gap(&sys, &u, None);
    assert!(gap < 1e-15, "relative gap {gap:e}");
    let gap = step_gap(&sys, &StepSettings::new(0, 0.5));
    assert!(gap < 1e-15, "relative gap {gap:e}");
}

#[test]
fn long_marginally_stable_records_drift_like_lsim() {
    // 1e6 samples of undamped rotations and a double integrator: the two
    // computations round differently, each drifting by about N eps relative
    let mut blocks: Vec<DMatrix<f64>> = (0..3)
        .map(|k| rotation(0.013 + 0.41 * k as f64, 1.0))
        .collect();
    blocks.push(DMatrix::from_row_slice(2, 2, &[1.0, 1e-3, 0.0, 1.0]));
    let sys = mixed(block_diagonal(&blocks), 2, 3);
    let len = 1_000_000;
    let u = DMatrix::from_fn(2, len, |i, k| ((k * (i + 3)) % 17) as f64 / 17.0 - 0.5);
    let x0 = DVector::from_fn(sys.n_states(), |i, _| (i as f64 * 0.7).sin());
    let gap = lsim_gap(&sys, &u, Some(&x0));
    assert!(
        gap < 5.0 * len as f64 * f64::EPSILON,
        "relative gap {gap:e}"
    );
}

#[test]
fn inputs_of_1e300_agree_with_lsim() {
    // B u, C x and D u all near 1e300 but finite, alternating signs
    let sys = mixed(
        block_diagonal(&[rotation(0.3, 0.9), rotation(1.1, 0.5)]),
        2,
        5,
    );
    let u = DMatrix::from_fn(
        2,
        3000,
        |i, k| if (k + i) % 2 == 0 { 1e300 } else { -1e300 },
    );
    let gap = lsim_gap(&sys, &u, None);
    assert!(gap < 1e-12, "relative gap {gap:e}");
}

#[test]
fn a_state_that_overflows_between_block_boundaries_is_not_seen() {
    // x2 = 1e200 pushes x1 = 1e200 x2 beyond f64 for one sample; A^2 = 0, so
    // the state two samples on is 0 again. lsim forms x1 and refuses; the
    // outputs-only path forms the states every s samples only, and its
    // outputs (x2: 1e200, then 0) are exact (documented at lsim_outputs)
    let sys = discrete(
        DMatrix::from_row_slice(2, 2, &[0.0, 1e200, 0.0, 0.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[0.0, 1.0]),
        DMatrix::zeros(1, 1),
    );
    let u = DMatrix::zeros(1, 1000);
    let x0 = DVector::from_row_slice(&[0.0, 1e200]);
    let full = simulate::lsim(&sys, &u, Some(&x0));
    assert!(matches!(full, Err(Error::Unsupported { .. })), "{full:?}");
    let only = simulate::lsim_outputs(&sys, &u, Some(&x0)).unwrap();
    let mut want = DMatrix::zeros(1, 1000);
    want[(0, 0)] = 1e200;
    assert_eq!(only.outputs(), &want);
}

#[test]
fn a_nan_input_at_one_sample_is_refused() {
    // one NaN in a long record: refused before any block is formed (a NaN in
    // a block's input columns would reach the earlier samples of the block
    // through the zero entries of the Toeplitz matrix)
    let sys = mixed(
        block_diagonal(&[rotation(0.3, 0.9), rotation(1.1, 0.5)]),
        2,
        3,
    );
    let mut u = DMatrix::from_element(2, 2000, 0.5);
    u[(1, 1234)] = f64::NAN;
    let only = simulate::lsim_outputs(&sys, &u, None);
    assert!(
        matches!(only, Err(Error::NonFinite { what: "u", .. })),
        "{only:?}"
    );
    let sys = StateSpace::new(
        &sys.a * 40.0 - DMatrix::<f64>::identity(4, 4) * 60.0,
        sys.b.clone(),
        sys.c.clone(),
        sys.d.clone(),
    )
    .unwrap();
    for hold in [InputHold::Zoh, InputHold::Linear] {
        let only = simulate::lsim_continuous_outputs(&sys, &u, 1e-3, None, hold);
        assert!(
            matches!(only, Err(Error::NonFinite { what: "u", .. })),
            "{only:?}"
        );
    }
}

#[test]
fn stiff_graded_steps_agree_with_the_full_step() {
    // 1 kHz sampling of modes from about 0.2 Hz to 160 Hz, with decays
    // per sample from 1e-4 to 0.8 (stiff) and gains spread over six decades
    // (graded), over the design loop's 10 s: the boundary states and the
    // matrix product of the outputs (`step_outputs.rs`) against the recursion
    for (modes, m, p) in [(6, 1, 1), (12, 2, 2), (19, 1, 1), (25, 2, 3)] {
        let blocks: Vec<DMatrix<f64>> = (0..modes)
            .map(|k| {
                let f = k as f64 / (modes - 1) as f64;
                let radius = 1.0 - 1e-4 * 10f64.powf(3.3 * f);
                rotation(1e-3 * 10f64.powf(3.0 * f), radius)
            })
            .collect();
        let mut sys = mixed(block_diagonal(&blocks), m, p);
        let n = sys.n_states();
        let scale = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                10f64.powf(6.0 * i as f64 / n as f64 - 3.0)
            } else {
                0.0
            }
        });
        let inverse = scale.clone().try_inverse().unwrap();
        sys.a = &scale * &sys.a * &inverse;
        sys.b = &scale * &sys.b;
        sys.c = &sys.c * &inverse;
        let gap = step_gap(&sys, &StepSettings::new(m - 1, 10.0).with_amplitude(0.01));
        assert!(gap < 1e-12, "{n} states: relative gap {gap:e}");
    }
}
