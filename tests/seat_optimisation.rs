//! The seat optimisation of `examples/comfort` on `lumped::design`: the
//! optimum of the 9-DoF vehicle (k5 5000 N/m on its bound, c5 302.37 N s/m),
//! its KKT conditions, a grid of the objective that agrees, the optimum of
//! the 2-DoF seat and of a 4-DoF model nobody tuned, the static sag and its
//! bound, exact gradients against differences, and bad requests.

use lumped::comfort::{Weighting, ride_rms};
use lumped::design::{
    Criterion, Optimum, Problem, RideRms, STANDARD_GRAVITY, Side, StaticDeflection,
};
use lumped::models::{CrewSeat, VehicleCrew};
use lumped::road::{Iso8608, RoadInput};
use lumped::{Error, SecondOrderModel};

lumped::model! {
    /// A cab occupant (head on a body) on a seat over a floor on two mounts
    /// that meet the road 0.21 s apart: odd values, for the tests.
    pub struct CabSeat {
        params {
            mh: 6.3, mb: 67.0, msd: 13.7, mf: 412.0,
            kh: 97_000.0, ch: 610.0, kb: 71_300.0, cb: 1_180.0,
            kseat: 27_400.0, cseat: 905.0,
            k1: 388_000.0, c1: 3_300.0, k2: 251_000.0, c2: 2_050.0,
        }
        dofs { head: mass(mh), body: mass(mb), seat: mass(msd), floor: mass(mf) }
        inputs { w1: displacement, w2: displacement }
        elements {
            spring_damper(kh, ch) between head, body;
            spring_damper(kb, cb) between body, seat;
            mount: spring_damper(kseat, cseat) between seat, floor;
            spring_damper(k1, c1) between floor, w1;
            spring_damper(k2, c2) between floor, w2;
        }
        outputs { head_acc: acc(head), travel: deflection(mount) }
    }
}

/// The paper's 40 km/h (m/s).
const PAPER_SPEED: f64 = 40.0 / 3.6;
/// r.m.s. travel limit: a third of the assumed +-50 mm stroke.
const TRAVEL: f64 = 0.05 / 3.0;

fn physical() -> VehicleCrew {
    VehicleCrew::DEFAULT.with_suspension_values_swapped()
}

fn vehicle_road(class: Iso8608, speed: f64) -> RoadInput {
    RoadInput::iso8608(class, speed)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", 5.0)
}

fn cab_road() -> RoadInput {
    RoadInput::iso8608(Iso8608::D, 15.0)
        .wheel_at("w1", 0.0)
        .wheel_at("w2", 0.21 * 15.0)
}

/// The seat problem of `model`: its seat `k`, `c` within the example's
/// bounds, `objective` (Wk) minimised, r.m.s. `travel` at most [`TRAVEL`].
fn solve<M: SecondOrderModel + Clone + 'static>(
    model: M,
    road: &RoadInput,
    seat: [&str; 2],
    objective: &str,
    travel: &str,
) -> Optimum<M> {
    Problem::new(model)
        .vary(seat[0], 5.0e3, 2.0e5)
        .vary(seat[1], 50.0, 2.0e4)
        .minimise(RideRms::new(road, objective).weighted(Weighting::Wk))
        .subject_to(RideRms::new(road, travel).at_most(TRAVEL))
        .solve()
        .unwrap()
}

