//! The crew seat's digital controller designed at compile time
//! (`lumped::fixed`) against the run-time design and simulation and a
//! 50-digit reference (tests/fixtures/make_fixed_fixtures.py): the paper's
//! 2 kHz loop with integral action on the travel, Bryson weights of
//! examples/paper/seat.rs.

use lumped::control::{augment_integral_names, dlqr as runtime_dlqr};
use lumped::fixed::{
    self, Controller, FixedDiscrete, Form, augment_integral, closed_loop, dlqr,
    integral_state_feedback, is_stable_discrete, observer_controller, output_weight, select,
};
use lumped::models::CrewSeat;
use lumped::nalgebra::{DMatrix, DVector, SMatrix};
use lumped::simulate;
use lumped::{Discretization, FixedStateSpace, SecondOrderModel, StateSpace};

const TS: f64 = 0.0005;
/// Bryson weights: travel 0.2 mm, integral 1e-5 m s, force 5 kN.
const TRAVEL_MAX: f64 = 2e-4;
const INTEGRAL_MAX: f64 = 1e-5;
const FORCE_MAX: f64 = 5_000.0;

const SEAT: FixedStateSpace<4, 2, 2> = match CrewSeat::DEFAULT.proper_state_space() {
    Some(s) => s,
    None => panic!("singular mass matrix"),
};
const PLANT: FixedDiscrete<4, 2, 2> = SEAT.zoh(TS);
const TRAVEL: usize = fixed::index_of(&CrewSeat::PROPER_OUTPUTS, "travel");
const W: usize = fixed::index_of(&CrewSeat::DISPLACEMENT_INPUTS, "w");
const U: usize = CrewSeat::N_W + fixed::index_of(&CrewSeat::FORCE_INPUTS, "u");
const FORCE: FixedDiscrete<4, 1, 1> = select(&PLANT, [U], [TRAVEL]);
const AUG: FixedDiscrete<5, 1, 2> = augment_integral(&FORCE, [0]);
const Q: SMatrix<f64, 5, 5> = output_weight(
    &AUG.c,
    [
        1.0 / (TRAVEL_MAX * TRAVEL_MAX),
        1.0 / (INTEGRAL_MAX * INTEGRAL_MAX),
    ],
);
const R: SMatrix<f64, 1, 1> = SMatrix::<f64, 1, 1>::new(1.0 / (FORCE_MAX * FORCE_MAX));
const K: SMatrix<f64, 1, 5> = dlqr(&AUG.a, &AUG.b, &Q, &R);
const _: () = assert!(is_stable_discrete(&closed_loop(&AUG.a, &AUG.b, &K)));
const CTRL: FixedDiscrete<1, 4, 1> = integral_state_feedback::<4, 1, 5, 1, 2>(&AUG, &K);

fn dynamic<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

fn relative(got: &DMatrix<f64>, want: &DMatrix<f64>) -> f64 {
    (got - want).amax() / want.amax()
}

fn fixture_matrix(v: &serde_json::Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).expect("rows");
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

#[test]
fn const_zoh_of_the_seat_matches_the_runtime_and_50_digits() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/fixed_seat_zoh.json"
    );
    let fx: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("json");
    // the fixture holds the matrices the generated code computes
    assert_eq!(fixture_matrix(&fx["a"]), dynamic(&SEAT.a));
    assert_eq!(fixture_matrix(&fx["b"]), dynamic(&SEAT.b));
    let (ad_exact, bd_exact) = (
        fixture_matrix(&fx["ad_exact"]),
        fixture_matrix(&fx["bd_exact"]),
    );
    let run = CrewSeat::DEFAULT
        .proper()
        .expect("proper")
        .discretize(TS, Discretization::Zoh)
        .expect("zoh");
    let (ad, bd) = (dynamic(&PLANT.a), dynamic(&PLANT.b));
    let errors = [
        relative(&ad, &ad_exact),
        relative(&bd, &bd_exact),
        relative(&run.a, &ad_exact),
        relative(&run.b, &bd_exact),
        relative(&ad, &run.a),
        relative(&bd, &run.b),
    ];
    println!(
        "seat ZOH at 2 kHz: const Ad {:.1e} Bd {:.1e}, run-time Ad {:.1e} Bd {:.1e}, const vs run-time {:.1e} {:.1e}",
        errors[0], errors[1], errors[2], errors[3], errors[4], errors[5]
    );
    assert!(errors[0] <= 1e-15 && errors[1] <= 1e-15, "{errors:?}");
    assert!(errors[4] <= 1e-15 && errors[5] <= 1e-15, "{errors:?}");
    // the const item and a run-time call of the same const fn agree to the bit
    let again = SEAT.zoh(std::hint::black_box(TS));
    assert_eq!(again, PLANT);
}

