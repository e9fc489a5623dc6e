//! The seat controllers on the whole vehicle and the 7-station comparison
//! (the computations of `examples/comfort`).

#![allow(dead_code)] // the example's modules hold more than these tests use

#[path = "../examples/common/plots.rs"]
mod common_plots;
#[path = "../examples/comfort/control.rs"]
mod control;
#[path = "../examples/paper/seat.rs"]
mod paper_seat;
#[path = "../examples/comfort/ride.rs"]
mod ride;
#[path = "../examples/comfort/stations.rs"]
mod stations;
#[path = "../examples/comfort/study.rs"]
mod study;

use control::{Design, ROAD};
use lumped::comfort::{Weighting, ride_rms};
use lumped::nalgebra::{Complex, DMatrix};
use lumped::road::{Iso8608, RoadInput};
use lumped::{StateSpace, connect};

const QUICK: study::Settings = study::Settings {
    df: 0.05,
    margin_points: 2000,
};

fn plant() -> StateSpace {
    control::plant(&control::vehicle()).unwrap()
}

fn case(d: Design) -> study::Case {
    study::case(d, &plant(), QUICK).unwrap()
}

fn wheelbase() -> f64 {
    let v = control::vehicle();
    v.l1 + v.l2
}

#[test]
fn on_their_own_seat_model_the_loops_have_the_designed_slowest_pole() {
    // separation principle: design poles and predictor poles; the paper puts
    // its slowest at 0.9992, the DLQR's slowest is its own integrator pole
    let loops = study::on_seat_model(&plant()).unwrap();
    let seat = lumped::models::CrewSeat::DEFAULT;
    let designed = [
        paper_seat::paper_design(&seat).unwrap().closed_loop,
        paper_seat::lqr_design(&seat, &paper_seat::BRYSON)
            .unwrap()
            .closed_loop,
    ];
    assert_eq!((loops[0].0, loops[1].0), (Design::Paper, Design::SeatLqr));
    for ((_, poles), designed) in loops.iter().zip(&designed) {
        assert_eq!(poles.len(), 9); // five of the design, four of the predictor
        for p in designed {
            let nearest = poles
                .iter()
                .map(|q| (q - p).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-6, "design pole {p} missing ({nearest})");
        }
        assert!(poles.iter().all(|p| p.norm() < 1.0));
    }
}

#[test]
fn the_paper_controller_is_unstable_on_the_vehicle() {
    let c = case(Design::Paper);
    let rho = c.spectral_radius();
    assert!((1.0005..1.002).contains(&rho), "{rho}");
    let unstable = c.unstable();
    assert_eq!(unstable.len(), 2);
    for (f, zeta) in unstable {
        // real poles beyond z = 1, at the frequencies of the slow integral loop
        assert!(
            (0.1..0.4).contains(&f) && (zeta + 1.0).abs() < 1e-6,
            "{f} {zeta}"
        );
    }
}

/// `controller` with its output scaled by `g`.
fn scaled(controller: &StateSpace, g: f64) -> StateSpace {
    let mut k = controller.clone();
    k.c *= g;
    k.d *= g;
    k
}

#[test]
fn the_paper_controller_margin_says_which_gain_reduction_stabilizes_it() {
    // the nearest phase crossover asks for a reduction by GM = -6.6 dB;
    // closing the loop below and above that gain confirms it by the poles
    let p = plant();
    let k = control::controller(Design::Paper, &p).unwrap().unwrap();
    let m = control::loop_margins(&p, &k, 3000).unwrap();
    let gm = m.gain_db.unwrap();
    assert!((-7.5..-5.5).contains(&gm), "{gm}");
    let factor = 10f64.powf(gm / 20.0);
    let radius = |g: f64| {
        control::spectral_radius(&control::closed_loop(&p, Some(&scaled(&k, g))).unwrap()).unwrap()
    };
    assert!(radius(0.9 * factor) < 1.0);
    assert!(radius(1.1 * factor) > 1.0);
}

#[test]
fn the_seat_lqr_and_the_vehicle_lqg_are_stable_with_margins() {
    for (d, gm_min, pm_min, modulus_min) in [
        (Design::SeatLqr, 9.0, 45.0, 0.6),
        (Design::VehicleLqg, 5.0, 55.0, 0.44),
    ] {
        let c = case(d);
        assert!(
            c.spectral_radius() < 0.9995,
            "{d:?} {}",
            c.spectral_radius()
        );
        let m = c.margins.unwrap();
        assert!(m.gain_db.unwrap() > gm_min, "{d:?} {m:?}");
        assert!(m.phase_deg.unwrap() > pm_min, "{d:?} {m:?}");
        assert!(m.modulus > modulus_min, "{d:?} {m:?}");
    }
}

