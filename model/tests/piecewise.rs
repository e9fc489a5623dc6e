//! Exact simulation of models with end-stops: against SciPy's `solve_ivp`
//! with event location, against `lsim_continuous` when no stop is reached,
//! closed forms, and the errors.

use lumped_model::simulate::{self, ContactKind, InputHold, StopSide};
use lumped_model::{EndStop, Error, OutputMap, SecondOrderModel, SecondOrderSystem};
use nalgebra::DMatrix;

mod common;
use common::{fixture, matrix};

/// The 3-DoF seat of `make_endstop_fixtures.py` with its stops.
fn fixture_seat(fx: &serde_json::Value) -> SecondOrderSystem {
    let mut out = OutputMap::zeros(3, 3, 1, 1);
    out.q[(0, 1)] = 1.0; // travel z2 - z3
    out.q[(0, 2)] = -1.0;
    out.q[(1, 0)] = 1.0; // z1
    out.a[(2, 0)] = 1.0; // z1''
    let stops = fx["stops"].as_array().unwrap().iter().map(|s| {
        let list = |v: &serde_json::Value| -> Vec<f64> {
            v.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        };
        let side = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::INFINITY);
        EndStop {
            name: s["name"].as_str().unwrap().to_owned(),
            q: list(&s["q"]),
            w: list(&s["w"]),
            k: s["k"].as_f64().unwrap(),
            c: s["c"].as_f64().unwrap(),
            lower: side(&s["lower"]),
            upper: side(&s["upper"]),
        }
    });
    SecondOrderSystem::new(matrix(&fx["m"]), matrix(&fx["c"]), matrix(&fx["k"]))
        .unwrap()
        .with_coordinate_names(["z1", "z2", "z3"])
        .unwrap()
        .with_displacement_inputs(["w"], matrix(&fx["kw"]), matrix(&fx["cw"]))
        .unwrap()
        .with_force_inputs(["u"], matrix(&fx["fu"]))
        .unwrap()
        .with_outputs(["travel", "z1", "z1_acc"], out)
        .unwrap()
        .with_end_stops(stops.collect::<Vec<_>>())
        .unwrap()
}

#[test]
fn seat_with_stops_matches_solve_ivp_records_and_event_times() {
    let fx = fixture("endstop.json");
    let sys = fixture_seat(&fx);
    let inputs = matrix(&fx["inputs"]);
    let ts = fx["ts"].as_f64().unwrap();
    let r = simulate::piecewise(&sys, ts, &inputs).unwrap();

    let want_events = fx["events"].as_array().unwrap();
    assert_eq!(r.events().len(), want_events.len(), "{:#?}", r.events());
    assert_eq!(want_events.len(), 16);
    let mut worst_time = 0.0_f64;
    for (got, want) in r.events().iter().zip(want_events) {
        assert_eq!(got.element, want["element"].as_str().unwrap());
        let kind = if want["kind"] == "contact" {
            ContactKind::Contact
        } else {
            ContactKind::Release
        };
        assert_eq!(got.kind, kind);
        let side = if want["side"].as_f64().unwrap() > 0.0 {
            StopSide::Upper
        } else {
            StopSide::Lower
        };
        assert_eq!(got.side, side);
        worst_time = worst_time.max((got.time - want["time"].as_f64().unwrap()).abs());
    }
    assert!(worst_time < 1e-9, "event times differ by {worst_time:e} s");

    let states = matrix(&fx["states"]);
    let n = states.nrows() / 2;
    let worst_q = (r.states().rows(0, n) - states.rows(0, n)).amax();
    assert!(worst_q < 1e-8, "displacements differ by {worst_q:e} m");
    let travel: Vec<f64> = fx["travel"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let worst_travel = r
        .output("travel")
        .unwrap()
        .iter()
        .zip(&travel)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst_travel < 1e-8, "travel differs by {worst_travel:e} m");
    // the stop held the travel near its clearance: 30 mm plus 9.7 mm of rubber
    let peak = travel.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    assert!((peak - 0.0397).abs() < 5e-5, "{peak}");
    let summary = &r.stops()[0];
    assert_eq!(summary.name, "travel_stop");
    assert_eq!(
        summary.contacts,
        r.events()
            .iter()
            .filter(|e| e.element == "travel_stop" && e.kind == ContactKind::Contact)
            .count()
    );
    assert!((summary.peak_penetration - (peak - 0.03)).abs() < 1e-4);
    println!(
        "events {} worst time {worst_time:e} s, worst q {worst_q:e} m, travel {worst_travel:e} m",
        r.events().len()
    );
}