#[test]
fn const_dlqr_gain_equals_the_runtime_design() {
    // the run-time design of examples/paper/seat.rs (lqr_design)
    let generated = CrewSeat::DEFAULT
        .proper()
        .and_then(|s| s.select_names(&["w", "u"], &["travel"]))
        .and_then(|s| s.discretize(TS, Discretization::Zoh))
        .expect("plant");
    let aug = augment_integral_names(&generated, &["travel"]).expect("aug");
    let force = aug.select_names(&["u"], &["travel"]).expect("force");
    let mut q = force.c.transpose() * &force.c / TRAVEL_MAX.powi(2);
    let integral = aug.state_index("int(travel)").expect("index");
    q[(integral, integral)] += INTEGRAL_MAX.powi(-2);
    let r = DMatrix::from_element(1, 1, FORCE_MAX.powi(-2));
    let lqr = runtime_dlqr(&force.a, &force.b, &q, &r).expect("dlqr");
    let error = relative(&dynamic(&K), lqr.gain());
    let poles = lqr.closed_loop_poles();
    let nearest = poles
        .iter()
        .fold(f64::INFINITY, |m, p| m.min((p - 1.0).norm()));
    println!(
        "seat gain {K:.6e}\nconst vs run-time {error:.1e}; closed-loop poles {poles:?}, nearest to 1 at {nearest:.1e}"
    );
    assert!(error <= 1e-9, "{error:e}");
    assert!(relative(&dynamic(&AUG.a), &force.a) <= 1e-15);
    // the compiler's evaluation and a run-time call of the same const fn agree to the bit
    let at_run_time = dlqr(&std::hint::black_box(AUG).a, &AUG.b, &Q, &R);
    assert_eq!(at_run_time, K);
}

/// One closed-loop run: the ZOH plant (inputs `[w, u]`) and a controller
/// whose input is the plant state; returns the travel and the force.
fn run_loop<T: fixed::Scalar>(
    mut ctrl: Controller<1, 4, 1, T>,
    steps: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (a, b) = (dynamic(&PLANT.a), dynamic(&PLANT.b));
    let mut x = DVector::<f64>::zeros(4);
    let (mut travel, mut force) = (Vec::new(), Vec::new());
    for _ in 0..steps {
        let y = [0, 1, 2, 3].map(|i| T::from_f64(x[i]));
        let u = ctrl.step(&y)[0].to_f64();
        travel.push((dynamic(&PLANT.c).row(TRAVEL) * &x)[0]);
        force.push(u);
        let mut input = DVector::zeros(2);
        input[W] = 0.01; // a 1 cm floor step
        input[U] = u;
        x = &a * &x + &b * input;
    }
    (travel, force)
}

/// The closed loop `[x; x_i]` with floor input `w`, outputs travel and force,
/// for the controller matrices given.
fn closed_loop_system(ac: f64, bc: &DMatrix<f64>, cc: f64, dc: &DMatrix<f64>) -> StateSpace {
    let (a, b) = (dynamic(&PLANT.a), dynamic(&PLANT.b));
    let (bw, bu) = (b.column(W).into_owned(), b.column(U).into_owned());
    let mut acl = DMatrix::zeros(5, 5);
    acl.view_mut((0, 0), (4, 4)).copy_from(&(&a + &bu * dc));
    acl.view_mut((0, 4), (4, 1)).copy_from(&(&bu * cc));
    acl.view_mut((4, 0), (1, 4)).copy_from(bc);
    acl[(4, 4)] = ac;
    let mut bcl = DMatrix::zeros(5, 1);
    bcl.view_mut((0, 0), (4, 1)).copy_from(&bw);
    let mut ccl = DMatrix::zeros(2, 5);
    ccl.view_mut((0, 0), (1, 4))
        .copy_from(&dynamic(&PLANT.c).row(TRAVEL));
    ccl.view_mut((1, 0), (1, 4)).copy_from(dc);
    ccl[(1, 4)] = cc;
    StateSpace::new_discrete(acl, bcl, ccl, DMatrix::zeros(2, 1), TS).expect("loop")
}