/// The optimum's KKT residual, and a grid uniform in `ln` over the bounds
/// whose best feasible point is no better and within two spacings.
fn assert_optimum<M: SecondOrderModel + Clone>(
    o: &Optimum<M>,
    road: &RoadInput,
    seat: [&str; 2],
    objective: &str,
    travel: &str,
    n: usize,
) {
    assert!(o.objective() < o.start_objective());
    assert!(o.kkt_residual() <= 1e-9 * 1e3, "{}", o.kkt_residual());
    let axis =
        |lo: f64, hi: f64, i: usize| (lo.ln() + (hi / lo).ln() * i as f64 / (n - 1) as f64).exp();
    let mut best = (f64::INFINITY, [0.0; 2]);
    for i in 0..n {
        for j in 0..n {
            let p = [axis(5.0e3, 2.0e5, i), axis(50.0, 2.0e4, j)];
            let m = o
                .model()
                .with_parameter(seat[0], p[0])
                .unwrap()
                .with_parameter(seat[1], p[1])
                .unwrap();
            if ride_rms(&m, road, travel, None).unwrap() <= TRAVEL {
                let aw = ride_rms(&m, road, objective, Some(Weighting::Wk)).unwrap();
                if aw < best.0 {
                    best = (aw, p);
                }
            }
        }
    }
    assert!(
        best.0 >= o.objective() * (1.0 - 1e-6),
        "grid point {best:?} beats the optimum {}",
        o.objective()
    );
    let spacing = [
        (2.0e5_f64 / 5.0e3).ln() / (n - 1) as f64,
        (2.0e4_f64 / 50.0).ln() / (n - 1) as f64,
    ];
    for (k, name) in seat.iter().enumerate() {
        let d = (best.1[k] / o.value(name).unwrap()).ln().abs();
        assert!(
            d <= 2.0 * spacing[k] * (1.0 + 1e-9),
            "{name}: grid's best {best:?} is {d} in ln from the optimum"
        );
    }
}

fn grid_points() -> usize {
    if cfg!(debug_assertions) { 7 } else { 21 }
}

#[test]
fn vehicle_seat_optimum_is_the_reference() {
    // k5 on its lower bound, c5 302.37 N s/m, head a_w 0.4101 m/s^2 (class C, 40 km/h)
    let road = vehicle_road(Iso8608::C, PAPER_SPEED);
    let o = solve(physical(), &road, ["k5", "c5"], "head_acc", "seat_travel");
    assert_eq!(o.bounds()[0].active, Some(Side::Lower));
    assert!(
        (o.value("c5").unwrap() - 302.37).abs() < 0.01,
        "{}",
        o.value("c5").unwrap()
    );
    assert!((o.objective() - 0.4101).abs() < 1e-4, "{}", o.objective());
    assert_eq!(o.decided_by(), ["k5 on its lower bound"]);
    assert_optimum(
        &o,
        &road,
        ["k5", "c5"],
        "head_acc",
        "seat_travel",
        grid_points(),
    );
}

#[test]
fn vehicle_seat_optimum_on_class_e_is_one() {
    let road = vehicle_road(Iso8608::E, PAPER_SPEED);
    let o = solve(physical(), &road, ["k5", "c5"], "head_acc", "seat_travel");
    assert!(o.constraints()[0].active);
    assert_optimum(
        &o,
        &road,
        ["k5", "c5"],
        "head_acc",
        "seat_travel",
        grid_points(),
    );
}

#[test]
fn crew_seat_and_cab_seat_optima_are_one() {
    let floor = RoadInput::iso8608(Iso8608::D, 5.0).wheel_at("w", 0.0);
    let o = solve(
        CrewSeat::DEFAULT,
        &floor,
        ["ks", "cs"],
        "occupant_acc",
        "travel",
    );
    assert_optimum(
        &o,
        &floor,
        ["ks", "cs"],
        "occupant_acc",
        "travel",
        grid_points(),
    );
    let o = solve(
        CabSeat::DEFAULT,
        &cab_road(),
        ["kseat", "cseat"],
        "head_acc",
        "travel",
    );
    assert_optimum(
        &o,
        &cab_road(),
        ["kseat", "cseat"],
        "head_acc",
        "travel",
        grid_points(),
    );
}