#[test]
fn without_contact_it_is_lsim_continuous_with_linear_hold() {
    let fx = fixture("endstop.json");
    // the fixture's bump at a tenth of its height reaches no stop
    let sys = fixture_seat(&fx);
    let inputs = matrix(&fx["inputs"]) * 0.1;
    let ts = fx["ts"].as_f64().unwrap();
    let r = simulate::piecewise(&sys, ts, &inputs).unwrap();
    assert!(r.events().is_empty());
    // compare the proper outputs (travel, z1) with the proper realization
    let mut out = OutputMap::zeros(2, 3, 1, 1);
    out.q[(0, 1)] = 1.0;
    out.q[(0, 2)] = -1.0;
    out.q[(1, 0)] = 1.0;
    let linear = SecondOrderSystem::new(matrix(&fx["m"]), matrix(&fx["c"]), matrix(&fx["k"]))
        .unwrap()
        .with_displacement_inputs(["w"], matrix(&fx["kw"]), matrix(&fx["cw"]))
        .unwrap()
        .with_force_inputs(["u"], matrix(&fx["fu"]))
        .unwrap()
        .with_outputs(["travel", "z1"], out)
        .unwrap();
    let reference = simulate::lsim_continuous(
        &linear.proper().unwrap(),
        &inputs,
        ts,
        None,
        InputHold::Linear,
    )
    .unwrap();
    let mut worst = 0.0_f64;
    let mut scale = 0.0_f64;
    for (row, name) in ["travel", "z1"].iter().enumerate() {
        for (a, b) in r
            .output(name)
            .unwrap()
            .iter()
            .zip(reference.outputs().row(row).iter())
        {
            worst = worst.max((a - b).abs());
            scale = scale.max(b.abs());
        }
    }
    assert!(worst <= 1e-13 * scale, "{worst:e} of {scale:e}");
    println!("against lsim_continuous: {worst:e} m of {scale:e} m");
    // and the same physical-realization input matrix for the free model: the states agree
    assert!(
        r.stops()
            .iter()
            .all(|s| s.contacts == 0 && s.peak_force == 0.0)
    );
}

/// A unit mass on a unit spring, pushed by a constant force, with a stop.
fn oscillator(k_stop: f64, c_stop: f64, gap: f64) -> SecondOrderSystem {
    SecondOrderSystem::new(
        DMatrix::identity(1, 1),
        DMatrix::zeros(1, 1),
        DMatrix::identity(1, 1),
    )
    .unwrap()
    .with_force_inputs(["f"], DMatrix::identity(1, 1))
    .unwrap()
    .with_end_stops([EndStop::symmetric(
        "stop",
        vec![1.0],
        vec![],
        k_stop,
        c_stop,
        gap,
    )])
    .unwrap()
}

