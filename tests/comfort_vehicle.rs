//! The seat controllers on the whole vehicle and the 7-station comparison
//! (the study of `examples/comfort`), on the library's API.

use lumped::comfort::{Weighting, ride_rms};
use lumped::control::augment_integral_names;
use lumped::models::paper_comfort::{
    self, Design, FORCE, MEASURED, ROAD, closed_loop, spectral_radius,
};
use lumped::models::{ActiveVehicleCrew, CrewSeat, TrackedVehicleCrew, VehicleCrew};
use lumped::nalgebra::{Complex, DMatrix};
use lumped::road::{Iso8608, RoadInput};
use lumped::{Discretization, SecondOrderModel, StateSpace, connect};

/// The paper's 40 km/h: the 5 m wheelbase is 900 samples of 0.5 ms.
const SPEED: f64 = 40.0 / 3.6;

fn plant() -> StateSpace {
    paper_comfort::plant(&paper_comfort::vehicle()).unwrap()
}

fn closed(d: Design, plant: &StateSpace) -> (Option<StateSpace>, StateSpace) {
    let k = d.controller(plant).unwrap();
    let c = closed_loop(plant, k.as_ref()).unwrap();
    (k, c)
}

fn road(class: Iso8608, speed: f64) -> RoadInput {
    RoadInput::iso8608(class, speed)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", 5.0)
}

fn head_aw(sys: &StateSpace) -> f64 {
    ride_rms(
        sys,
        &road(Iso8608::C, SPEED),
        "head_acc",
        Some(Weighting::Wk),
    )
    .unwrap()
}

fn gm_db(plant: &StateSpace, k: &StateSpace) -> lumped::Margins {
    paper_comfort::loop_transfer(plant, k)
        .unwrap()
        .stability_margins()
        .unwrap()
}

#[test]
fn on_their_own_seat_model_the_loops_have_the_designed_poles() {
    // separation principle: the design's five poles and the predictor's four
    let seat = paper_comfort::seat_plant().unwrap();
    for g in [
        paper_comfort::paper_gain().unwrap(),
        paper_comfort::seat_lqr_gain().unwrap(),
    ] {
        let designed = g
            .augmented
            .state_feedback_on(&[FORCE], &g.gain)
            .unwrap()
            .poles()
            .unwrap();
        let k = paper_comfort::seat_controller(&g.gain, paper_comfort::SEAT_NOISE).unwrap();
        let poles = connect(&[&seat, &k], &["w"], &[MEASURED])
            .unwrap()
            .poles()
            .unwrap();
        assert_eq!(poles.len(), 9);
        for p in &designed {
            let nearest = poles
                .iter()
                .map(|q| (q - p).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-6, "design pole {p} missing ({nearest})");
        }
        assert!(poles.iter().all(|p| p.norm() < 1.0));
    }
    // the paper puts its slowest pole at 0.9992
    let paper = paper_comfort::paper_gain().unwrap();
    let slowest = paper
        .augmented
        .state_feedback_on(&[FORCE], &paper.gain)
        .unwrap()
        .poles()
        .unwrap();
    let rho = slowest.iter().fold(0.0_f64, |m, p| m.max(p.norm()));
    assert!((rho - 0.9992).abs() < 1e-9, "{rho}");
}

#[test]
fn the_paper_controller_is_unstable_on_the_vehicle() {
    let p = plant();
    let (_, c) = closed(Design::Paper, &p);
    let rho = spectral_radius(&c).unwrap();
    assert!((1.0005..1.002).contains(&rho), "{rho}");
    let unstable: Vec<Complex<f64>> = c
        .poles()
        .unwrap()
        .into_iter()
        .filter(|z| z.norm() >= 1.0)
        .collect();
    assert_eq!(unstable.len(), 2);
    for z in unstable {
        // real poles beyond z = 1, at the frequencies of the slow integral loop
        let f = z.ln().norm() / paper_comfort::TS / (2.0 * std::f64::consts::PI);
        assert!(z.im.abs() < 1e-12 && (0.1..0.4).contains(&f), "{z} {f}");
    }
}

