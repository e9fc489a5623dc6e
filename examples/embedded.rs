//! The paper's crew-seat controller designed at compile time and run by
//! the `no_std` controller, as firmware would: `cargo run --release
//! --example embedded` (see docs/fixed.md).
//!
//! The design (2 kHz, integral action on the travel, the Bryson weights
//! of examples/paper/seat.rs) is a chain of `const` items: the compiler
//! discretizes the generated model, augments it, solves the Riccati
//! equation and checks the closed loop. Only `Controller::step` runs.

use lumped::FixedStateSpace;
use lumped::fixed::Scalar;
use lumped::fixed::{
    self, Controller, FixedDiscrete, Form, augment_integral, closed_loop, dlqr,
    integral_state_feedback, is_stable_discrete, output_weight, select,
};
use lumped::models::CrewSeat;
use lumped::nalgebra::SMatrix;

/// Sampling time of the paper's controller (s).
const TS: f64 = 0.0005;
/// Largest acceptable travel (m), integral of travel (m s), force (N).
const TRAVEL_MAX: f64 = 2e-4;
const INTEGRAL_MAX: f64 = 1e-5;
const FORCE_MAX: f64 = 5_000.0;

const SEAT: FixedStateSpace<4, 2, 2> = match CrewSeat::DEFAULT.proper_state_space() {
    Some(sys) => sys,
    None => panic!("the seat's mass matrix is singular"),
};
/// The seat at 2 kHz, inputs `[w, u]`, outputs `[travel, occupant_acc]`.
const PLANT: FixedDiscrete<4, 2, 2> = SEAT.zoh(TS);
const TRAVEL: usize = fixed::index_of(&CrewSeat::PROPER_OUTPUTS, "travel");
const W: usize = fixed::index_of(&CrewSeat::DISPLACEMENT_INPUTS, "w");
const U: usize = CrewSeat::N_W + fixed::index_of(&CrewSeat::FORCE_INPUTS, "u");
/// From the actuator force to the travel, with the integral of the travel.
const AUG: FixedDiscrete<5, 1, 2> = augment_integral(&select(&PLANT, [U], [TRAVEL]), [0]);
const Q: SMatrix<f64, 5, 5> = output_weight(
    &AUG.c,
    [
        1.0 / (TRAVEL_MAX * TRAVEL_MAX),
        1.0 / (INTEGRAL_MAX * INTEGRAL_MAX),
    ],
);
const R: SMatrix<f64, 1, 1> = SMatrix::<f64, 1, 1>::new(1.0 / (FORCE_MAX * FORCE_MAX));
/// `u = -K [U1, U2, v1, v2, int(travel)]`.
const K: SMatrix<f64, 1, 5> = dlqr(&AUG.a, &AUG.b, &Q, &R);
// an unstable design is a compile error
const _: () = assert!(
    is_stable_discrete(&closed_loop(&AUG.a, &AUG.b, &K)),
    "the seat loop is not stable"
);
/// The controller: input the measured seat states, state the integrator.
const DESIGN: FixedDiscrete<1, 4, 1> = integral_state_feedback::<4, 1, 5, 1, 2>(&AUG, &K);
/// What the firmware holds: f32, saturated at the actuator's 5 kN.
const FIRMWARE: Controller<1, 4, 1, f32> =
    Controller::<1, 4, 1, f32>::from_design(&DESIGN, Form::Shift)
        .with_saturation([-5_000.0], [5_000.0])
        .with_integral_states([true]);

/// A 1 cm floor step: the travel and force at each sample.
fn floor_step<T: Scalar>(
    mut controller: Controller<1, 4, 1, T>,
    samples: usize,
) -> Vec<(f64, f64)> {
    let (a, b) = (PLANT.a, PLANT.b);
    let mut x = SMatrix::<f64, 4, 1>::zeros();
    let mut record = Vec::with_capacity(samples);
    for _ in 0..samples {
        let u = controller.step(&[0, 1, 2, 3].map(|i| T::from_f64(x[i])))[0].to_f64();
        record.push(((PLANT.c.row(TRAVEL) * x)[0], u));
        let mut input = SMatrix::<f64, 2, 1>::zeros();
        (input[W], input[U]) = (0.01, u);
        x = a * x + b * input;
    }
    record
}

fn main() {
    let gains: Vec<String> = K.iter().map(|k| format!("{k:.6e}")).collect();
    println!("seat at {} kHz: K = [{}]", 1e-3 / TS, gains.join(", "));
    println!(
        "integrator: x_i[k+1] = {} x_i + {:.1e} travel",
        DESIGN.a[(0, 0)],
        TS
    );
    let limited = |c: Controller<1, 4, 1, f32>| c.with_saturation([-5e3], [5e3]);
    let f64_run = floor_step(
        Controller::<1, 4, 1>::from_design(&DESIGN, Form::Shift)
            .with_saturation([-5e3], [5e3])
            .with_integral_states([true]),
        4000, // 2 s
    );
    let f32_run = floor_step(FIRMWARE, 4000);
    let delta = Controller::<1, 4, 1, f32>::from_design(&DESIGN, Form::Delta);
    let delta_run = floor_step(limited(delta).with_integral_states([true]), 4000);
    let peak = |i: usize| {
        f64_run
            .iter()
            .fold(0.0f64, |m, r| m.max([r.0, r.1][i].abs()))
    };
    let diff = |run: &[(f64, f64)]| {
        let worst = run.iter().zip(&f64_run).map(|(a, b)| (a.0 - b.0).abs());
        worst.fold(0.0f64, f64::max) / peak(0)
    };
    println!(
        "1 cm floor step: peak travel {:.3} mm, peak force {:.0} N",
        peak(0) * 1e3,
        peak(1)
    );
    for k in [0, 20, 200, 1000, 3999] {
        let ((t, u), t32) = (f64_run[k], f32_run[k].0);
        println!(
            "  t = {:.4} s  travel {t:+.4e} m (f32 {t32:+.4e})  force {u:+7.1} N",
            k as f64 * TS
        );
    }
    println!(
        "f32 vs f64, largest travel difference / peak: shift form {:.1e}, delta form {:.1e}",
        diff(&f32_run),
        diff(&delta_run)
    );
    println!(
        "controller: {} bytes in f32",
        size_of::<Controller<1, 4, 1, f32>>()
    );
}