#[test]
fn an_undamped_stop_bounces_as_the_closed_form_says() {
    // x'' + x = 1 from rest: x = 1 - cos t reaches the clearance 0.5 at pi/3 with
    // speed v = sin(pi/3). In contact x'' + (1 + k) x = 1 + k gap: about the
    // equilibrium x* = (1 + k gap)/(1 + k), x - x* = a cos(w s) + (v/w) sin(w s)
    // with a = gap - x*, w = sqrt(1 + k): back at the clearance after
    // s = 2 atan2(v/w, a)/w, with the speed reversed; then free, it returns to
    // the clearance after 2 pi/3 (the free orbit 1 - cos passes 0.5 at 5 pi/3
    // going down and at 7 pi/3 going up).
    let (k, gap) = (99.0, 0.5);
    let sys = oscillator(k, 0.0, gap);
    let r = simulate::piecewise(&sys, 0.01, &DMatrix::from_element(1, 2000, 1.0)).unwrap();
    let e = r.events();
    let t1 = std::f64::consts::FRAC_PI_3;
    let w = (1.0 + k).sqrt();
    let xs = (1.0 + k * gap) / (1.0 + k);
    let (a, v) = (gap - xs, t1.sin());
    let contact = 2.0 * (v / w).atan2(a) / w;
    assert_eq!(e[0].kind, ContactKind::Contact);
    assert!((e[0].time - t1).abs() < 1e-13, "{:e}", e[0].time - t1);
    assert_eq!(e[1].kind, ContactKind::Release);
    assert!(
        (e[1].time - (t1 + contact)).abs() < 1e-12,
        "{:e}",
        e[1].time - t1 - contact
    );
    let flight = 2.0 * std::f64::consts::FRAC_PI_3;
    assert!(
        (e[2].time - (e[1].time + flight)).abs() < 1e-12,
        "{:e}",
        e[2].time - e[1].time - flight
    );
    // a periodic bounce: every contact lasts as long, every flight too
    for pair in e.windows(3).step_by(2) {
        assert!((pair[1].time - pair[0].time - contact).abs() < 1e-11);
        assert!((pair[2].time - pair[1].time - flight).abs() < 1e-11);
    }
    assert!(e.len() >= 10);
    // the peak penetration x* - gap + sqrt(a^2 + (v/w)^2), sampled: within a sample's motion
    let peak = xs - gap + (a * a + (v / w).powi(2)).sqrt();
    let got = r.stops()[0].peak_penetration;
    assert!(got <= peak + 1e-12 && got > peak - 1e-3, "{got} vs {peak}");
    // and the force at the samples is k p: at most k times the peak
    assert!(
        r.stops()[0].peak_force <= k * peak + 1e-9,
        "{} {}",
        r.stops()[0].peak_force,
        k * peak
    );
}

#[test]
fn a_damped_release_comes_before_the_clearance() {
    // with damping the force k p + c p' reaches zero while p > 0: the release is
    // at a positive penetration, and the stop is out of contact ever after
    let sys = oscillator(400.0, 8.0, 0.5);
    let r = simulate::piecewise(&sys, 0.005, &DMatrix::from_element(1, 600, 1.0)).unwrap();
    let release = r
        .events()
        .iter()
        .find(|e| e.kind == ContactKind::Release)
        .unwrap();
    let k = (release.time / 0.005) as usize;
    assert!(r.states()[(0, k)] > 0.5 || r.states()[(0, k + 1)] > 0.5);
    let force = r.contact_force("stop").unwrap();
    assert!(force.iter().all(|f| *f >= 0.0));
    assert!(r.stops()[0].peak_force > 10.0);
}

