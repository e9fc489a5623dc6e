//! The seat optimisation on the 9-DoF vehicle with `lumped::design`: the
//! seat's `k5`, `c5` that minimise the occupant's Wk-weighted head `a_w`
//! (the paper's measure) on an ISO 8608 road, with the r.m.s. seat travel at
//! most a third of the assumed +-50 mm stroke (3 sigma inside it), within
//! `k5` in 5-200 kN/m and `c5` in 50-20 000 N s/m; optionally with the
//! static sag under the crew's weight bounded. Reported with the seat
//! surface's a_w and its ISO 2631-1 verdicts.

use lumped::comfort::{Weighting, ride_rms};
use lumped::design::{Optimum, Problem, RideRms, StaticDeflection};
use lumped::models::VehicleCrew;
use lumped::road::Iso8608;
use lumped::{Result, SecondOrderModel};

use crate::{HALF_STROKE, health, reaction, road, table, title};

/// The two readings of Table 3: suspension values interchanged (physical)
/// and as printed.
pub fn physical() -> VehicleCrew {
    VehicleCrew::DEFAULT.with_suspension_values_swapped()
}

/// The optimal seat of `model` on `class` at `speed` (m/s), the sag under
/// gravity at most `sag` (m) if given.
pub fn optimise(
    model: &VehicleCrew,
    class: Iso8608,
    speed: f64,
    sag: Option<f64>,
) -> Result<Optimum<VehicleCrew>> {
    let r = road(class, speed, model.l1 + model.l2);
    let mut problem = Problem::new(*model)
        .vary("k5", 5.0e3, 2.0e5)
        .vary("c5", 50.0, 2.0e4)
        .minimise(RideRms::new(&r, "head_acc").weighted(Weighting::Wk))
        .subject_to(RideRms::new(&r, "seat_travel").at_most(HALF_STROKE / 3.0));
    if let Some(limit) = sag {
        problem = problem.subject_to(StaticDeflection::under_gravity("seat_travel").at_most(limit));
    }
    problem.solve()
}

/// The static sag of the seat under the crew's weight (m, positive down).
pub fn sag(model: &VehicleCrew) -> Result<f64> {
    Ok(-StaticDeflection::under_gravity("seat_travel").deflection(model)?)
}

/// Seat-surface a_w (Wk) of `model` on `class` at `speed`.
fn seat_aw(model: &VehicleCrew, class: Iso8608, speed: f64) -> Result<f64> {
    ride_rms(
        model,
        &road(class, speed, model.l1 + model.l2),
        "seat_acc",
        Some(Weighting::Wk),
    )
}

fn describe(o: &Optimum<VehicleCrew>) -> String {
    let d = o.decided_by();
    if d.is_empty() {
        "the objective alone".into()
    } else {
        d.join(" and ")
    }
}

/// `model` with its occupant's four body masses scaled to `mass` (kg).
fn with_body_mass(model: &VehicleCrew, mass: f64) -> VehicleCrew {
    let s = mass / (5.31 + 28.49 + 8.62 + 12.78); // Table 2's 55.2 kg
    VehicleCrew {
        m1: model.m1 * s,
        m2: model.m2 * s,
        m3: model.m3 * s,
        m4: model.m4 * s,
        ..*model
    }
}