#[test]
fn the_paper_controller_margin_says_which_gain_reduction_stabilizes_it() {
    // the nearest phase crossover asks for a reduction by GM = -6.6 dB;
    // closing the loop below and above that gain confirms it by the poles
    let p = plant();
    let k = Design::Paper.controller(&p).unwrap().unwrap();
    let gm = gm_db(&p, &k).gain_margin();
    let db = 20.0 * gm.log10();
    assert!((-7.5..-5.5).contains(&db), "{db}");
    let radius = |g: f64| {
        let mut scaled = k.clone();
        scaled.c *= g;
        scaled.d *= g;
        spectral_radius(&closed_loop(&p, Some(&scaled)).unwrap()).unwrap()
    };
    assert!(radius(0.9 * gm) < 1.0);
    assert!(radius(1.1 * gm) > 1.0);
}

#[test]
fn fig5_own_loop_has_a_fifth_of_a_decibel() {
    // the pole placed on the sampling zero -0.9477 leaves the loop a margin of ~+0.19 dB at Nyquist
    let g = paper_comfort::paper_gain().unwrap();
    let m = paper_comfort::state_feedback_transfer(&g.augmented, &g.gain)
        .unwrap()
        .stability_margins()
        .unwrap();
    let db = 20.0 * m.gain_margin().log10();
    assert!((0.15..0.25).contains(&db), "{db}");
    let zero = paper_comfort::paper_poles()
        .unwrap()
        .into_iter()
        .map(|z| z.re)
        .fold(f64::INFINITY, f64::min);
    assert!((zero + 0.9477).abs() < 1e-4, "{zero}");
}

#[test]
fn the_verdict_on_fig5_depends_on_the_observer() {
    // 10 um of assumed sensor noise: unstable; 100 um: stable; and the
    // DLQR's integral gain is about 5 times the paper's
    let p = plant();
    let radius = |sigma: f64| {
        let noise = paper_comfort::Noise {
            measurement: sigma * sigma,
            ..paper_comfort::SEAT_NOISE
        };
        let k = paper_comfort::seat_controller(&paper_comfort::paper_gain().unwrap().gain, noise)
            .unwrap();
        spectral_radius(&closed_loop(&p, Some(&k)).unwrap()).unwrap()
    };
    assert!(radius(10e-6) > 1.0 && radius(100e-6) < 1.0);
    let ratio = paper_comfort::seat_lqr_gain().unwrap().gain[(0, 4)]
        / paper_comfort::paper_gain().unwrap().gain[(0, 4)];
    assert!((4.5..5.5).contains(&ratio), "{ratio}");
}

#[test]
fn the_seat_lqr_and_the_vehicle_lqg_are_stable_with_margins() {
    let p = plant();
    for (d, gm_min, pm_min, modulus_min) in [
        (Design::SeatLqr, 9.0, 45.0, 0.6),
        (Design::VehicleLqg, 5.0, 55.0, 0.44),
    ] {
        let (k, c) = closed(d, &p);
        let rho = spectral_radius(&c).unwrap();
        assert!(rho < 0.9995, "{d:?} {rho}");
        let m = gm_db(&p, &k.unwrap());
        assert!(20.0 * m.gain_margin().log10() > gm_min, "{d:?} {m:?}");
        assert!(m.phase_margin() > pm_min, "{d:?} {m:?}");
        assert!(m.stability_margin() > modulus_min, "{d:?} {m:?}");
    }
}