#[test]
fn the_soft_optimum_sags_128_mm_and_a_sag_bound_decides_the_stiffness() {
    // the crew's 65.2 kg on k5 = 5 kN/m: 65.2 g / 5000 = 127.9 mm
    let v = VehicleCrew {
        k5: 5_000.0,
        c5: 302.37,
        ..physical()
    };
    let sag = -StaticDeflection::under_gravity("seat_travel")
        .deflection(&v)
        .unwrap();
    assert!(
        (sag - 65.2 * STANDARD_GRAVITY / 5_000.0).abs() < 1e-9,
        "{sag}"
    );
    let road = vehicle_road(Iso8608::C, PAPER_SPEED);
    let o = Problem::new(physical())
        .vary("k5", 5.0e3, 2.0e5)
        .vary("c5", 50.0, 2.0e4)
        .minimise(RideRms::new(&road, "head_acc").weighted(Weighting::Wk))
        .subject_to(RideRms::new(&road, "seat_travel").at_most(TRAVEL))
        .subject_to(StaticDeflection::under_gravity("seat_travel").at_most(0.05))
        .solve()
        .unwrap();
    // k5 = 65.2 g / 0.05 m, the optimum decided by the sag bound alone
    assert!((o.value("k5").unwrap() - 65.2 * STANDARD_GRAVITY / 0.05).abs() < 1e-3 * 12_788.0);
    assert_eq!(o.decided_by(), ["static(seat_travel, gravity)"]);
}

#[test]
fn gradients_match_central_differences() {
    let v = VehicleCrew {
        k5: 61_000.0,
        c5: 1_750.0,
        ..physical()
    };
    let road = vehicle_road(Iso8608::C, PAPER_SPEED);
    let names = ["k5", "c5", "m5"];
    let mut criteria: Vec<Box<dyn Criterion<VehicleCrew>>> = vec![
        Box::new(
            RideRms::new(&road, "head_acc")
                .weighted(Weighting::Wk)
                .tolerance(1e-10),
        ),
        Box::new(StaticDeflection::under_gravity("seat_travel")),
    ];
    for c in &mut criteria {
        c.prepare(&v, &names).unwrap();
        let e = c.evaluate(&v, &names).unwrap();
        for (j, name) in names.iter().enumerate() {
            let p = v.parameter(name).unwrap();
            let mut fd = |h: f64| {
                let mut at = |h: f64| {
                    c.evaluate(&v.with_parameter(name, p * (1.0 + h)).unwrap(), &[])
                        .unwrap()
                        .value
                };
                (at(h) - at(-h)) / (2.0 * h * p)
            };
            let (fine, coarse) = (fd(1e-4), fd(2e-4));
            let numeric = (4.0 * fine - coarse) / 3.0;
            let scale = e.gradient[j].abs().max(1e-12 * e.value / p);
            assert!(
                (e.gradient[j] - numeric).abs() <= 1e-5 * scale,
                "{} d/d{name}: {} vs {numeric}",
                c.name(),
                e.gradient[j]
            );
        }
    }
}

#[test]
fn bad_requests_are_errors() {
    let road = vehicle_road(Iso8608::C, PAPER_SPEED);
    let base = || {
        Problem::new(physical()).minimise(RideRms::new(&road, "head_acc").weighted(Weighting::Wk))
    };
    for p in [
        base().vary("k5", 2.0e5, 5.0e3),
        base().vary("k5", -1.0, 10.0),
        base().vary("k9", 5.0e3, 2.0e5),
        base()
            .vary("k5", 5.0e3, 2.0e5)
            .subject_to(RideRms::new(&road, "seat_travel").at_most(0.0)),
        base()
            .vary("k5", 5.0e3, 2.0e5)
            .subject_to(StaticDeflection::under_gravity("sag").at_most(0.1)),
    ] {
        assert!(p.solve().is_err());
    }
    // a travel no seat inside the bounds can meet
    let tight = base()
        .vary("k5", 5.0e3, 2.0e5)
        .vary("c5", 50.0, 2.0e4)
        .subject_to(RideRms::new(&road, "seat_travel").at_most(1e-4 / 3.0));
    assert!(matches!(tight.solve(), Err(Error::Design(_))));
}