fn max_relative(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    got.iter()
        .zip(want)
        .fold(0.0f64, |m, (g, w)| m.max((g - w).abs()))
        / scale
}

#[test]
fn the_no_std_controller_reproduces_the_runtime_closed_loop_simulation() {
    let steps = 4000; // 2 s
    let (travel, force) = run_loop(
        Controller::<1, 4, 1>::from_design(&CTRL, Form::Shift),
        steps,
    );
    let sys = closed_loop_system(
        CTRL.a[(0, 0)],
        &dynamic(&CTRL.b),
        CTRL.c[(0, 0)],
        &dynamic(&CTRL.d),
    );
    let response =
        simulate::lsim(&sys, &DMatrix::from_element(1, steps, 0.01), None).expect("lsim");
    let (t_ref, f_ref) = (
        response.output_at(0).expect("travel"),
        response.output_at(1).expect("force"),
    );
    let (et, ef) = (max_relative(&travel, &t_ref), max_relative(&force, &f_ref));
    println!("f64 controller vs lsim: travel {et:.1e}, force {ef:.1e}");
    assert!(et <= 1e-12 && ef <= 1e-12, "{et:e} {ef:e}");
    // the integral action brings the travel back to zero
    assert!(travel[steps - 1].abs() < 1e-2 * t_ref.iter().fold(0.0f64, |m, v| m.max(v.abs())));
    // the delta form in f64 is the same loop to rounding
    let (travel_d, _) = run_loop(
        Controller::<1, 4, 1>::from_design(&CTRL, Form::Delta),
        steps,
    );
    assert!(max_relative(&travel_d, &t_ref) <= 1e-10);
}

/// Largest distance between the closed-loop poles of `got` and `want`
/// (paired in sorted order) and the pole nearest to one of each.
fn pole_shift(got: &StateSpace, want: &StateSpace) -> f64 {
    let sorted = |s: &StateSpace| {
        let mut p: Vec<_> = s.a.complex_eigenvalues().iter().copied().collect();
        p.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        p
    };
    sorted(got)
        .iter()
        .zip(sorted(want))
        .fold(0.0f64, |m, (g, w)| m.max((g - w).norm()))
}

fn round32(m: &DMatrix<f64>) -> DMatrix<f64> {
    m.map(|v| f64::from(v as f32))
}

#[test]
fn f32_controller_keeps_the_seat_design_in_both_forms() {
    let steps = 4000;
    let (t64, _) = run_loop(
        Controller::<1, 4, 1>::from_design(&CTRL, Form::Shift),
        steps,
    );
    let (t32, _) = run_loop(
        Controller::<1, 4, 1, f32>::from_design(&CTRL, Form::Shift),
        steps,
    );
    let (t32d, _) = run_loop(
        Controller::<1, 4, 1, f32>::from_design(&CTRL, Form::Delta),
        steps,
    );
    let (e_shift, e_delta) = (max_relative(&t32, &t64), max_relative(&t32d, &t64));
    // the closed loop with the coefficients the f32 controllers hold
    let exact = closed_loop_system(
        CTRL.a[(0, 0)],
        &dynamic(&CTRL.b),
        CTRL.c[(0, 0)],
        &dynamic(&CTRL.d),
    );
    let shift = closed_loop_system(
        f64::from(CTRL.a[(0, 0)] as f32),
        &round32(&dynamic(&CTRL.b)),
        f64::from(CTRL.c[(0, 0)] as f32),
        &round32(&dynamic(&CTRL.d)),
    );
    let delta_a = 1.0 + TS * f64::from(((CTRL.a[(0, 0)] - 1.0) / TS) as f32);
    let delta_b = round32(&(dynamic(&CTRL.b) / TS)) * TS;
    let delta = closed_loop_system(
        delta_a,
        &delta_b,
        f64::from(CTRL.c[(0, 0)] as f32),
        &round32(&dynamic(&CTRL.d)),
    );
    let (p_shift, p_delta) = (pole_shift(&shift, &exact), pole_shift(&delta, &exact));
    println!(
        "state feedback + integrator in f32: travel error shift {e_shift:.1e}, delta {e_delta:.1e}; \
         pole shift {p_shift:.1e}, delta {p_delta:.1e}"
    );
    // the integrator is 1 exactly and the gains lose 6e-8 relative: the
    // design survives f32 in either form
    assert!(
        e_shift <= 1e-3 && e_delta <= 1e-3,
        "{e_shift:e} {e_delta:e}"
    );
    assert!(
        p_shift <= 1e-5 && p_delta <= 1e-5,
        "{p_shift:e} {p_delta:e}"
    );
}

