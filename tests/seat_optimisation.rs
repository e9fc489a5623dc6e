//! The seat optimisation of examples/comfort/seat.rs: exact gradients
//! against central differences, the quadrature against `ride_rms`, the KKT
//! conditions at the optimum, a grid of the objective and Nelder-Mead from
//! other starts.
//!
//! The optimum checks (a 41x41 grid and three Nelder-Mead runs: about 3000
//! objective evaluations) take minutes unoptimised: in debug builds they run
//! on the 2-DoF `CrewSeat` only, with an 11x11 grid and one start; the full
//! checks on `CrewSeat`, the 9-DoF `VehicleCrew` and the 4-DoF test model
//! run in optimised builds (`cargo test --release -p lumped --test
//! seat_optimisation`).

#[path = "../examples/comfort/seat.rs"]
mod seat;

use lumped::comfort::{Weighting, ride_rms};
use lumped::models::{CrewSeat, VehicleCrew};
use lumped::road::{Iso8608, RoadInput};
use lumped::sensitivity::spectral_gradient;
use seat::*;

lumped::model! {
    /// A cab occupant (head on a body) on a seat over a floor on two mounts
    /// that meet the road 0.21 s apart: odd values, for the tests.
    pub struct CabSeat {
        params {
            /// Head mass (kg).
            mh: 6.3,
            /// Body mass (kg).
            mb: 67.0,
            /// Seat mass (kg).
            msd: 13.7,
            /// Floor mass (kg).
            mf: 412.0,
            /// Neck stiffness (N/m).
            kh: 97_000.0,
            /// Neck damping (N s/m).
            ch: 610.0,
            /// Cushion stiffness (N/m).
            kb: 71_300.0,
            /// Cushion damping (N s/m).
            cb: 1_180.0,
            /// Seat suspension stiffness (N/m).
            kseat: 27_400.0,
            /// Seat suspension damping (N s/m).
            cseat: 905.0,
            /// Front mount stiffness (N/m).
            k1: 388_000.0,
            /// Front mount damping (N s/m).
            c1: 3_300.0,
            /// Rear mount stiffness (N/m).
            k2: 251_000.0,
            /// Rear mount damping (N s/m).
            c2: 2_050.0,
        }
        dofs {
            /// Head (m).
            head: mass(mh),
            /// Body (m).
            body: mass(mb),
            /// Seat (m).
            seat: mass(msd),
            /// Floor (m).
            floor: mass(mf),
        }
        inputs {
            /// Road under the front mount (m).
            w1: displacement,
            /// Road under the rear mount (m).
            w2: displacement,
        }
        elements {
            spring_damper(kh, ch) between head, body;
            spring_damper(kb, cb) between body, seat;
            mount: spring_damper(kseat, cseat) between seat, floor;
            spring_damper(k1, c1) between floor, w1;
            spring_damper(k2, c2) between floor, w2;
        }
        outputs {
            /// Head acceleration (m/s^2).
            head_acc: acc(head),
            /// Seat travel (m).
            travel: deflection(mount),
        }
    }
}

