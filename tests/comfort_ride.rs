//! Ride r.m.s. of the seed paper's nine-DoF crew model under ISO 8608 roads:
//! the spectral integral against the Lyapunov equation of model × shaping
//! filter × weighting (one wheel), against a dense independent quadrature
//! (two delayed wheels), and against a 600 s simulated record through the
//! sampled weighting and `Exposure` (two delayed wheels).

use lumped::comfort::{Exposure, Weighting, ride_psd, ride_rms};
use lumped::control::lyap;
use lumped::models::VehicleCrew;
use lumped::nalgebra::{DMatrix, DVector};
use lumped::road::{Iso8608, Profile, RoadInput};
use lumped::simulate::{InputHold, lsim_continuous};
use lumped::{Error, SecondOrderModel, StateSpace};

/// Series connection `second(first(u))` of two single-input single-output systems.
fn series(first: &StateSpace, second: &StateSpace) -> StateSpace {
    let (n1, n2) = (first.n_states(), second.n_states());
    let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
    a.view_mut((0, 0), (n1, n1)).copy_from(&first.a);
    a.view_mut((n1, n1), (n2, n2)).copy_from(&second.a);
    a.view_mut((n1, 0), (n2, n1))
        .copy_from(&(&second.b * &first.c));
    let mut b = DMatrix::zeros(n1 + n2, 1);
    b.view_mut((0, 0), (n1, 1)).copy_from(&first.b);
    b.view_mut((n1, 0), (n2, 1))
        .copy_from(&(&second.b * &first.d));
    let mut c = DMatrix::zeros(1, n1 + n2);
    c.view_mut((0, 0), (1, n1))
        .copy_from(&(&second.d * &first.c));
    c.view_mut((0, n1), (1, n2)).copy_from(&second.c);
    StateSpace::new(a, b, c, &second.d * &first.d).expect("valid")
}

/// The model's proper realization restricted to one input and one output.
fn channel(model: &VehicleCrew, input: &str, output: &str) -> StateSpace {
    let ss = model.proper().expect("every declared output is proper");
    let i = model
        .displacement_input_names()
        .iter()
        .position(|n| *n == input)
        .expect("input");
    let o = model
        .output_names()
        .iter()
        .position(|n| *n == output)
        .expect("output");
    StateSpace::new(
        ss.a.clone(),
        ss.b.columns(i, 1).into_owned(),
        ss.c.rows(o, 1).into_owned(),
        ss.d.view((o, i), (1, 1)).into_owned(),
    )
    .expect("valid")
}

#[test]
fn spectral_and_lyapunov_agree_for_one_wheel() {
    let model = VehicleCrew::DEFAULT;
    let (speed, cutoff) = (10.0, 0.01);
    for (output, weighting) in [
        ("head_acc", Some(Weighting::Wk)),
        ("seat_acc", Some(Weighting::Wk)),
        ("chassis_acc", None),
        ("seat_travel", None),
    ] {
        let road = RoadInput::iso8608(Iso8608::C, speed)
            .with_cutoff(cutoff)
            .wheel_at("a1", 0.0);
        let spectral =
            ride_rms(&model, &road, output, weighting).unwrap_or_else(|e| panic!("{output}: {e}"));
        let shaping = Iso8608::C.shaping_filter(speed, cutoff).expect("valid");
        let mut chain = series(&shaping, &channel(&model, "a1", output));
        if let Some(w) = weighting {
            chain = series(&chain, &w.state_space());
        }
        let p = lyap(&chain.a, &(&chain.b * chain.b.transpose())).expect("stable");
        let lyapunov = (&chain.c * p * chain.c.transpose())[(0, 0)].sqrt();
        eprintln!("{output} {weighting:?}: spectral {spectral:.12e}, Lyapunov {lyapunov:.12e}");
        assert!(
            (spectral / lyapunov - 1.0).abs() < 1e-6,
            "{output}: {spectral} vs {lyapunov}"
        );
    }
}

#[test]
fn delayed_wheels_agree_with_a_dense_quadrature() {
    let model = VehicleCrew::DEFAULT;
    let speed = 10.0;
    let delay = (model.l1 + model.l2) / speed;
    let road = RoadInput::iso8608(Iso8608::D, speed)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", delay * speed);
    let ours = ride_rms(&model, &road, "head_acc", Some(Weighting::Wk)).expect("integrable");
    // composite Simpson on a uniform grid in f over 2 mHz - 50 Hz, fine
    // enough for the delay's 1/τ = 2 Hz ripple (h = 2 mHz)
    let h = 2e-3;
    let f: Vec<f64> = (1..=25_000).map(|k| k as f64 * h).collect();
    let g = ride_psd(&model, &road, "head_acc", Some(Weighting::Wk), &f).expect("valid");
    let mut simpson = g[0] * h / 2.0; // (0, h]: the integrand vanishes at 0
    for k in (0..g.len() - 2).step_by(2) {
        simpson += h / 3.0 * (g[k] + 4.0 * g[k + 1] + g[k + 2]);
    }
    let dense = simpson.sqrt();
    eprintln!("two wheels: adaptive {ours:.10e}, dense Simpson {dense:.10e}");
    assert!((ours / dense - 1.0).abs() < 1e-6);
    // the delay matters: without it the answer differs
    let together = RoadInput::iso8608(Iso8608::D, speed)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", 0.0);
    let same = ride_rms(&model, &together, "head_acc", Some(Weighting::Wk)).expect("valid");
    assert!((same / ours - 1.0).abs() > 0.05);
}

