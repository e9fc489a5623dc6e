//! lumped::design on a model of its own (the 7-DoF truck of
//! examples/ride.rs): the optimum against scipy.optimize SLSQP
//! (tests/design_scipy.py, several starts, fixture
//! tests/fixtures/design_scipy.json), the KKT conditions against central
//! differences of the adaptive `ride_rms`, a criterion of the user's, and
//! the errors naming what is wrong.
#![deny(warnings, missing_docs)]
#![allow(clippy::float_cmp)] // values copied, not computed, are compared exactly

use lumped::comfort::{Weighting, ride_rms};
use lumped::design::{Criterion, DesignError, Evaluation, Optimum, Problem, RideRms, Side};
use lumped::road::{Iso8608, RoadInput};
use lumped::{Error, SecondOrderModel};

lumped::model! {
    /// A truck in pitch and bounce, with a cab on mounts, a seat and a driver.
    pub struct Truck {
        params {
            mb: 3000.0, jb: 4000.0, a: 1.3, b: 1.6, e: 1.0, mwf: 200.0, mwr: 250.0,
            kf: 1.2e5, cf: 8.0e3, kr: 1.5e5, cr: 9.0e3, ktf: 9.0e5, ctf: 500.0, ktr: 1.1e6, ctr: 600.0,
            mc: 400.0, kc: 6.0e4, cc: 3.0e3, ms: 25.0, ks: 2.0e4, cs: 600.0, md: 60.0, kd: 6.0e4, cd: 1.2e3,
        }
        dofs { y: mass(mb), theta: inertia(jb), yf: mass(mwf), yr: mass(mwr), zc: mass(mc), zs: mass(ms), zd: mass(md) }
        inputs { front: displacement, rear: displacement }
        elements {
            front_suspension: spring_damper(kf, cf) between y - a*theta, yf;
            rear_suspension: spring_damper(kr, cr) between y + b*theta, yr;
            spring_damper(ktf, ctf) between yf, front;
            spring_damper(ktr, ctr) between yr, rear;
            spring_damper(kc, cc) between zc, y - e*theta;
            seat: spring_damper(ks, cs) between zs, zc;
            spring_damper(kd, cd) between zd, zs;
        }
        outputs {
            seat_acc: acc(zs), driver_acc: acc(zd), seat_travel: deflection(seat),
            front_travel: deflection(front_suspension), rear_travel: deflection(rear_suspension),
        }
    }
}

fn road() -> RoadInput {
    RoadInput::iso8608(Iso8608::D, 12.0)
        .wheel_at("front", 0.0)
        .wheel_at("rear", 2.9)
}

fn fixture() -> serde_json::Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/design_scipy.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn comfort() -> RideRms {
    RideRms::new(&road(), "seat_acc").weighted(Weighting::Wk)
}

fn travel(limit: f64) -> RideRms {
    RideRms::new(&road(), "seat_travel").at_most(limit)
}

/// The problem of tests/design_scipy.py.
fn seat_and_cab() -> Problem<Truck> {
    Problem::new(Truck::DEFAULT)
        .vary("ks", 5_000.0, 150_000.0)
        .vary("cs", 100.0, 10_000.0)
        .vary("cc", 500.0, 20_000.0)
        .minimise(comfort())
        .subject_to(travel(0.008))
}