#[test]
fn margins_of_a_known_loop() {
    // L = 2 / (s + 1)^3: phase crossover at sqrt(3) rad/s with |L| = 1/4,
    // gain crossover where (1 + w^2)^1.5 = 2, phase margin 180 - 3 atan(w)
    let f = control::log_grid(1e-3, 10.0, 20_000);
    let l: Vec<Complex<f64>> = f
        .iter()
        .map(|f| {
            let s = Complex::new(0.0, 2.0 * std::f64::consts::PI * f);
            Complex::new(2.0, 0.0) / (s + 1.0).powi(3)
        })
        .collect();
    let m = control::margins(&f, &l);
    assert!((m.gain_db.unwrap() - 20.0 * 4f64.log10()).abs() < 1e-3);
    let wc = (2f64.powf(2.0 / 3.0) - 1.0).sqrt();
    let pm = 180.0 - 3.0 * wc.atan().to_degrees();
    assert!((m.phase_deg.unwrap() - pm).abs() < 1e-3, "{m:?}");
    assert!((m.gain_hz.unwrap() - 3f64.sqrt() / (2.0 * std::f64::consts::PI)).abs() < 1e-5);
}

#[test]
fn closed_loop_transmissibility_is_one_at_dc_and_the_loop_formula_elsewhere() {
    let p = plant();
    let f = [0.005, 1.0, 5.0, 50.0, 400.0];
    for d in [Design::Passive, Design::SeatLqr, Design::VehicleLqg] {
        let c = case(d);
        // at DC everything moves with the road (the integrator nulls the travel)
        let t = control::floor_to_head(&c.closed, &f).unwrap();
        assert!((t[0] - 1.0).abs() < 1e-3, "{d:?} {}", t[0]);
        let Some(k) = c.controller.as_ref() else {
            continue;
        };
        // head = G_ha a + G_hu u,  u = K (1 - K G_yu)^-1 G_ya a (u = K y)
        let heave = |sys: &StateSpace, out: &str, input: Option<&str>| -> Vec<Complex<f64>> {
            match input {
                None => control::heave_response(sys, out, &f).unwrap(),
                Some(i) => {
                    let s = sys.select_names(&[i], &[out]).unwrap();
                    let w: Vec<f64> = f.iter().map(|f| 2.0 * std::f64::consts::PI * f).collect();
                    s.frequency_response(&w).unwrap().response(0, 0)
                }
            }
        };
        let open = p
            .select_names(&["a1", "a2", "u"], &["head", "seat_travel"])
            .unwrap();
        let (g_ha, g_ya) = (
            heave(&open, "head", None),
            heave(&open, "seat_travel", None),
        );
        let (g_hu, g_yu) = (
            heave(&p, "head", Some("u")),
            heave(&p, "seat_travel", Some("u")),
        );
        let w: Vec<f64> = f.iter().map(|f| 2.0 * std::f64::consts::PI * f).collect();
        let kf = k.frequency_response(&w).unwrap().response(0, 0);
        let closed = heave(&c.closed, "head", None);
        for i in 0..f.len() {
            let u = kf[i] / (1.0 - kf[i] * g_yu[i]) * g_ya[i];
            let expected = g_ha[i] + g_hu[i] * u;
            assert!(
                (closed[i] - expected).norm() <= 1e-6 * expected.norm().max(1e-12),
                "{d:?} at {} Hz: {} vs {}",
                f[i],
                closed[i],
                expected
            );
        }
    }
}

/// `plant` with the heave input split onto both wheels, for `connect`.
fn split() -> StateSpace {
    StateSpace::new_discrete(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(2, 0),
        DMatrix::from_element(2, 1, 1.0),
        paper_seat::TS,
    )
    .unwrap()
    .with_names(Vec::<String>::new(), ["heave"], ROAD)
    .unwrap()
}