#[test]
fn a_simulated_record_agrees_with_the_spectral_value() {
    let model = VehicleCrew::DEFAULT;
    let (speed, cutoff, fs, seconds) = (10.0, 0.01, 500.0, 600.0);
    let delay_samples = ((model.l1 + model.l2) / speed * fs).round() as usize;
    let delay = delay_samples as f64 / fs;
    let n = (seconds * fs) as usize;
    // one profile in space, sampled at the distance travelled per sample
    let z = Profile::shaped_samples(Iso8608::D, cutoff, speed / fs, n + delay_samples, 11)
        .expect("valid");
    let mut u = DMatrix::zeros(2, n);
    for k in 0..n {
        u[(0, k)] = z[k + delay_samples]; // a1, the front wheel, meets it first
        u[(1, k)] = z[k];
    }
    let ss = model.proper().expect("proper");
    let out = model
        .output_names()
        .iter()
        .position(|o| *o == "head_acc")
        .expect("output");
    let sys = StateSpace::new(
        ss.a.clone(),
        ss.b.clone(),
        ss.c.rows(out, 1).into_owned(),
        ss.d.rows(out, 1).into_owned(),
    )
    .expect("valid");
    // the simulation starts at rest, not in the stationary state: discard
    // the first 20 s (the slowest mode has decayed long before)
    let response = lsim_continuous(&sys, &u, 1.0 / fs, None::<&DVector<f64>>, InputHold::Linear)
        .expect("valid");
    let acc: Vec<f64> = response.outputs().row(0).iter().copied().collect();
    let weighted = Weighting::Wk.filter(&acc, fs).expect("valid");
    let skip = (20.0 * fs) as usize;
    let e = Exposure::new(&weighted[skip..], fs).expect("valid");
    let road = RoadInput::iso8608(Iso8608::D, speed)
        .with_cutoff(cutoff)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", delay * speed);
    let exact = ride_rms(&model, &road, "head_acc", Some(Weighting::Wk)).expect("valid");
    // standard error of an r.m.s. from a record of length T of a Gaussian
    // process: var(σ̂²) ≈ (1/T) ∫ G(f)² df, so std(σ̂)/σ ≈ (∫G² df / T)^½ / (2σ²)
    let f: Vec<f64> = (1..=20_000).map(|k| k as f64 * 5e-3).collect();
    let g = ride_psd(&model, &road, "head_acc", Some(Weighting::Wk), &f).expect("valid");
    let g2: f64 = g.iter().map(|v| v * v * 5e-3).sum();
    let record = e.duration();
    let standard_error = (g2 / record).sqrt() / (2.0 * exact * exact);
    let ratio = e.rms() / exact;
    eprintln!(
        "600 s record: {:.5} m/s², spectral {exact:.5} m/s², ratio {ratio:.4}, standard error {standard_error:.4}",
        e.rms()
    );
    assert!((ratio - 1.0).abs() < 3.0 * standard_error + 0.01);
}

#[test]
fn bad_roads_and_names_are_typed_errors() {
    let model = VehicleCrew::DEFAULT;
    let ok = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("a1", 0.0);
    assert!(matches!(
        ride_rms(&model, &ok, "nose_acc", None),
        Err(Error::UnknownName { kind: "output", .. })
    ));
    let unknown = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("a9", 0.0);
    assert!(matches!(
        ride_rms(&model, &unknown, "head_acc", None),
        Err(Error::UnknownName { kind: "input", .. })
    ));
    for road in [
        RoadInput::iso8608(Iso8608::C, 0.0).wheel_at("a1", 0.0),
        RoadInput::iso8608(Iso8608::C, -3.0).wheel_at("a1", 0.0),
        RoadInput::iso8608(Iso8608::C, f64::NAN).wheel_at("a1", 0.0),
        RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("a1", -0.1),
        RoadInput::iso8608(Iso8608::C, 10.0)
            .wheel_at("a1", 0.0)
            .wheel_at("a1", 2.0),
        RoadInput::iso8608(Iso8608::C, 10.0),
    ] {
        assert!(
            matches!(
                ride_rms(&model, &road, "head_acc", Some(Weighting::Wk)),
                Err(Error::InvalidArgument { .. })
            ),
            "{road:?}"
        );
    }
    // a wheel on a force input
    let seat = lumped::models::CrewSeat::DEFAULT;
    let on_force = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("u", 0.0);
    assert!(matches!(
        ride_rms(&seat, &on_force, "occupant_acc", None),
        Err(Error::WrongInputKind { .. })
    ));
    let on_floor = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("w", 0.0);
    assert!(ride_rms(&seat, &on_floor, "occupant_acc", Some(Weighting::Wk)).is_ok());
    // a displacement under a 1/n² road without cut-off has no finite variance
    assert!(matches!(
        ride_rms(&model, &ok, "head", None),
        Err(Error::Unsupported { .. })
    ));
}

#[test]
fn the_state_space_path_equals_the_model_path() {
    // the generated model, its proper and its physical realization (inputs
    // a1, a2 and a1', a2') as plain state spaces: the same integrand
    let model = VehicleCrew::DEFAULT;
    let road = RoadInput::iso8608(Iso8608::C, 11.11)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", model.l1 + model.l2);
    let proper = model.proper().expect("the crew outputs are proper");
    let physical = model.physical().expect("valid");
    for (output, w) in [
        ("head_acc", Some(Weighting::Wk)),
        ("chassis_acc", Some(Weighting::Wd)),
        ("head_acc", None),
    ] {
        let ours = ride_rms(&model, &road, output, w).expect("integrable");
        for system in [&proper, &physical] {
            let other = ride_rms(system, &road, output, w).expect("integrable");
            assert!(
                (other / ours - 1.0).abs() < 1e-10,
                "{output}: {other} vs {ours}"
            );
        }
    }
}