fn relative(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

fn design_error(e: Error) -> DesignError {
    match e {
        Error::Design(d) => d,
        other => panic!("expected Error::Design, got {other:?}"),
    }
}

#[test]
fn optimum_agrees_with_scipy_slsqp() {
    let f = fixture();
    let o = seat_and_cab().solve().unwrap();
    for name in ["ks", "cs", "cc"] {
        let want = f["values"][name].as_f64().unwrap();
        let got = o.value(name).unwrap();
        assert!(
            relative(got, want) < 1e-6,
            "{name}: {got} against scipy {want}"
        );
    }
    let want = f["objective"].as_f64().unwrap();
    assert!(
        relative(o.objective(), want) < 1e-7,
        "{} {want}",
        o.objective()
    );
    assert!(relative(o.start_objective(), f["start_objective"].as_f64().unwrap()) < 1e-6);
    // ks on its lower bound, cs and cc inside, the travel limit active
    let active: Vec<(&str, Side)> = o
        .active_bounds()
        .map(|b| (b.parameter.as_str(), b.active.unwrap()))
        .collect();
    assert_eq!(active, [("ks", Side::Lower)]);
    let c = &o.constraints()[0];
    assert_eq!(c.name, "ride_rms(seat_travel)");
    assert!(c.active);
    assert!(relative(c.value, 0.008) < 1e-9, "{}", c.value);
    // multipliers in the user's units: (m/s^2) per m of travel, per N/m of ks
    let mt = f["multipliers"]["travel"].as_f64().unwrap();
    assert!(relative(c.multiplier, mt) < 1e-5, "{} {mt}", c.multiplier);
    let mk = f["multipliers"]["ks lower"].as_f64().unwrap();
    assert!(
        relative(o.bounds()[0].multiplier, mk) < 1e-4,
        "{} {mk}",
        o.bounds()[0].multiplier
    );
    assert!(o.kkt_residual() <= 1e-9, "{}", o.kkt_residual());
    assert!(o.quadrature_error() <= 1e-6, "{}", o.quadrature_error());
    assert!(o.evaluations() < 40, "{}", o.evaluations());
    // the model is the optimal one
    assert_eq!(o.model().cs, o.value("cs").unwrap());
    assert_eq!(o.model().kd, Truck::DEFAULT.kd);
    println!(
        "ks {} cs {} cc {} a_w {} ({} iterations, {} evaluations, KKT {:e}, rule vs ride_rms {:e})",
        o.value("ks").unwrap(),
        o.value("cs").unwrap(),
        o.value("cc").unwrap(),
        o.objective(),
        o.iterations(),
        o.evaluations(),
        o.kkt_residual(),
        o.quadrature_error()
    );
}

/// `∂a_w/∂p_j + μ ∂σ/∂p_j - ν_j = 0` with the reported multipliers, the
/// derivatives by central differences of the adaptive `ride_rms`.
fn check_kkt(o: &Optimum<Truck>, names: &[&str], tolerance: f64) {
    let road = road();
    let m = o.model();
    let mu: f64 = o.active_constraints().map(|c| c.multiplier).sum();
    for (j, name) in names.iter().enumerate() {
        let p = m.parameter(name).unwrap();
        let h = p * 1e-4;
        let diff = |out: &str, w: Option<Weighting>| {
            let up = ride_rms(&m.with_parameter(name, p + h).unwrap(), &road, out, w).unwrap();
            let down = ride_rms(&m.with_parameter(name, p - h).unwrap(), &road, out, w).unwrap();
            (up - down) / (2.0 * h)
        };
        let da = diff("seat_acc", Some(Weighting::Wk));
        let dt = diff("seat_travel", None);
        let b = &o.bounds()[j];
        let nu = match b.active {
            Some(Side::Lower) => b.multiplier,
            Some(Side::Upper) => -b.multiplier,
            None => 0.0,
        };
        let stationarity = da + mu * dt - nu;
        // per unit of ln p, relative to the objective
        assert!(
            (stationarity * p).abs() <= tolerance * o.objective(),
            "{name}: da {da:e} + mu {mu:e} dt {dt:e} - nu {nu:e} = {stationarity:e}"
        );
        if b.active.is_some() {
            // the objective falls if the bound moves outward
            assert!(b.multiplier > 0.0);
        }
    }
}

#[test]
fn kkt_conditions_hold_by_finite_differences() {
    let o = seat_and_cab().solve().unwrap();
    check_kkt(&o, &["ks", "cs", "cc"], 1e-4);
}

#[test]
fn interior_optimum_without_constraints() {
    // four parameters, no constraint: a stationary point inside the bounds
    let o = Problem::new(Truck::DEFAULT)
        .vary("cs", 100.0, 10_000.0)
        .vary("cc", 500.0, 20_000.0)
        .vary("kd", 2.0e4, 2.0e5)
        .vary("cd", 100.0, 5_000.0)
        .minimise(comfort())
        .solve()
        .unwrap();
    assert!(o.kkt_residual() <= 1e-9);
    assert!(o.constraints().is_empty());
    assert!(o.objective() < o.start_objective());
    println!(
        "{:?}, a_w {}",
        o.values().collect::<Vec<_>>(),
        o.objective()
    );
    check_kkt(&o, &["cs", "cc", "kd", "cd"], 1e-4);
}

/// A stiffness floor as a criterion of the user's: `1/ks <= 1/k_min`.
struct Compliance {
    limit: f64,
}

impl<M: SecondOrderModel> Criterion<M> for Compliance {
    fn name(&self) -> String {
        "seat compliance".to_owned()
    }
    fn limit(&self) -> Option<f64> {
        Some(self.limit)
    }
    fn evaluate(&mut self, model: &M, parameters: &[&str]) -> lumped::Result<Evaluation> {
        let k = model.parameter("ks")?;
        let gradient = parameters
            .iter()
            .map(|p| if *p == "ks" { -1.0 / (k * k) } else { 0.0 })
            .collect();
        Ok(Evaluation {
            value: 1.0 / k,
            gradient,
        })
    }
}

#[test]
fn criteria_of_the_users_constrain_the_design() {
    let o = Problem::new(Truck::DEFAULT)
        .vary("ks", 5_000.0, 150_000.0)
        .vary("cs", 100.0, 10_000.0)
        .minimise(comfort())
        .subject_to(travel(0.010))
        .subject_to(Compliance {
            limit: 1.0 / 8_000.0,
        })
        .solve()
        .unwrap();
    // the floor decides ks instead of its bound
    assert!(
        relative(o.value("ks").unwrap(), 8_000.0) < 1e-9,
        "{}",
        o.value("ks").unwrap()
    );
    assert_eq!(o.active_bounds().count(), 0);
    let names: Vec<&str> = o.active_constraints().map(|c| c.name.as_str()).collect();
    assert!(names.contains(&"seat compliance"), "{names:?}");
    assert!(o.kkt_residual() <= 1e-9);
}

#[test]
fn an_infeasible_limit_names_the_constraint_and_its_best_value() {
    let err = Problem::new(Truck::DEFAULT)
        .vary("ks", 5_000.0, 150_000.0)
        .vary("cs", 100.0, 10_000.0)
        .minimise(comfort())
        .subject_to(travel(1e-4))
        .solve()
        .unwrap_err();
    match design_error(err) {
        DesignError::Infeasible {
            constraint,
            limit,
            best,
        } => {
            assert_eq!(constraint, "ride_rms(seat_travel)");
            assert_eq!(limit, 1e-4);
            // the stiffest, most damped seat travels least
            let stiff = Truck {
                ks: 150_000.0,
                cs: 10_000.0,
                ..Truck::DEFAULT
            };
            let least = ride_rms(&stiff, &road(), "seat_travel", None).unwrap();
            assert!(
                best > 1e-4 && relative(best, least) < 1e-6,
                "{best} {least}"
            );
        }
        other => panic!("expected Infeasible, got {other:?}"),
    }
}

#[test]
fn bad_requests_are_typed_errors() {
    let base = || Problem::new(Truck::DEFAULT).minimise(comfort());
    // unknown parameter: the model's error, listing the known names
    match base().vary("kz", 1.0, 2.0).solve().unwrap_err() {
        Error::UnknownName { kind, name, known } => {
            assert_eq!((kind, name.as_str()), ("parameter", "kz"));
            assert_eq!(known.len(), Truck::PARAMETERS.len());
        }
        other => panic!("{other:?}"),
    }
    // unknown output
    let err = Problem::new(Truck::DEFAULT)
        .vary("ks", 5e3, 1e5)
        .minimise(RideRms::new(&road(), "head_acc"))
        .solve()
        .unwrap_err();
    assert!(
        matches!(&err, Error::UnknownName { kind: "output", name, .. } if name == "head_acc"),
        "{err:?}"
    );
    // inverted and non-positive bounds
    for (lo, hi) in [(1e5, 5e3), (0.0, 1e5), (-1.0, 1e5), (5e3, f64::INFINITY)] {
        assert_eq!(
            design_error(base().vary("ks", lo, hi).solve().unwrap_err()),
            DesignError::Bounds {
                parameter: "ks".into(),
                lower: lo,
                upper: hi
            }
        );
    }
    // the default outside its bounds
    assert_eq!(
        design_error(base().vary("ks", 3e4, 1e5).solve().unwrap_err()),
        DesignError::StartOutsideBounds {
            parameter: "ks".into(),
            value: 2e4,
            lower: 3e4,
            upper: 1e5
        }
    );
    // a non-positive limit, a constraint without one
    for limit in [0.0, -0.01, f64::NAN] {
        match design_error(
            base()
                .vary("ks", 5e3, 1e5)
                .subject_to(travel(limit))
                .solve()
                .unwrap_err(),
        ) {
            DesignError::Limit {
                constraint,
                limit: l,
            } => {
                assert_eq!(constraint, "ride_rms(seat_travel)");
                assert!(l == limit || (l.is_nan() && limit.is_nan()));
            }
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(
        design_error(
            base()
                .vary("ks", 5e3, 1e5)
                .subject_to(RideRms::new(&road(), "seat_travel"))
                .solve()
                .unwrap_err()
        ),
        DesignError::NoLimit {
            constraint: "ride_rms(seat_travel)".into()
        }
    );
    // nothing to minimise, nothing to vary, twice the same parameter
    assert_eq!(
        design_error(
            Problem::new(Truck::DEFAULT)
                .vary("ks", 5e3, 1e5)
                .solve()
                .unwrap_err()
        ),
        DesignError::NoObjective
    );
    assert_eq!(
        design_error(base().solve().unwrap_err()),
        DesignError::NothingToVary
    );
    assert_eq!(
        design_error(
            base()
                .vary("ks", 5e3, 1e5)
                .vary("ks", 5e3, 1e5)
                .solve()
                .unwrap_err()
        ),
        DesignError::DuplicateParameter {
            parameter: "ks".into()
        }
    );
    // a constraint passed as the objective
    assert_eq!(
        design_error(
            Problem::new(Truck::DEFAULT)
                .vary("ks", 5e3, 1e5)
                .minimise(travel(0.01))
                .solve()
                .unwrap_err()
        ),
        DesignError::ObjectiveWithLimit {
            objective: "ride_rms(seat_travel)".into()
        }
    );
    // the optimum names what was not varied
    let o = base().vary("cs", 100.0, 1e4).solve().unwrap();
    assert!(matches!(
        o.value("ks"),
        Err(Error::UnknownName {
            kind: "varied parameter",
            ..
        })
    ));
}

#[test]
fn ten_parameters_and_three_constraints() {
    let names = ["kf", "cf", "kr", "cr", "kc", "cc", "ks", "cs", "kd", "cd"];
    let mut problem = Problem::new(Truck::DEFAULT);
    for name in names {
        let v = Truck::DEFAULT.parameter(name).unwrap();
        problem = problem.vary(name, v / 4.0, v * 4.0);
    }
    let road = road();
    let o = problem
        .minimise(RideRms::new(&road, "driver_acc").weighted(Weighting::Wk))
        .subject_to(travel(0.008))
        .subject_to(RideRms::new(&road, "front_travel").at_most(0.012))
        .subject_to(RideRms::new(&road, "rear_travel").at_most(0.012))
        .solve()
        .unwrap();
    println!(
        "{:?}\na_w {} -> {}, {} iterations, {} evaluations, KKT {:e}\n{:?}",
        o.values().collect::<Vec<_>>(),
        o.start_objective(),
        o.objective(),
        o.iterations(),
        o.evaluations(),
        o.kkt_residual(),
        o.constraints()
    );
    assert!(o.kkt_residual() <= 1e-9);
    // a_w of the driver 1.185 -> 0.282 m/s^2: both suspension travels at
    // their limits, the seat's inside its own
    assert!(
        relative(o.objective(), 0.282_382_45) < 1e-6,
        "{}",
        o.objective()
    );
    let active: Vec<&str> = o.active_constraints().map(|c| c.name.as_str()).collect();
    assert_eq!(active, ["ride_rms(front_travel)", "ride_rms(rear_travel)"]);
    assert!(o.evaluations() < 60, "{}", o.evaluations());
    for c in o.constraints() {
        assert!(c.value <= c.limit * (1.0 + 1e-9), "{c:?}");
    }
    // the driver's acceleration against central differences
    let m = o.model();
    let mu: Vec<(String, f64)> = o
        .active_constraints()
        .map(|c| (c.name.clone(), c.multiplier))
        .collect();
    for (j, name) in names.iter().enumerate() {
        let p = m.parameter(name).unwrap();
        let h = p * 1e-4;
        let diff = |out: &str, w: Option<Weighting>| {
            let up = ride_rms(&m.with_parameter(name, p + h).unwrap(), &road, out, w).unwrap();
            let down = ride_rms(&m.with_parameter(name, p - h).unwrap(), &road, out, w).unwrap();
            (up - down) / (2.0 * h)
        };
        let mut s = diff("driver_acc", Some(Weighting::Wk));
        for (c, m) in &mu {
            let out = c.trim_start_matches("ride_rms(").trim_end_matches(')');
            s += m * diff(out, None);
        }
        let b = &o.bounds()[j];
        s -= match b.active {
            Some(Side::Lower) => b.multiplier,
            Some(Side::Upper) => -b.multiplier,
            None => 0.0,
        };
        assert!((s * p).abs() <= 1e-4 * o.objective(), "{name}: {s:e}");
    }
}