#[test]
fn the_loop_by_names_matches_the_loop_with_a_junction() {
    // the same loop assembled with an explicit junction for the heave input
    let p = plant();
    let k = control::controller(Design::SeatLqr, &p).unwrap().unwrap();
    let a = connect(&[&p, &k, &split()], &["heave"], &["head"]).unwrap();
    let b = control::closed_loop(&p, Some(&k)).unwrap();
    let w = [2.0, 30.0];
    let fa = a.frequency_response(&w).unwrap().response(0, 0);
    let fb = control::heave_response(
        &b,
        "head",
        &[
            w[0] / (2.0 * std::f64::consts::PI),
            w[1] / (2.0 * std::f64::consts::PI),
        ],
    )
    .unwrap();
    for (x, y) in fa.iter().zip(&fb) {
        assert!((x - y).norm() < 1e-7 * y.norm(), "{x} {y}");
    }
}

#[test]
fn the_passive_road_rms_agrees_with_ride_rms_on_the_continuous_model() {
    let c = case(Design::Passive);
    let v = control::vehicle();
    for speed in [5.0, 11.11] {
        let road = RoadInput::iso8608(Iso8608::C, speed)
            .wheel_at("a1", 0.0)
            .wheel_at("a2", wheelbase());
        for (out, w) in [("head_acc", Some(Weighting::Wk)), ("seat_travel", None)] {
            let exact = ride_rms(&v, &road, out, w).unwrap();
            let ours = c
                .rms(out, w, Iso8608::C, wheelbase(), speed)
                .unwrap()
                .unwrap();
            assert!(
                (ours / exact - 1.0).abs() < 5e-3,
                "{out} at {speed}: {ours} vs {exact}"
            );
        }
    }
}

#[test]
fn the_lqg_improves_comfort_and_the_seat_lqr_barely() {
    let aw = |d| {
        case(d)
            .rms(
                "head_acc",
                Some(Weighting::Wk),
                Iso8608::C,
                wheelbase(),
                study::SPEED,
            )
            .unwrap()
            .unwrap()
    };
    let passive = aw(Design::Passive);
    let seat = aw(Design::SeatLqr);
    let lqg = aw(Design::VehicleLqg);
    assert!((1.3..1.5).contains(&passive), "{passive}");
    assert!(seat < passive && seat > 0.9 * passive, "{seat} {passive}");
    assert!(lqg < 0.7 * passive, "{lqg} {passive}");
}