impl SeatModel for CabSeat {
    const SEAT: [&'static str; 2] = ["kseat", "cseat"];
    const OBJECTIVE: &'static str = "head_acc";
    const TRAVEL: &'static str = "travel";
    fn seat(&self) -> [f64; 2] {
        [self.kseat, self.cseat]
    }
    fn with_seat(&self, [kseat, cseat]: [f64; 2]) -> Self {
        Self {
            kseat,
            cseat,
            ..*self
        }
    }
}

fn physical() -> VehicleCrew {
    VehicleCrew::DEFAULT.with_suspension_values_swapped()
}

fn cab_road() -> RoadInput {
    RoadInput::iso8608(Iso8608::D, 15.0)
        .wheel_at("w1", 0.0)
        .wheel_at("w2", 0.21 * 15.0)
}

/// Central differences of `a_w` and the travel in `(ln k, ln c)` at `seat`,
/// by Richardson extrapolation of two steps (error `O(h^4)`).
fn differences<M: SeatModel>(problem: &SeatProblem<M>, seat: [f64; 2]) -> [[f64; 2]; 2] {
    let mut out = [[0.0; 2]; 2];
    for i in 0..2 {
        let at = |h: f64| {
            let mut plus = seat;
            let mut minus = seat;
            plus[i] *= h.exp();
            minus[i] *= (-h).exp();
            let (a, b) = (
                problem.values(plus).unwrap(),
                problem.values(minus).unwrap(),
            );
            [(a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h)]
        };
        let (coarse, fine) = (at(2e-3), at(1e-3));
        for o in 0..2 {
            out[o][i] = (4.0 * fine[o] - coarse[o]) / 3.0;
        }
    }
    out
}

fn assert_gradient<M: SeatModel>(problem: &SeatProblem<M>, seat: [f64; 2]) {
    let p = problem.evaluate(seat).unwrap();
    let d = differences(problem, seat);
    for (exact, numeric, what) in [
        (p.head_gradient, d[0], "a_w"),
        (p.travel_gradient, d[1], "travel"),
    ] {
        let scale = exact[0].hypot(exact[1]);
        for i in 0..2 {
            let error = (exact[i] - numeric[i]).abs() / scale;
            assert!(
                error < 1e-6,
                "{what} d/d ln p{i} at {seat:?}: exact {} vs differences {} (relative {error:e})",
                exact[i],
                numeric[i]
            );
        }
    }
}

#[test]
fn gradients_match_central_differences() {
    let vehicle = physical();
    let road = vehicle_road(&vehicle, Iso8608::C, PAPER_SPEED);
    let problem = SeatProblem::new(&vehicle, &road, &SeatLimits::default()).unwrap();
    assert_gradient(&problem, vehicle.seat());
    assert_gradient(&problem, [61_000.0, 1_750.0]);
    let printed = SeatProblem::new(&VehicleCrew::DEFAULT, &road, &SeatLimits::default()).unwrap();
    assert_gradient(&printed, [9_000.0, 450.0]);

    let seat = CrewSeat::DEFAULT;
    let floor =
        SeatProblem::new(&seat, &floor_road(Iso8608::D, 5.0), &SeatLimits::default()).unwrap();
    assert_gradient(&floor, seat.seat());
    assert_gradient(&floor, [8_000.0, 120.0]);

    let cab = CabSeat::DEFAULT;
    let cab_problem = SeatProblem::new(&cab, &cab_road(), &SeatLimits::default()).unwrap();
    assert_gradient(&cab_problem, cab.seat());
    assert_gradient(&cab_problem, [150_000.0, 60.0]);
}

/// The fixed rules integrate what `ride_rms` integrates: the fine one to
/// 1e-9, the optimisation's to 1e-7 (its largest error on these cases is
/// 8.6e-8, the travel on the printed reading, class D at 40 km/h).
#[test]
fn nodes_agree_with_ride_rms() {
    let vehicle = physical();
    let cases: Vec<(VehicleCrew, RoadInput)> = vec![
        (vehicle, vehicle_road(&vehicle, Iso8608::C, PAPER_SPEED)),
        (vehicle, vehicle_road(&vehicle, Iso8608::E, 20.0 / 3.6)),
        (
            VehicleCrew::DEFAULT,
            vehicle_road(&VehicleCrew::DEFAULT, Iso8608::D, PAPER_SPEED),
        ),
        (
            vehicle.with_seat([5_000.0, 780.0]),
            vehicle_road(&vehicle, Iso8608::E, PAPER_SPEED),
        ),
    ];
    for (model, road) in &cases {
        for (output, weighting) in [("head_acc", Some(Weighting::Wk)), ("seat_travel", None)] {
            let rms = ride_rms(model, road, output, weighting).unwrap();
            for (rule, tolerance) in [(Quadrature::FINE, 1e-9), (Quadrature::DEFAULT, 1e-7)] {
                let nodes = ride_nodes(model, road, weighting, &rule).unwrap();
                let j = spectral_gradient(model, output, &nodes, &[])
                    .unwrap()
                    .value();
                let error = (j / (rms * rms) - 1.0).abs();
                assert!(
                    error < tolerance,
                    "{output} on {road:?}, {rule:?}: J {j} vs ride_rms^2 {} ({error:e})",
                    rms * rms
                );
            }
        }
    }
    let cab = CabSeat::DEFAULT;
    let nodes = ride_nodes(&cab, &cab_road(), Some(Weighting::Wk), &Quadrature::FINE).unwrap();
    let j = spectral_gradient(&cab, "head_acc", &nodes, &[])
        .unwrap()
        .value();
    let rms = ride_rms(&cab, &cab_road(), "head_acc", Some(Weighting::Wk)).unwrap();
    assert!((j / (rms * rms) - 1.0).abs() < 1e-9);
}

/// The optimum, its KKT conditions, a grid that agrees and Nelder-Mead runs
/// that land on it.
fn assert_optimum<M: SeatModel>(problem: &SeatProblem<M>, n_grid: usize, starts: &[[f64; 2]]) {
    let opt = optimise(problem, problem.model().seat()).unwrap();
    let after = opt.after;
    assert!(after.head_aw < opt.before.head_aw);
    assert!(after.travel_rms <= problem.limits().travel_rms * (1.0 + 1e-9));
    // KKT: stationary, or the gradient balanced by non-negative multipliers of the active constraints
    let kkt = opt.kkt_residual(problem);
    assert!(
        kkt < 1e-6,
        "KKT residual {kkt:e}, active {:?}, {opt:?}",
        opt.active(problem)
    );

    let points = grid(problem, n_grid).unwrap();
    let feasible = points
        .iter()
        .filter(|p| p.travel_rms <= problem.limits().travel_rms);
    let best = feasible
        .min_by(|a, b| a.head_aw.total_cmp(&b.head_aw))
        .expect("a feasible grid point");
    assert!(
        best.head_aw >= after.head_aw * (1.0 - 1e-9),
        "grid point {best:?} beats the optimum {after:?}"
    );
    let limits = problem.limits();
    let spacing = [
        (limits.stiffness.1 / limits.stiffness.0).ln() / (n_grid - 1) as f64,
        (limits.damping.1 / limits.damping.0).ln() / (n_grid - 1) as f64,
    ];
    // a feasible grid point next to an active constraint can be one spacing
    // off it across and one along it: two spacings
    for ((b, a), h) in best.seat.iter().zip(after.seat).zip(spacing) {
        let distance = (b / a).ln().abs();
        assert!(
            distance <= 2.0 * h * (1.0 + 1e-9),
            "grid's best {best:?} is {distance} (> {h}) in ln from the optimum {after:?}"
        );
    }

    for start in starts {
        let found = nelder_mead(problem, *start, 100.0).unwrap();
        for i in 0..2 {
            let error = (found[i] / after.seat[i] - 1.0).abs();
            assert!(
                error < 1e-4,
                "Nelder-Mead from {start:?} landed on {found:?}, the optimum is {:?}",
                after.seat
            );
        }
    }
}

const STARTS: [[f64; 2]; 3] = [[150_000.0, 8_000.0], [7_000.0, 90.0], [40_000.0, 15_000.0]];

#[test]
fn crew_seat_optimum_is_one() {
    let seat = CrewSeat::DEFAULT;
    let problem =
        SeatProblem::new(&seat, &floor_road(Iso8608::D, 5.0), &SeatLimits::default()).unwrap();
    let (n, starts) = checks(11, 1);
    assert_optimum(&problem, n, starts);
}

/// The grid and the derivative-free starts of a check: the full 41 x 41 grid
/// and every start when optimised (`cargo test --release`); unoptimised, a
/// coarser grid and `debug_starts` of them, so that `cargo test` stays within
/// a minute (the 2-DoF seat still runs Nelder-Mead there, the 9-DoF models
/// check the grid only).
fn checks(debug_grid: usize, debug_starts: usize) -> (usize, &'static [[f64; 2]]) {
    if cfg!(debug_assertions) {
        (debug_grid, &STARTS[..debug_starts])
    } else {
        (41, &STARTS[..])
    }
}

#[test]
fn vehicle_seat_optimum_is_one() {
    let vehicle = physical();
    let road = vehicle_road(&vehicle, Iso8608::E, PAPER_SPEED);
    let problem = SeatProblem::new(&vehicle, &road, &SeatLimits::default()).unwrap();
    let (n, starts) = checks(9, 0);
    assert_optimum(&problem, n, starts);
}

#[test]
fn cab_seat_optimum_is_one() {
    let cab = CabSeat::DEFAULT;
    let problem = SeatProblem::new(&cab, &cab_road(), &SeatLimits::default()).unwrap();
    let (n, starts) = checks(9, 0);
    assert_optimum(&problem, n, starts);
}

#[test]
fn bad_limits_and_roads_are_errors() {
    let vehicle = physical();
    let road = vehicle_road(&vehicle, Iso8608::C, PAPER_SPEED);
    for limits in [
        SeatLimits {
            travel_rms: 0.0,
            ..SeatLimits::default()
        },
        SeatLimits {
            travel_rms: f64::NAN,
            ..SeatLimits::default()
        },
        SeatLimits {
            stiffness: (2e5, 5e3),
            ..SeatLimits::default()
        },
        SeatLimits {
            damping: (-1.0, 10.0),
            ..SeatLimits::default()
        },
    ] {
        assert!(matches!(
            SeatProblem::new(&vehicle, &road, &limits),
            Err(SeatError::Limits(_))
        ));
    }
    let wrong_wheel = RoadInput::iso8608(Iso8608::C, 10.0).wheel_at("w", 0.0);
    assert!(matches!(
        SeatProblem::new(&vehicle, &wrong_wheel, &SeatLimits::default()),
        Err(SeatError::Model(lumped::Error::UnknownName { .. }))
    ));
    let problem = SeatProblem::new(&vehicle, &road, &SeatLimits::default()).unwrap();
    for seat in [[-1.0, 200.0], [f64::NAN, 200.0]] {
        assert!(matches!(
            problem.evaluate(seat),
            Err(SeatError::Model(lumped::Error::InvalidArgument {
                name: "seat",
                ..
            }))
        ));
    }
    // a limit no seat inside the bounds can meet
    let tight = SeatLimits::from_stroke(1e-4);
    assert!(matches!(
        optimise_seat(&vehicle, &road, &tight),
        Err(SeatError::Solver(_))
    ));
}