pub fn print(class_c: &Optimum<VehicleCrew>) -> Result<()> {
    title("Seat optimisation: class C at 40 km/h, both readings of Table 3");
    let speed = crate::SPEED;
    for (label, model) in [("physical", physical()), ("printed", VehicleCrew::DEFAULT)] {
        let o = if label == "physical" {
            class_c.clone()
        } else {
            optimise(&model, Iso8608::C, speed, None)?
        };
        let tuned = o.model();
        println!(
            "  {label}: k5 = {:.1} N/m, c5 = {:.2} N s/m; head a_w {:.4} -> {:.4} m/s^2; seat a_w {:.4} -> {:.4} m/s^2; travel {:.2} mm; decided by {}; KKT residual {:.1e}, {} evaluations; static sag {:.0} -> {:.0} mm",
            o.value("k5")?,
            o.value("c5")?,
            o.start_objective(),
            o.objective(),
            seat_aw(&model, Iso8608::C, speed)?,
            seat_aw(tuned, Iso8608::C, speed)?,
            1e3 * o.constraints()[0].value,
            describe(&o),
            o.kkt_residual(),
            o.evaluations(),
            1e3 * sag(&model)?,
            1e3 * sag(tuned)?,
        );
    }
    let m = physical();
    let crew = m.m1 + m.m2 + m.m3 + m.m4 + m.m5;
    println!(
        "  the sag is the crew's {crew:.1} kg weight on k5 ({:.0} mm at 5 kN/m): more than the whole assumed +-{:.0} mm stroke, so the soft optimum needs a ride-height adjustment or a bound:",
        1e3 * crew * lumped::design::STANDARD_GRAVITY / 5e3,
        1e3 * HALF_STROKE
    );
    let mut rows = Vec::new();
    for limit in [0.10, 0.05, 0.03] {
        let o = optimise(&m, Iso8608::C, speed, Some(limit))?;
        rows.push(vec![
            format!("{:.0}", 1e3 * limit),
            format!("{:.0}", o.value("k5")?),
            format!("{:.1}", o.value("c5")?),
            format!("{:.4}", o.objective()),
            format!("{:.4}", seat_aw(o.model(), Iso8608::C, speed)?),
            describe(&o),
        ]);
    }
    table(
        &[
            "sag <= (mm)",
            "k5 (N/m)",
            "c5 (N s/m)",
            "head a_w",
            "seat a_w",
            "decided by",
        ],
        &rows,
    );

    title(
        "Seat optimisation on classes C, D, E at 20 and 40 km/h: before and after (physical reading)",
    );
    let mut rows = Vec::new();
    for (class, kmh) in [
        (Iso8608::C, 20.0),
        (Iso8608::C, 40.0),
        (Iso8608::D, 20.0),
        (Iso8608::D, 40.0),
        (Iso8608::E, 20.0),
        (Iso8608::E, 40.0),
    ] {
        let v = kmh / 3.6;
        let o = optimise(&m, class, v, None)?;
        for (label, model) in [("before", m), ("after", *o.model())] {
            let aw = seat_aw(&model, class, v)?;
            let vdv = lumped::comfort::DailyExposure::estimated_vdv(aw, 8.0 * 3600.0)?;
            rows.push(vec![
                format!("{class:?} {kmh} {label}"),
                format!("{:.0}", model.k5),
                format!("{:.1}", model.c5),
                format!("{aw:.3}"),
                format!("{vdv:.2}"),
                reaction(aw)?,
                health(aw)?.zone().to_string(),
                if label == "after" {
                    describe(&o)
                } else {
                    String::new()
                },
            ]);
        }
    }
    table(
        &[
            "road, km/h",
            "k5",
            "c5",
            "seat a_w",
            "VDV 8 h est.",
            "comfort (Annex C)",
            "health, 8 h (Annex B)",
            "decided by",
        ],
        &rows,
    );

    title("Occupant-mass sweep, physical reading, class D at 40 km/h");
    let mut rows = Vec::new();
    for mass in (0..=12).map(|i| 45.0 + 5.0 * f64::from(i)) {
        let crew = with_body_mass(&m, mass);
        let o = optimise(&crew, Iso8608::D, speed, None)?;
        rows.push(vec![
            format!("{mass:.0}"),
            format!("{:.0}", o.value("k5")?),
            format!("{:.1}", o.value("c5")?),
            format!("{:.3}", o.start_objective()),
            format!("{:.3}", o.objective()),
            format!("{:.2}", 1e3 * o.constraints()[0].value),
            format!("{:.0}", 1e3 * sag(o.model())?),
            describe(&o),
        ]);
    }
    table(
        &[
            "body mass (kg)",
            "k5 (N/m)",
            "c5 (N s/m)",
            "head a_w before",
            "after",
            "travel (mm)",
            "sag (mm)",
            "decided by",
        ],
        &rows,
    );
    println!(
        "\n  the occupant-seat mode (the lowest whose kinetic energy is mostly in y1..y5): Table 3 seat {:.3} Hz, optimised {:.3} Hz",
        occupant_mode(&m)?,
        occupant_mode(class_c.model())?
    );
    Ok(())
}

/// The lowest undamped mode (Hz) with most of its kinetic energy in the
/// occupant and the seat, `y1..y5`.
pub fn occupant_mode(v: &VehicleCrew) -> Result<f64> {
    let modes = lumped::modal::undamped_of(v)?;
    let names = v.coordinate_names();
    let crew: Vec<usize> = (0..names.len())
        .filter(|&i| matches!(names[i], "y1" | "y2" | "y3" | "y4" | "y5"))
        .collect();
    let f = modes.frequencies_hz();
    (0..modes.len())
        .filter(|&j| {
            crew.iter()
                .map(|&i| modes.energy_share(i, j).unwrap_or(0.0))
                .sum::<f64>()
                > 0.5
        })
        .map(|j| f[j])
        .reduce(f64::min)
        .ok_or_else(|| lumped::Error::InvalidArgument {
            name: "model",
            reason: "no occupant mode".into(),
        })
}