#[test]
fn the_station_comparison_agrees_with_ride_rms() {
    let cmp = stations::Comparison::new(0.05).unwrap();
    let (two, seven) = (stations::two_stations(), stations::seven_stations());
    let speed = 11.11;
    let (a2, a7) = cmp.head_aw(Iso8608::C, speed).unwrap();
    let road2 = road_input(
        &["a1", "a2"],
        &stations::two_station_delays(&two, speed),
        speed,
    );
    let names: Vec<String> = (0..7).map(|i| format!("a[{i}]")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let road7 = road_input(&refs, &stations::seven_station_delays(&seven, speed), speed);
    let exact2 = ride_rms(&two, &road2, "head_acc", Some(Weighting::Wk)).unwrap();
    let exact7 = ride_rms(&seven, &road7, "head_acc", Some(Weighting::Wk)).unwrap();
    assert!((a2 / exact2 - 1.0).abs() < 5e-3, "{a2} {exact2}");
    assert!((a7 / exact7 - 1.0).abs() < 5e-3, "{a7} {exact7}");
    // the seven stations average the road over the track: a fraction of the
    // two-station figure on the same road
    assert!(a7 < 0.3 * a2, "{a7} {a2}");
}

fn road_input(inputs: &[&str], delays: &[f64], speed: f64) -> RoadInput {
    inputs
        .iter()
        .zip(delays)
        .fold(RoadInput::iso8608(Iso8608::C, speed), |road, (i, d)| {
            road.wheel_at(i, *d * speed)
        })
}

#[test]
fn seven_stations_change_pitch_only() {
    let (two, seven) = (stations::two_stations(), stations::seven_stations());
    for q in ["y", "y5", "y1"] {
        let (a, b) = (
            stations::mode_hz(&two, q).unwrap(),
            stations::mode_hz(&seven, q).unwrap(),
        );
        assert!((b / a - 1.0).abs() < 1e-9, "{q}: {a} {b}");
    }
    let ratio =
        stations::mode_hz(&seven, "theta").unwrap() / stations::mode_hz(&two, "theta").unwrap();
    assert!((ratio - 2.0 / 3.0).abs() < 0.01, "{ratio}");
    // under heave the pitch is not excited: identical transmissibility
    let f = [0.7, 1.6, 4.0, 15.0];
    let (ta, tb) = (
        stations::heave_to_head(&two, &f).unwrap(),
        stations::heave_to_head(&seven, &f).unwrap(),
    );
    for (a, b) in ta.iter().zip(&tb) {
        assert!((a / b - 1.0).abs() < 1e-9);
    }
}

#[test]
fn tick_labels_never_read_minus_zero() {
    assert_eq!(common_plots::tick(-1e-17, 0.1), "0");
    assert_eq!(common_plots::tick(-0.04, 0.1), "0");
    assert_eq!(common_plots::tick(-0.5, 0.1), "-0.5");
    assert_eq!(common_plots::tick(250.0, 50.0), "250");
    assert_eq!(common_plots::log_tick(0.2), "0.2");
    assert_eq!(common_plots::log_tick(100.0), "100");
    assert_eq!(common_plots::log_tick(2e-6), "2e-6");
    let p = common_plots::points(&[0.0, 1.0, 2.0, 3.0, 4.0], &[0.0; 5], 1.0, 2);
    assert_eq!(p.last().map(|p| p.0), Some(4.0));
}

#[test]
fn the_integration_grid_covers_the_band() {
    let g = ride::grid(0.5);
    assert!((g[0] - 0.01).abs() < 1e-15 && (g[g.len() - 1] - ride::F_MAX).abs() < 1e-9);
    assert!(g.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn the_integral_loop_sees_a_softer_plant_on_the_vehicle() {
    // the actuator is in parallel with the spring it works across, and its
    // force is internal: statically travel = u / ks on the seat model,
    // u / k5 on the vehicle (the chassis feels no net force)
    let v = control::vehicle();
    let seat = lumped::models::CrewSeat::DEFAULT;
    let (s, c) = study::dc_compliances(&v).unwrap();
    assert!((s * seat.ks - 1.0).abs() < 1e-9, "{s}");
    assert!((c * v.k5 - 1.0).abs() < 1e-9, "{c}");
    // beyond the paper loop's gain margin of a factor ~2.1
    assert!(c / s > 2.5);
}

#[test]
fn the_mapped_state_feedback_is_stable_but_worse() {
    let p = plant();
    let passive = case(Design::Passive)
        .rms(
            "head_acc",
            Some(Weighting::Wk),
            Iso8608::C,
            wheelbase(),
            study::SPEED,
        )
        .unwrap()
        .unwrap();
    let mapped = study::mapped(&p, wheelbase(), QUICK).unwrap();
    let (paper, lqr) = (&mapped[0], &mapped[1]);
    assert_eq!((paper.design, lqr.design), (Design::Paper, Design::SeatLqr));
    for m in &mapped {
        assert!(m.poles.iter().all(|z| z.norm() < 1.0), "{:?}", m.design);
    }
    // the paper's gains on the mapped states double the head a_w
    let paper_aw = paper.head_aw.unwrap();
    assert!(paper_aw > 2.0 * passive, "{paper_aw} {passive}");
    // the DLQR's keep it near the passive one with little phase margin
    assert!((lqr.head_aw.unwrap() / passive - 1.0).abs() < 0.05);
    let m = lqr.margins;
    assert!(m.phase_deg.unwrap() < 15.0 && m.modulus < 0.2, "{m:?}");
}

#[test]
fn on_a_soft_seat_the_lqg_improves_on_the_passive_seat() {
    // the seat optimisation's optimum for class C at 11.11 m/s (k5 at its
    // lower bound), as an input here
    let v = lumped::models::ActiveVehicleCrew {
        k5: 5_000.0,
        c5: 302.37,
        ..control::vehicle()
    };
    let p = control::plant(&v).unwrap();
    let aw = |d| {
        study::case(d, &p, QUICK)
            .unwrap()
            .rms(
                "head_acc",
                Some(Weighting::Wk),
                Iso8608::C,
                wheelbase(),
                study::SPEED,
            )
            .unwrap()
            .unwrap()
    };
    let passive = aw(Design::OptimisedPassive);
    let active = aw(Design::OptimisedLqg);
    assert!((0.40..0.42).contains(&passive), "{passive}");
    assert!(active < 0.8 * passive, "{active} {passive}");
    let c = study::case(Design::OptimisedLqg, &p, QUICK).unwrap();
    let m = c.margins.unwrap();
    assert!(
        c.is_stable() && m.gain_db.unwrap() > 5.0 && m.phase_deg.unwrap() > 55.0,
        "{m:?}"
    );
}
