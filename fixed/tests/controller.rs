//! The `no_std` controller: a run-time controller converted and stepped
//! against `lumped_model::simulate::lsim`, the typed conversion errors,
//! and the saturation and anti-windup rule.

// a clamped command equals its limit and a held state its old value
// exactly, by construction: the tests compare them exactly
#![allow(clippy::float_cmp)]

use lumped_fixed::{Controller, Form};
use lumped_model::{Error, StateSpace, simulate};
use nalgebra::{DMatrix, SMatrix};

/// A discrete 3-state, 2-input, 2-output controller with poles inside the
/// circle, deterministic pseudo-random entries.
fn runtime_controller() -> StateSpace {
    let mut seed: u64 = 7;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    };
    let a = DMatrix::from_fn(3, 3, |_, _| next()) * 0.6;
    let b = DMatrix::from_fn(3, 2, |_, _| next());
    let c = DMatrix::from_fn(2, 3, |_, _| next());
    let d = DMatrix::from_fn(2, 2, |_, _| next());
    StateSpace::new_discrete(a, b, c, d, 0.001).expect("controller")
}

#[test]
fn converted_controller_reproduces_lsim_sample_by_sample() {
    let sys = runtime_controller();
    let steps = 500;
    let y = DMatrix::from_fn(2, steps, |i, k| ((k as f64) * 0.05 + i as f64).sin());
    let reference = simulate::lsim(&sys, &y, None).expect("lsim");
    let mut ctrl = sys.to_controller::<3, 2, 2, f64>().expect("sizes");
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for k in 0..steps {
        let u = ctrl.step(&[y[(0, k)], y[(1, k)]]);
        for (j, uj) in u.iter().enumerate() {
            let want = reference.output_at(j).expect("output")[k];
            worst = worst.max((uj - want).abs());
            scale = scale.max(want.abs());
        }
    }
    println!(
        "converted f64 controller vs lsim: {:.1e} relative",
        worst / scale
    );
    assert!(worst <= 1e-12 * scale, "{worst:e} {scale:e}");
    // f32: the same to f32 rounding
    let mut ctrl32 = sys.to_controller::<3, 2, 2, f32>().expect("sizes");
    let mut worst32 = 0.0f64;
    for k in 0..steps {
        let u = ctrl32.step(&[y[(0, k)] as f32, y[(1, k)] as f32]);
        let want = reference.output_at(0).expect("output")[k];
        worst32 = worst32.max((f64::from(u[0]) - want).abs());
    }
    println!(
        "converted f32 controller vs lsim: {:.1e} relative",
        worst32 / scale
    );
    assert!(worst32 <= 1e-5 * scale && worst32 > 1e-12 * scale);
}

#[test]
fn conversion_checks_sizes_and_time_domain() {
    let sys = runtime_controller();
    match sys.to_controller::<4, 2, 2, f64>() {
        Err(Error::Shape {
            what, rows, cols, ..
        }) => assert_eq!((what, rows, cols), ("A", 3, 3)),
        other => panic!("{other:?}"),
    }
    match sys.to_controller::<3, 1, 2, f32>() {
        Err(Error::Shape {
            what, rows, cols, ..
        }) => assert_eq!((what, rows, cols), ("B", 3, 2)),
        other => panic!("{other:?}"),
    }
    let continuous = StateSpace::new(sys.a.clone(), sys.b.clone(), sys.c.clone(), sys.d.clone())
        .expect("continuous");
    assert!(matches!(
        continuous.to_controller::<3, 2, 2, f64>(),
        Err(Error::InvalidArgument { name: "self", .. })
    ));
}

/// A PI controller `u = kp e + x`, `x[k+1] = x + ki e`.
fn pi(kp: f64, ki: f64) -> Controller<1, 1, 1> {
    Controller::<1, 1, 1>::new(
        &SMatrix::<f64, 1, 1>::new(1.0),
        &SMatrix::<f64, 1, 1>::new(ki),
        &SMatrix::<f64, 1, 1>::new(1.0),
        &SMatrix::<f64, 1, 1>::new(kp),
    )
}

#[test]
fn conditional_integration_holds_the_integrator_while_it_would_wind_up() {
    let mut c = pi(1.0, 0.1)
        .with_saturation([-1.5], [1.5])
        .with_integral_states([true]);
    let mut free = pi(1.0, 0.1);
    // a large error: the command saturates at once, the integrator holds
    let mut commands = Vec::new();
    for _ in 0..20 {
        commands.push(c.step(&[2.0])[0]);
        free.step(&[2.0]);
    }
    assert!(commands.iter().all(|&u| u == 1.5), "{commands:?}");
    assert_eq!(c.state(), &[0.0]);
    assert!((free.state()[0] - 4.0).abs() < 1e-12); // 20 x 0.1 x 2
    // the error reverses: the held controller answers at once, the wound-up one saturates
    let (u_held, u_wound) = (c.step(&[-0.2])[0], free.step(&[-0.2])[0]);
    assert!((u_held - -0.2).abs() < 1e-15, "{u_held}");
    assert!((u_wound - 3.8).abs() < 1e-12, "{u_wound}");
    // an update that unwinds is applied even while saturated: x = 1.4 at
    // the upper limit, an error of -0.1 gives 1.3 (not clamped) and x falls
    let mut c = pi(1.0, 0.1)
        .with_saturation([-1.0], [1.0])
        .with_integral_states([true]);
    c.set_state([1.4]);
    assert_eq!(c.step(&[-0.3])[0], 1.0); // 1.1 clamped, x moves down
    assert!((c.state()[0] - 1.37).abs() < 1e-15);
    // without the integral mark the state integrates through the limit
    let mut c = pi(1.0, 0.1).with_saturation([-1.0], [1.0]);
    c.step(&[2.0]);
    assert!((c.state()[0] - 0.2).abs() < 1e-15);
    // the lower limit, the same rule
    let mut c = pi(1.0, 0.1)
        .with_saturation([-1.0], [1.0])
        .with_integral_states([true]);
    assert_eq!(c.step(&[-3.0])[0], -1.0);
    assert_eq!(c.state(), &[0.0]);
}

#[test]
fn non_finite_input_does_not_panic() {
    let mut c = pi(1.0, 0.1)
        .with_saturation([-1.0], [1.0])
        .with_integral_states([true]);
    let u = c.step(&[f64::NAN]);
    assert!(u[0].is_nan());
    c.reset();
    assert_eq!(c.step(&[f64::INFINITY])[0], 1.0);
    let mut d = Controller::<1, 1, 1, f32>::from_columns(&[[1.0]], &[[0.5]], &[[1.0]], &[[2.0]]);
    assert_eq!(d.form(), Form::Shift);
    assert_eq!(d.step(&[f32::NEG_INFINITY])[0], f32::NEG_INFINITY);
}

#[test]
fn the_library_is_no_std_without_alloc() {
    // the crate root declares no_std and nothing brings std or alloc back
    let root = include_str!("../src/lib.rs");
    assert!(root.contains("#![no_std]"));
    for file in [
        root,
        include_str!("../src/controller.rs"),
        include_str!("../src/dare.rs"),
        include_str!("../src/design.rs"),
        include_str!("../src/mat.rs"),
        include_str!("../src/stable.rs"),
        include_str!("../src/zoh.rs"),
    ] {
        assert!(!file.contains("extern crate std") && !file.contains("extern crate alloc"));
    }
    // nalgebra without its std feature (fixed/Cargo.toml)
    let manifest = include_str!("../Cargo.toml");
    assert!(manifest.contains("nalgebra = { version = \"0.35\", default-features = false }"));
}