#[test]
fn errors_are_typed() {
    let sys = oscillator(100.0, 0.0, 0.5);
    let u = DMatrix::from_element(1, 10, 1.0);
    assert!(matches!(
        simulate::piecewise(&sys, 0.0, &u),
        Err(Error::InvalidArgument { name: "ts", .. })
    ));
    assert!(matches!(
        simulate::piecewise(&sys, f64::NAN, &u),
        Err(Error::InvalidArgument { name: "ts", .. })
    ));
    assert!(matches!(
        simulate::piecewise(&sys, 0.1, &DMatrix::zeros(2, 10)),
        Err(Error::Shape {
            what: "inputs",
            rows: 2,
            cols: 10,
            ..
        })
    ));
    assert!(matches!(
        simulate::piecewise(&sys, 0.1, &DMatrix::zeros(1, 0)),
        Err(Error::Shape { what: "inputs", .. })
    ));
    let mut bad = u.clone();
    bad[(0, 3)] = f64::NAN;
    assert_eq!(
        simulate::piecewise(&sys, 0.1, &bad).unwrap_err(),
        Error::NonFinite {
            what: "inputs",
            row: 0,
            col: 3
        }
    );
    // a record beyond the budget is refused before anything is allocated
    struct Huge(SecondOrderSystem);
    impl SecondOrderModel for Huge {
        fn m(&self) -> DMatrix<f64> {
            self.0.m()
        }
        fn c(&self) -> DMatrix<f64> {
            self.0.c()
        }
        fn k(&self) -> DMatrix<f64> {
            self.0.k()
        }
        fn kw(&self) -> DMatrix<f64> {
            self.0.kw()
        }
        fn cw(&self) -> DMatrix<f64> {
            self.0.cw()
        }
        fn fu(&self) -> DMatrix<f64> {
            self.0.fu()
        }
        fn coordinate_names(&self) -> Vec<&str> {
            self.0.coordinate_names()
        }
        fn displacement_input_names(&self) -> Vec<&str> {
            self.0.displacement_input_names()
        }
        fn force_input_names(&self) -> Vec<&str> {
            self.0.force_input_names()
        }
        fn output_names(&self) -> Vec<&str> {
            self.0.output_names()
        }
        fn outputs(&self) -> OutputMap {
            self.0.outputs()
        }
        fn end_stops(&self) -> Vec<EndStop> {
            vec![EndStop::symmetric(
                "stop",
                vec![1.0],
                vec![],
                f64::INFINITY,
                0.0,
                0.1,
            )]
        }
    }
    assert!(matches!(
        simulate::piecewise(&Huge(sys.clone()), 0.1, &u),
        Err(Error::InvalidArgument {
            name: "end_stops",
            ..
        })
    ));
    // 2000 outputs of 300 000 samples: 4.8 GB of record, refused before any is allocated
    let mut many = OutputMap::zeros(2000, 1, 0, 1);
    many.q.fill(1.0);
    let wide = sys
        .clone()
        .with_outputs((0..2000).map(|i| format!("y{i}")), many)
        .unwrap();
    match simulate::piecewise(&wide, 0.1, &DMatrix::zeros(1, 300_000)) {
        Err(Error::TooLarge { bytes, limit, .. }) => {
            assert_eq!(bytes, 300_000 * (2 + 1 + 2000 + 1 + 1) * 8);
            assert_eq!(limit, 1 << 32);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_step_that_does_not_resolve_a_contact_regime_is_refused() {
    // a 1e8 N/m stop on a unit mass rings at 1e4 rad/s: a 1 s step would step over
    // whole contacts, so the regime is refused rather than simulated wrongly
    let sys = oscillator(1.0e8, 0.0, 0.0);
    let u = DMatrix::from_fn(1, 20, |_, k| if k % 2 == 0 { 0.0 } else { 1.0 });
    match simulate::piecewise(&sys, 1.0, &u) {
        Err(Error::InvalidArgument { name: "ts", reason }) => {
            assert!(reason.contains("rad/s"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

/// The controller of `make_endstop_loop_fixtures.py`: `z+ = y`,
/// `u = KP y + KD (y - z) / ts`, input `travel`, output `u`.
fn travel_controller(fx: &serde_json::Value) -> lumped_model::StateSpace {
    let (kp, kd, ts) = (
        fx["kp"].as_f64().unwrap(),
        fx["kd"].as_f64().unwrap(),
        fx["ts"].as_f64().unwrap(),
    );
    lumped_model::StateSpace::new_discrete(
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(1, 1, -kd / ts),
        DMatrix::from_element(1, 1, kp + kd / ts),
        ts,
    )
    .unwrap()
    .with_input_names(["travel"])
    .unwrap()
    .with_output_names(["u"])
    .unwrap()
}

#[test]
fn a_sampled_loop_with_stops_matches_solve_ivp_updated_at_the_samples() {
    let fx = fixture("endstop_loop.json");
    let sys = fixture_seat(&fx);
    let ts = fx["ts"].as_f64().unwrap();
    let k = travel_controller(&fx);
    let r = simulate::piecewise_loop(&sys, ts, &matrix(&fx["inputs"]), &k, &["travel"], &["u"])
        .unwrap();
    let want_events = fx["events"].as_array().unwrap();
    assert_eq!(want_events.len(), 20);
    assert_eq!(r.events().len(), want_events.len(), "{:#?}", r.events());
    let mut worst_time = 0.0_f64;
    for (got, want) in r.events().iter().zip(want_events) {
        assert_eq!(got.element, want["element"].as_str().unwrap());
        assert_eq!(
            got.kind == ContactKind::Contact,
            want["kind"] == "contact",
            "{got:?}"
        );
        assert_eq!(
            got.side == StopSide::Upper,
            want["side"].as_f64().unwrap() > 0.0
        );
        worst_time = worst_time.max((got.time - want["time"].as_f64().unwrap()).abs());
    }
    assert!(worst_time < 1e-9, "event times differ by {worst_time:e} s");
    let states = matrix(&fx["states"]);
    let n = states.nrows() / 2;
    let worst_q = (r.states().rows(0, n) - states.rows(0, n)).amax();
    assert!(worst_q < 1e-8, "displacements differ by {worst_q:e} m");
    let u_want: Vec<f64> = fx["u"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let u = r.input("u").unwrap();
    let worst_u = u
        .iter()
        .zip(&u_want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // 1e-8 m of travel through the 3e5 N/m derivative gain
    assert!(worst_u < 1e-2, "forces differ by {worst_u:e} N");
    let peak_u = u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!((peak_u - 732.3).abs() < 0.1, "{peak_u}");
    let peak = r
        .output("travel")
        .unwrap()
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!((peak - 0.0454).abs() < 5e-5, "{peak}");
    println!(
        "loop: events {} worst time {worst_time:e} s, worst q {worst_q:e} m, u {worst_u:e} N",
        r.events().len()
    );
}

#[test]
fn a_sampled_loop_without_contact_is_the_zoh_closed_loop() {
    // the loop seat with its stops beyond reach, against the discretized
    // plant (the floor linear between samples: its rate as a held input of
    // an integrator) connected to the controller and simulated by lsim
    let mut fx = fixture("endstop_loop.json");
    for s in fx["stops"].as_array_mut().unwrap() {
        s["lower"] = 10.0.into();
        if !s["upper"].is_null() {
            s["upper"] = 10.0.into();
        }
    }
    let sys = fixture_seat(&fx);
    let ts = fx["ts"].as_f64().unwrap();
    let k = travel_controller(&fx);
    let w = matrix(&fx["inputs"]);
    let r = simulate::piecewise_loop(&sys, ts, &w, &k, &["travel"], &["u"]).unwrap();
    assert!(r.events().is_empty());

    let p = sys
        .proper()
        .unwrap()
        .select_names(&["w", "u"], &["travel", "z1"])
        .unwrap();
    let np = p.n_states();
    let mut a = DMatrix::zeros(np + 1, np + 1);
    a.view_mut((0, 0), (np, np)).copy_from(&p.a);
    a.view_mut((0, np), (np, 1)).copy_from(&p.b.column(0));
    let mut b = DMatrix::zeros(np + 1, 2);
    b.view_mut((0, 1), (np, 1)).copy_from(&p.b.column(1));
    b[(np, 0)] = 1.0;
    let mut c = DMatrix::zeros(2, np + 1);
    c.view_mut((0, 0), (2, np)).copy_from(&p.c);
    c.view_mut((0, np), (2, 1)).copy_from(&p.d.column(0));
    let mut d = DMatrix::zeros(2, 2);
    d.view_mut((0, 1), (2, 1)).copy_from(&p.d.column(1));
    let plant = lumped_model::StateSpace::new(a, b, c, d)
        .unwrap()
        .with_input_names(["w_rate", "u"])
        .unwrap()
        .with_output_names(["travel", "z1"])
        .unwrap()
        .discretize(ts, lumped_model::Discretization::Zoh)
        .unwrap();
    let closed = lumped_model::connect(&[&plant, &k], &["w_rate"], &["travel", "z1", "u"]).unwrap();
    let len = w.ncols();
    let rate = DMatrix::from_fn(1, len, |_, j| {
        if j + 1 < len {
            (w[(0, j + 1)] - w[(0, j)]) / ts
        } else {
            0.0
        }
    });
    let lin = simulate::lsim(&closed, &rate, None).unwrap();
    let got = |name: &str| DMatrix::from_row_slice(1, len, r.output(name).unwrap());
    let mut worst = 0.0_f64;
    for (i, name) in ["travel", "z1"].into_iter().enumerate() {
        let want = lin.outputs().rows(i, 1).into_owned();
        let e = (got(name) - &want).amax() / want.amax();
        worst = worst.max(e);
    }
    let u = DMatrix::from_row_slice(1, len, &r.input("u").unwrap());
    let want_u = lin.outputs().rows(2, 1).into_owned();
    let eu = (u - &want_u).amax() / want_u.amax();
    assert!(
        worst < 1e-11 && eu < 1e-11,
        "outputs {worst:e}, force {eu:e}"
    );
    println!("linear loop: outputs {worst:e}, force {eu:e} relative");
}

#[test]
fn a_sampled_loop_refuses_what_it_cannot_close() {
    let fx = fixture("endstop_loop.json");
    let sys = fixture_seat(&fx);
    let ts = fx["ts"].as_f64().unwrap();
    let k = travel_controller(&fx);
    let w = matrix(&fx["inputs"]);
    match simulate::piecewise_loop(&sys, 2.0 * ts, &w, &k, &["travel"], &["u"]) {
        Err(Error::InvalidArgument { name, reason }) => {
            assert_eq!(name, "controller");
            assert!(reason.contains("0.002"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    match simulate::piecewise_loop(&sys, ts, &w, &k, &["travl"], &["u"]) {
        Err(Error::UnknownName { kind, name, known }) => {
            assert_eq!((kind, name.as_str()), ("output", "travl"));
            assert_eq!(known, ["travel", "z1", "z1_acc"]);
        }
        other => panic!("{other:?}"),
    }
    match simulate::piecewise_loop(&sys, ts, &w, &k, &["travel"], &["w"]) {
        Err(Error::UnknownName { kind, name, .. }) => {
            assert_eq!((kind, name.as_str()), ("force input", "w"));
        }
        other => panic!("{other:?}"),
    }
    match simulate::piecewise_loop(&sys, ts, &w, &k, &["travel", "z1"], &["u"]) {
        Err(Error::InvalidArgument { name, .. }) => assert_eq!(name, "measured"),
        other => panic!("{other:?}"),
    }
    // the acceleration depends on u directly and the controller has feedthrough
    match simulate::piecewise_loop(&sys, ts, &w, &k, &["z1_acc"], &["u"]) {
        Err(Error::InvalidArgument { name, reason }) => {
            assert_eq!(name, "controller");
            assert!(reason.contains("algebraic loop"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    match simulate::piecewise_loop(&sys, ts, &DMatrix::zeros(2, 10), &k, &["travel"], &["u"]) {
        Err(Error::Shape { what, rows, .. }) => assert_eq!((what, rows), ("disturbances", 2)),
        other => panic!("{other:?}"),
    }
}