// An observer-based controller measuring the travel only: its own poles
// are the plant's at 2 kHz, within 0.03 of z = 1.
const K_OBS: SMatrix<f64, 1, 4> = dlqr(
    &FORCE.a,
    &FORCE.b,
    &output_weight(&FORCE.c, [1.0 / (TRAVEL_MAX * TRAVEL_MAX)]),
    &R,
);
const L_OBS: SMatrix<f64, 4, 1> = fixed::transpose(&dlqr(
    &fixed::transpose(&FORCE.a),
    &fixed::transpose(&FORCE.c),
    &fixed::identity(),
    &SMatrix::<f64, 1, 1>::new(1e-8),
));
const OBSERVER: FixedDiscrete<4, 1, 1> = observer_controller(&FORCE, &K_OBS, &L_OBS);

#[test]
fn f32_observer_controller_shift_against_delta() {
    let a = dynamic(&OBSERVER.a);
    let eye = DMatrix::<f64>::identity(4, 4);
    let poles = |m: &DMatrix<f64>| {
        let mut p: Vec<_> = m.complex_eigenvalues().iter().copied().collect();
        p.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        p
    };
    let exact = poles(&a);
    let shift = poles(&round32(&a));
    let delta = poles(&(&eye + round32(&((&a - &eye) / TS)) * TS));
    let dist = |p: &[lumped::nalgebra::Complex<f64>]| {
        p.iter()
            .zip(&exact)
            .fold(0.0f64, |m, (g, w)| m.max((g - w).norm()))
    };
    let nearest = exact
        .iter()
        .fold(f64::INFINITY, |m, p| m.min((p - 1.0).norm()));
    let (d_shift, d_delta) = (dist(&shift), dist(&delta));
    println!(
        "observer controller poles {exact:?}\nnearest to z = 1 at {nearest:.2e}; f32 pole error shift {d_shift:.1e}, delta {d_delta:.1e}"
    );
    // The shift form keeps the design: its poles move by 4e-8, 2e-6 of
    // their distance to z = 1; the delta form does no better here, the
    // large off-diagonal entries of A (the gains) dominate the rounding.
    assert!(
        d_shift <= 1e-7 && d_delta <= 2e-7,
        "{d_shift:e} {d_delta:e}"
    );
    assert!(nearest > 1e-2);
}

#[test]
fn delta_form_keeps_a_pole_within_1e_5_of_one_that_f32_shift_loses() {
    // a 2 kHz low-pass with its corner at 0.003 Hz: pole 1 - 1e-5
    let p = 1.0 - 1e-5;
    let a = SMatrix::<f64, 1, 1>::new(p);
    let b = SMatrix::<f64, 1, 1>::new(1.0 - p);
    let one = SMatrix::<f64, 1, 1>::new(1.0);
    let shift_pole = f64::from(p as f32);
    let delta_pole = 1.0 + TS * f64::from(((p - 1.0) / TS) as f32);
    let (e_shift, e_delta) = (
        (shift_pole - p).abs() / (1.0 - p),
        (delta_pole - p).abs() / (1.0 - p),
    );
    println!("pole 1 - 1e-5 in f32: (1 - p) off by {e_shift:.1e} (shift), {e_delta:.1e} (delta)");
    assert!(e_shift > 1e-3 && e_delta < 1e-6, "{e_shift:e} {e_delta:e}");
    // Either form's f32 *state* stalls where its increment falls below half
    // an ulp: after 2e6 samples (1000 s, 20 time constants) both settle at
    // 0.997, not 1; the delta form fixes the coefficients, not the state.
    let mut shift = Controller::<1, 1, 1, f32>::new(&a, &b, &one, &SMatrix::zeros());
    let mut delta = Controller::<1, 1, 1, f32>::new_delta(&a, &b, &one, &SMatrix::zeros(), TS);
    let (mut ys, mut yd) = (0.0f32, 0.0f32);
    for _ in 0..2_000_000 {
        ys = shift.step(&[1.0])[0];
        yd = delta.step(&[1.0])[0];
    }
    println!("after 1000 s: shift {ys}, delta {yd}");
    assert!(
        (0.99..0.999).contains(&ys) && (0.99..0.999).contains(&yd),
        "{ys} {yd}"
    );
}