#[test]
fn margins_of_a_known_loop() {
    // L = 2 / (s + 1)^3: phase crossover at sqrt(3) rad/s with |L| = 1/4,
    // gain crossover where (1 + w^2)^1.5 = 2, phase margin 180 - 3 atan(w)
    let l = StateSpace::new(
        DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -1.0, -3.0, -3.0]),
        DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]),
        DMatrix::from_row_slice(1, 3, &[2.0, 0.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let m = l.stability_margins().unwrap();
    assert!((m.gain_margin() - 4.0).abs() < 1e-9);
    let wc = (2f64.powf(2.0 / 3.0) - 1.0).sqrt();
    assert!(
        (m.phase_margin() - (180.0 - 3.0 * wc.atan().to_degrees())).abs() < 1e-6,
        "{m:?}"
    );
    assert!((m.phase_crossover().unwrap() - 3f64.sqrt()).abs() < 1e-9);
}

fn heave(sys: &StateSpace, out: &str, f: &[f64]) -> Vec<Complex<f64>> {
    let w: Vec<f64> = f.iter().map(|f| 2.0 * std::f64::consts::PI * f).collect();
    let fr = sys.frequency_response(&w).unwrap();
    let (o, i, j) = (
        sys.output_index(out).unwrap(),
        sys.input_index(ROAD[0]).unwrap(),
        sys.input_index(ROAD[1]).unwrap(),
    );
    fr.response(o, i)
        .iter()
        .zip(fr.response(o, j))
        .map(|(a, b)| a + b)
        .collect()
}

#[test]
fn closed_loop_transmissibility_is_one_at_dc_and_the_loop_formula_elsewhere() {
    let p = plant();
    let f = [0.005, 1.0, 5.0, 50.0, 400.0];
    let w: Vec<f64> = f.iter().map(|f| 2.0 * std::f64::consts::PI * f).collect();
    for d in [Design::Passive, Design::SeatLqr, Design::VehicleLqg] {
        let (k, c) = closed(d, &p);
        // at DC everything moves with the road (the integrator nulls the travel)
        let t = heave(&c, "head", &f)[0] / heave(&c, "chassis", &f)[0];
        assert!((t.norm() - 1.0).abs() < 1e-3, "{d:?} {t}");
        let Some(k) = k else { continue };
        // head = G_ha a + G_hu u,  u = K (1 - K G_yu)^-1 G_ya a (u = K y)
        let open = p
            .select_names(&["a1", "a2", "u"], &["head", "seat_travel"])
            .unwrap();
        let (g_ha, g_ya) = (heave(&open, "head", &f), heave(&open, "seat_travel", &f));
        let single = |out: &str| {
            p.select_names(&["u"], &[out])
                .unwrap()
                .frequency_response(&w)
                .unwrap()
                .response(0, 0)
        };
        let (g_hu, g_yu) = (single("head"), single("seat_travel"));
        let kf = k.frequency_response(&w).unwrap().response(0, 0);
        let got = heave(&c, "head", &f);
        for i in 0..f.len() {
            let expected = g_ha[i] + g_hu[i] * kf[i] / (1.0 - kf[i] * g_yu[i]) * g_ya[i];
            assert!(
                (got[i] - expected).norm() <= 1e-6 * expected.norm().max(1e-12),
                "{d:?} at {} Hz: {} vs {expected}",
                f[i],
                got[i]
            );
        }
    }
}

#[test]
fn the_loop_by_names_matches_the_loop_with_a_junction() {
    let p = plant();
    let k = Design::SeatLqr.controller(&p).unwrap().unwrap();
    let split = StateSpace::new_discrete(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(2, 0),
        DMatrix::from_element(2, 1, 1.0),
        paper_comfort::TS,
    )
    .unwrap()
    .with_names(Vec::<String>::new(), ["heave"], ROAD)
    .unwrap();
    let a = connect(&[&p, &k, &split], &["heave"], &["head"]).unwrap();
    let b = closed_loop(&p, Some(&k)).unwrap();
    let f = [
        2.0 / (2.0 * std::f64::consts::PI),
        30.0 / (2.0 * std::f64::consts::PI),
    ];
    let fa = a.frequency_response(&[2.0, 30.0]).unwrap().response(0, 0);
    for (x, y) in fa.iter().zip(&heave(&b, "head", &f)) {
        assert!((x - y).norm() < 1e-7 * y.norm(), "{x} {y}");
    }
}

#[test]
fn the_discrete_passive_ride_agrees_with_the_continuous_model() {
    let (_, c) = closed(Design::Passive, &plant());
    let v = paper_comfort::vehicle();
    for (out, w) in [
        ("head_acc", Some(Weighting::Wk)),
        ("seat_acc", Some(Weighting::Wk)),
        ("seat_travel", None),
    ] {
        let exact = ride_rms(&v, &road(Iso8608::C, SPEED), out, w).unwrap();
        let sampled = ride_rms(&c, &road(Iso8608::C, SPEED), out, w).unwrap();
        assert!(
            (sampled / exact - 1.0).abs() < 5e-3,
            "{out}: {sampled} vs {exact}"
        );
    }
}

#[test]
fn the_lqg_improves_comfort_and_the_seat_lqr_barely() {
    let p = plant();
    let aw = |d| head_aw(&closed(d, &p).1);
    let (passive, seat, lqg) = (
        aw(Design::Passive),
        aw(Design::SeatLqr),
        aw(Design::VehicleLqg),
    );
    assert!((1.3..1.5).contains(&passive), "{passive}");
    assert!(seat < passive && seat > 0.9 * passive, "{seat} {passive}");
    assert!(lqg < 0.7 * passive, "{lqg} {passive}");
}

fn seven_road(v: &TrackedVehicleCrew, speed: f64) -> RoadInput {
    (0..7).fold(RoadInput::iso8608(Iso8608::C, speed), |r, i| {
        r.wheel_at(&format!("a[{i}]"), v.xw[i] - v.xw[0])
    })
}

#[test]
fn seven_stations_average_the_road() {
    let two = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    let seven = TrackedVehicleCrew::DEFAULT.with_suspension_values_swapped();
    let a2 = ride_rms(
        &two,
        &road(Iso8608::C, 11.11),
        "head_acc",
        Some(Weighting::Wk),
    )
    .unwrap();
    let a7 = ride_rms(
        &seven,
        &seven_road(&seven, 11.11),
        "head_acc",
        Some(Weighting::Wk),
    )
    .unwrap();
    assert!(a7 < 0.3 * a2, "{a7} {a2}");
}

fn mode_hz<M: SecondOrderModel>(model: &M, q: &str) -> f64 {
    let modes = lumped::modal::undamped_of(model).unwrap();
    modes.frequencies_hz()[modes.mode_for_name(q).unwrap()]
}

#[test]
fn seven_stations_change_pitch_only() {
    let two = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    let seven = TrackedVehicleCrew::DEFAULT.with_suspension_values_swapped();
    for q in ["y", "y5", "y1"] {
        let (a, b) = (mode_hz(&two, q), mode_hz(&seven, q));
        assert!((b / a - 1.0).abs() < 1e-9, "{q}: {a} {b}");
    }
    // even stations over +-2.5 m: sum ks xw^2 is 4/9 of the two ends', the pitch 2/3
    let ratio = mode_hz(&seven, "theta") / mode_hz(&two, "theta");
    assert!((ratio - 2.0 / 3.0).abs() < 0.01, "{ratio}");
    // spread over +-3.75 m the seven stations have the two stations' pitch
    let mut wide = seven;
    for (i, x) in wide.xw.iter_mut().enumerate() {
        *x = 3.75 * (i as f64 / 3.0 - 1.0);
    }
    assert!((mode_hz(&wide, "theta") / mode_hz(&two, "theta") - 1.0).abs() < 0.01);
}

#[test]
fn tick_labels_never_read_minus_zero() {
    assert_eq!(lumped::plot::tick(-1e-17, 0.1), "0");
    assert_eq!(lumped::plot::tick(-0.04, 0.1), "0");
    assert_eq!(lumped::plot::tick(-0.5, 0.1), "-0.5");
    assert_eq!(lumped::plot::tick(250.0, 50.0), "250");
    assert_eq!(lumped::plot::log_tick(0.2), "0.2");
    assert_eq!(lumped::plot::log_tick(100.0), "100");
    assert_eq!(lumped::plot::log_tick(2e-6), "2e-6");
    let p = lumped::plot::points(&[0.0, 1.0, 2.0, 3.0, 4.0], &[0.0; 5], 1.0, 2);
    assert_eq!(p.last().map(|p| p.0), Some(4.0));
}

#[test]
fn the_integral_loop_sees_a_softer_plant_on_the_vehicle() {
    // the actuator is in parallel with the spring it works across, and its
    // force is internal: statically travel = u / ks on the seat model,
    // u / k5 on the vehicle (the chassis feels no net force)
    let v = paper_comfort::vehicle();
    let dc = |sys: StateSpace| {
        sys.select_names(&[FORCE], &[MEASURED])
            .unwrap()
            .dc_gain()
            .unwrap()[(0, 0)]
    };
    let (s, c) = (dc(paper_comfort::seat_plant().unwrap()), dc(plant()));
    assert!((s * CrewSeat::DEFAULT.ks - 1.0).abs() < 1e-9, "{s}");
    assert!((c * v.k5 - 1.0).abs() < 1e-9, "{c}");
    assert!(c / s > 2.5);
}

#[test]
fn a_rigid_mass_on_k5_c5_gives_the_same_unstable_poles() {
    lumped::model! {
        struct Rigid {
            params { m: 65.2, k5: 18_000.0, c5: 200.0 }
            dofs { y: mass(m) }
            inputs { floor: displacement, u: force }
            elements { mount: spring_damper(k5, c5) between y, floor; force(u) on y; }
            outputs { seat_travel: deflection(mount) }
        }
    }
    let p = plant();
    let (k, c) = closed(Design::Paper, &p);
    let rigid = Rigid::DEFAULT
        .proper()
        .unwrap()
        .select_names(&["floor", "u"], &[MEASURED])
        .unwrap()
        .discretize(paper_comfort::TS, Discretization::Zoh)
        .unwrap();
    let on_mass = connect(&[&rigid, &k.unwrap()], &["floor"], &[MEASURED]).unwrap();
    let outside = |s: &StateSpace| -> Vec<Complex<f64>> {
        s.poles()
            .unwrap()
            .into_iter()
            .filter(|z| z.norm() >= 1.0)
            .collect()
    };
    let (a, b) = (outside(&c), outside(&on_mass));
    assert_eq!(a.len(), 2);
    for z in &a {
        assert!(b.iter().any(|w| (w - z).norm() < 1e-5), "{z} not in {b:?}");
    }
}

/// The 2-DoF gain fed back from vehicle states mapped onto the 2-DoF ones.
fn mapped(gain: &DMatrix<f64>) -> StateSpace {
    let v = paper_comfort::vehicle();
    let aug = augment_integral_names(&plant(), &[MEASURED]).unwrap();
    let n = aug.n_states();
    let masses = [v.m1, v.m2, v.m3, v.m4, v.m5];
    let total: f64 = masses.iter().sum();
    let mut t = DMatrix::zeros(5, n);
    for (i, m) in masses.iter().enumerate() {
        t[(0, aug.state_index(&format!("y{}", i + 1)).unwrap())] = m / total;
        t[(2, aug.state_index(&format!("v(y{})", i + 1)).unwrap())] = m / total;
    }
    t[(1, aug.state_index("y").unwrap())] = 1.0;
    t[(3, aug.state_index("v(y)").unwrap())] = 1.0;
    t[(4, n - 1)] = 1.0;
    aug.state_feedback_on(&[FORCE], &(gain * t))
        .unwrap()
        .select_names(&ROAD, &["head_acc"])
        .unwrap()
}

#[test]
fn the_mapped_state_feedback_is_stable_but_worse() {
    let passive = head_aw(&closed(Design::Passive, &plant()).1);
    let paper = mapped(&paper_comfort::paper_gain().unwrap().gain);
    let lqr = mapped(&paper_comfort::seat_lqr_gain().unwrap().gain);
    for s in [&paper, &lqr] {
        assert!(spectral_radius(s).unwrap() < 1.0);
    }
    // the paper's gains on the mapped states double the head a_w, the DLQR's keep it near the passive one
    assert!(head_aw(&paper) > 2.0 * passive, "{passive}");
    assert!((head_aw(&lqr) / passive - 1.0).abs() < 0.05);
}

#[test]
fn on_a_soft_seat_the_lqg_improves_on_the_passive_seat() {
    // the seat optimisation's optimum for class C at 40 km/h (k5 at its lower bound), as an input here
    let v = ActiveVehicleCrew {
        k5: 5_000.0,
        c5: 302.37,
        ..paper_comfort::vehicle()
    };
    let p = paper_comfort::plant(&v).unwrap();
    let passive = head_aw(&closed(Design::OptimisedPassive, &p).1);
    let (k, c) = closed(Design::OptimisedLqg, &p);
    let active = head_aw(&c);
    assert!((0.40..0.42).contains(&passive), "{passive}");
    assert!(active < 0.8 * passive, "{active} {passive}");
    let m = gm_db(&p, &k.unwrap());
    assert!(
        spectral_radius(&c).unwrap() < 1.0
            && 20.0 * m.gain_margin().log10() > 5.0
            && m.phase_margin() > 55.0,
        "{m:?}"
    );
}
