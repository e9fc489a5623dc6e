//! Does the seat bottom out? The nine-DoF crew model with end-stops on the
//! seat mount (`VehicleCrewWithStops`: +-50 mm of stroke, an elastomer
//! buffer beyond), simulated exactly with `simulate::piecewise`, against the
//! same vehicle without stops: on the paper's bump and on ISO 8608 class C,
//! D and E roads at 20 and 40 km/h, for the Table 3 seat, the optimised
//! soft seat of `docs/comfort.md` and the active seats of
//! `docs/comfort.md` ("The controller on the full vehicle": the 2-DoF DLQR
//! and the 9-DoF LQG, digital at 0.5 ms, closed around
//! `ActiveVehicleCrewWithStops` by `simulate::piecewise_loop`).
//!
//! Printed per case: the Wk-weighted seat-surface acceleration's VDV, MTVV
//! (1 s linear running r.m.s.) and crest factor (ISO 2631-1), the peak seat
//! travel and the number of impacts. Then the assumed stroke and buffer
//! varied on the worst cases, and the seat optimisation again with the
//! stroke as a peak limit in the time domain (`design::PeakOutput`) against
//! the r.m.s. proxy. Drawn: the travel on the bump with the stroke band and
//! the impacts, `target/endstops/bump_travel.svg`.
//!
//! ```text
//! cargo run --release --example endstops
//! ```

use std::path::PathBuf;

use std::time::Instant;

use lumped::StateSpace;
use lumped::comfort::{Exposure, RunningRms, Weighting};
use lumped::design::{Criterion, Optimum, PeakOutput, Problem, RideRms};
use lumped::models::paper_comfort::{self as control, Design};
use lumped::models::{
    ActiveVehicleCrew, ActiveVehicleCrewWithStops, VehicleCrew, VehicleCrewWithStops, paper_bump,
};
use lumped::nalgebra::DMatrix;
use lumped::plot::{self, Band, Chart, Curve, Marker};
use lumped::road::{Iso8608, Profile, RoadInput};
use lumped::simulate::{self, ContactKind, PiecewiseResponse};

/// Sampling rate of every record (Hz).
const FS: f64 = 2000.0;
/// Length of the random-road records (s).
const ROAD_SECONDS: f64 = 60.0;
/// Length of the bump record (s).
const BUMP_SECONDS: f64 = 4.0;

/// The seat suspension of a design: `(name, k5, c5, controller)`.
const SEATS: [(&str, f64, f64, Design); 4] = [
    ("Table 3 seat", 18_000.0, 200.0, Design::Passive),
    // the seat optimisation's optimum for class C at 40 km/h (docs/comfort.md)
    ("optimised seat", 5_000.0, 302.4, Design::Passive),
    // the active seats of docs/comfort.md on the Table 3 seat
    ("DLQR (2-DoF), active", 18_000.0, 200.0, Design::SeatLqr),
    ("LQG (9-DoF), active", 18_000.0, 200.0, Design::VehicleLqg),
];

/// The assumptions varied one at a time: `(what, stroke, kstop, cstop)`.
const VARIANTS: [(&str, f64, f64, f64); 7] = [
    ("as assumed", 0.05, 2.0e5, 500.0),
    ("kstop 5e4", 0.05, 5.0e4, 500.0),
    ("kstop 1e6", 0.05, 1.0e6, 500.0),
    ("cstop 0", 0.05, 2.0e5, 0.0),
    ("cstop 2000", 0.05, 2.0e5, 2000.0),
    ("stroke 40 mm", 0.04, 2.0e5, 500.0),
    ("stroke 60 mm", 0.06, 2.0e5, 500.0),
];

/// The road inputs `[a1; a2]` of the paper's bump: the front wheel meets it
/// at t = 0, the rear one `(l1 + l2) / V` later.
fn bump_inputs(l: f64) -> lumped::Result<DMatrix<f64>> {
    let len = (BUMP_SECONDS * FS) as usize + 1;
    let times: Vec<f64> = (0..len).map(|k| k as f64 / FS).collect();
    let heights = paper_bump(l).event_displacements(&times)?;
    Ok(DMatrix::from_fn(2, len, |i, k| heights[i][k]))
}

/// `[a1; a2]` over a class-`class` profile at `kmh`, the rear wheel
/// `l / V` behind the front one (first-order shaped profile, 0.01 cycle/m
/// cut-off, one seed for every case).
fn road_inputs(class: Iso8608, kmh: f64, l: f64) -> lumped::Result<DMatrix<f64>> {
    let speed = kmh / 3.6;
    let len = (ROAD_SECONDS * FS) as usize + 1;
    let delay = (l / speed * FS).round() as usize;
    let z = Profile::shaped_samples(class, 0.01, speed / FS, len + delay, 7)?;
    Ok(DMatrix::from_fn(2, len, |i, k| {
        if i == 0 { z[k + delay] } else { z[k] }
    }))
}

/// What one run gives.
struct Row {
    vdv: f64,
    mtvv: f64,
    crest: f64,
    peak_travel: f64,
    impacts: usize,
}

fn row(r: &PiecewiseResponse, impacts: usize) -> lumped::Result<Row> {
    // ISO 2631-1 evaluates at the seat surface (the person-seat interface):
    // the seat acceleration y5'', Wk-weighted
    let weighted = Weighting::Wk.filter(r.output("seat_acc")?, FS)?;
    let e = Exposure::new(&weighted, FS)?;
    let peak_travel = r
        .output("seat_travel")?
        .iter()
        .fold(0.0_f64, |m, d| m.max(d.abs()));
    Ok(Row {
        vdv: e.vdv(),
        mtvv: e.mtvv(RunningRms::Linear),
        crest: e.crest_factor().unwrap_or(f64::NAN),
        peak_travel,
        impacts,
    })
}

/// The loop or the passive seat with and without stops, `(free, stopped)`.
fn simulate_seat(
    k5: f64,
    c5: f64,
    design: Design,
    stops: (f64, f64, f64),
    inputs: &DMatrix<f64>,
    controller: Option<&StateSpace>,
) -> lumped::Result<(PiecewiseResponse, PiecewiseResponse)> {
    let (stroke, kstop, cstop) = stops;
    let ts = 1.0 / FS;
    if design == Design::Passive {
        let base = VehicleCrewWithStops::DEFAULT.with_suspension_values_swapped();
        let stopped = VehicleCrewWithStops {
            k5,
            c5,
            stroke,
            kstop,
            cstop,
            ..base
        };
        let free = VehicleCrew {
            k5,
            c5,
            ..VehicleCrew::DEFAULT.with_suspension_values_swapped()
        };
        return Ok((
            simulate::piecewise(&free, ts, inputs)?,
            simulate::piecewise(&stopped, ts, inputs)?,
        ));
    }
    let free = ActiveVehicleCrew {
        k5,
        c5,
        ..control::vehicle()
    };
    let stopped = ActiveVehicleCrewWithStops {
        kf: free.kf,
        kr: free.kr,
        cf: free.cf,
        cr: free.cr,
        k5,
        c5,
        stroke,
        kstop,
        cstop,
        ..ActiveVehicleCrewWithStops::DEFAULT
    };
    let k = controller.ok_or_else(|| lumped::Error::InvalidArgument {
        name: "controller",
        reason: "an active seat needs its controller".to_owned(),
    })?;
    let (m, u) = (&[control::MEASURED], &[control::FORCE]);
    Ok((
        simulate::piecewise_loop(&free, ts, inputs, k, m, u)?,
        simulate::piecewise_loop(&stopped, ts, inputs, k, m, u)?,
    ))
}

/// The controller of an active seat on the Table 3 vehicle (`None` for passive).
fn seat_controller(design: Design, k5: f64, c5: f64) -> lumped::Result<Option<StateSpace>> {
    let vehicle = ActiveVehicleCrew {
        k5,
        c5,
        ..control::vehicle()
    };
    design.controller(&control::plant(&vehicle)?)
}

/// The random road of the seat optimisation at `kmh` (both wheels).
fn spectral_road(class: Iso8608, kmh: f64, l: f64) -> RoadInput {
    let speed = kmh / 3.6;
    RoadInput::iso8608(class, speed)
        .wheel_at("a1", 0.0)
        .wheel_at("a2", l)
}

fn describe(o: &Optimum<VehicleCrew>) -> lumped::Result<String> {
    let mut active: Vec<String> = o
        .active_constraints()
        .map(|c| format!("{} (multiplier {:.3e})", c.name, c.multiplier))
        .collect();
    active.extend(
        o.active_bounds()
            .map(|b| format!("{} on its bound", b.parameter)),
    );
    let values: Vec<String> = o
        .constraints()
        .iter()
        .map(|c| {
            format!(
                "{} = {:.2} mm (limit {:.2})",
                c.name,
                1e3 * c.value,
                1e3 * c.limit
            )
        })
        .collect();
    Ok(format!(
        "k5 = {:.0} N/m, c5 = {:.1} N s/m, seat a_w = {:.4} m/s^2, {}, active: {}; {} iterations, {} evaluations, KKT {:.1e}",
        o.value("k5")?,
        o.value("c5")?,
        o.objective(),
        values.join(", "),
        if active.is_empty() {
            "none".to_owned()
        } else {
            active.join(", ")
        },
        o.iterations(),
        o.evaluations(),
        o.kkt_residual()
    ))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let started = Instant::now();
    let base = VehicleCrewWithStops::DEFAULT.with_suspension_values_swapped();
    let l = base.l1 + base.l2;
    let assumed = (base.stroke, base.kstop, base.cstop);
    let mut cases: Vec<(String, DMatrix<f64>)> = vec![("paper's bump".to_owned(), bump_inputs(l)?)];
    for class in [Iso8608::C, Iso8608::D, Iso8608::E] {
        for kmh in [20.0, 40.0] {
            cases.push((
                format!("class {class:?}, {kmh} km/h"),
                road_inputs(class, kmh, l)?,
            ));
        }
    }
    println!(
        "Seat-surface Wk: VDV (m/s^1.75, over the record), MTVV (m/s^2), crest factor; \
         peak travel (mm) and impacts; stroke +-{:.0} mm, buffer {:.0} kN/m, {:.0} N s/m\n",
        1e3 * base.stroke,
        1e-3 * base.kstop,
        base.cstop
    );
    println!(
        "| seat | road | VDV free | VDV stops | MTVV free | MTVV stops | crest free | crest stops | travel free (mm) | travel stops (mm) | impacts | peak force stops (kN) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut bump_plot = None;
    for (seat, k5, c5, design) in SEATS {
        let controller = seat_controller(design, k5, c5)?;
        for (name, inputs) in &cases {
            let (without, with) =
                simulate_seat(k5, c5, design, assumed, inputs, controller.as_ref())?;
            let a = row(&without, 0)?;
            let b = row(&with, with.stops()[0].contacts)?;
            let force = if design == Design::Passive {
                "-".to_owned()
            } else {
                let u = with.input(control::FORCE)?;
                format!(
                    "{:.2}",
                    1e-3 * u.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
                )
            };
            println!(
                "| {seat} | {name} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {force} |",
                a.vdv,
                b.vdv,
                a.mtvv,
                b.mtvv,
                a.crest,
                b.crest,
                1e3 * a.peak_travel,
                1e3 * b.peak_travel,
                b.impacts
            );
            if bump_plot.is_none() && name == "paper's bump" {
                bump_plot = Some((without, with));
            }
        }
    }

    // the assumptions varied, one at a time, on the worst cases
    println!(
        "\nAssumptions varied one at a time (with stops): seat-surface VDV (m/s^1.75) / impacts\n"
    );
    let worst = ["paper's bump", "class D, 40 km/h", "class E, 40 km/h"];
    let mut header = "| seat | road |".to_owned();
    let mut rule = "|---|---|".to_owned();
    for (what, ..) in VARIANTS {
        header.push_str(&format!(" {what} |"));
        rule.push_str("---|");
    }
    header.push_str(" range VDV | range impacts |");
    rule.push_str("---|---|");
    println!("{header}\n{rule}");
    for (seat, k5, c5, design) in [SEATS[0], SEATS[1], SEATS[3]] {
        let controller = seat_controller(design, k5, c5)?;
        for (name, inputs) in cases.iter().filter(|(n, _)| worst.contains(&n.as_str())) {
            let mut line = format!("| {seat} | {name} |");
            let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
            let (mut ilo, mut ihi) = (usize::MAX, 0);
            for (_, stroke, kstop, cstop) in VARIANTS {
                let (_, with) = simulate_seat(
                    k5,
                    c5,
                    design,
                    (stroke, kstop, cstop),
                    inputs,
                    controller.as_ref(),
                )?;
                let impacts = with.stops()[0].contacts;
                let r = row(&with, impacts)?;
                line.push_str(&format!(" {:.2} / {} |", r.vdv, impacts));
                (lo, hi) = (lo.min(r.vdv), hi.max(r.vdv));
                (ilo, ihi) = (ilo.min(impacts), ihi.max(impacts));
            }
            println!("{line} {lo:.2}-{hi:.2} | {ilo}-{ihi} |");
        }
    }

    // the seat optimisation with the stroke as a peak in the time domain
    let free = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    let road_c = spectral_road(Iso8608::C, 40.0, l);
    let road_e = spectral_road(Iso8608::E, 40.0, l);
    let worst_record = road_inputs(Iso8608::E, 40.0, l)?;
    let stroke = base.stroke;
    let problem = |constraint: Box<dyn FnOnce(Problem<VehicleCrew>) -> Problem<VehicleCrew>>| {
        constraint(
            Problem::new(free)
                .vary("k5", 5.0e3, 2.0e5)
                .vary("c5", 50.0, 2.0e4)
                .minimise(RideRms::new(&road_c, "seat_acc").weighted(Weighting::Wk)),
        )
        .solve()
    };
    println!(
        "\nSeat optimisation: minimise the seat-surface Wk a_w on class C at 40 km/h over k5 in [5, 200] kN/m, c5 in [50, 20000] N s/m"
    );
    let rms_c = problem(Box::new(|p| {
        // its optimum is interior in c5 and flat: the default KKT tolerance
        // 1e-9 is reached only to 4e-9 after 200 iterations, 1e-7 in a few
        p.subject_to(RideRms::new(&road_c, "seat_travel").at_most(stroke / 3.0))
            .tolerance(1e-7)
    }))?;
    let rms_e = problem(Box::new(|p| {
        p.subject_to(RideRms::new(&road_e, "seat_travel").at_most(stroke / 3.0))
    }))?;
    let timed = Instant::now();
    let record = worst_record.clone();
    let peak = problem(Box::new(move |p| {
        p.subject_to(PeakOutput::new("seat_travel", 1.0 / FS, record).at_most(stroke))
            .tolerance(1e-5)
    }))?;
    let peak_seconds = timed.elapsed().as_secs_f64();
    let peak_of = PeakOutput::new("seat_travel", 1.0 / FS, worst_record.clone());
    println!(
        "\n| constraint | k5 (N/m) | c5 (N s/m) | seat a_w class C 40 (m/s^2) | peak travel class E 40, linear (mm) | impacts with stops: bump / D 40 / E 40 | VDV with stops: bump / D 40 / E 40 |"
    );
    println!("|---|---|---|---|---|---|---|");
    let pick = |n: &str| {
        cases
            .iter()
            .find(|(c, _)| c == n)
            .map(|(_, r)| r)
            .ok_or("a study road is missing")
    };
    for (label, o) in [
        ("r.m.s. travel <= 50/3 mm on class C 40 (proxy)", &rms_c),
        ("r.m.s. travel <= 50/3 mm on class E 40 (proxy)", &rms_e),
        ("peak travel <= 50 mm on class E 40 (time domain)", &peak),
    ] {
        let (k5, c5) = (o.value("k5")?, o.value("c5")?);
        let mut impacts = Vec::new();
        let mut vdvs = Vec::new();
        for n in worst {
            let (_, with) = simulate_seat(k5, c5, Design::Passive, assumed, pick(n)?, None)?;
            let i = with.stops()[0].contacts;
            impacts.push(i.to_string());
            vdvs.push(format!("{:.2}", row(&with, i)?.vdv));
        }
        println!(
            "| {label} | {k5:.0} | {c5:.1} | {:.4} | {:.1} | {} | {} |",
            o.objective(),
            1e3 * peak_of.peak(o.model())?,
            impacts.join(" / "),
            vdvs.join(" / ")
        );
    }
    let mut table3 = RideRms::new(&road_c, "seat_acc").weighted(Weighting::Wk);
    Criterion::<VehicleCrew>::prepare(&mut table3, &free, &[])?;
    let table3 = Criterion::<VehicleCrew>::evaluate(&mut table3, &free, &[])?.value;
    println!("\nTable 3 seat: seat a_w = {table3:.4} m/s^2 on class C at 40 km/h");
    println!("proxy, class C: {}", describe(&rms_c)?);
    println!("proxy, class E: {}", describe(&rms_e)?);
    println!("peak,  class E: {} ({peak_seconds:.1} s)", describe(&peak)?);
    if let Some((without, with)) = bump_plot {
        let t: Vec<f64> = with.time().iter().copied().collect();
        let stroke = 1e3 * base.stroke;
        let impacts: Vec<Marker> = with
            .events()
            .iter()
            .filter(|e| e.kind == ContactKind::Contact)
            .map(|e| {
                let k = ((e.time * FS).round() as usize).min(t.len() - 1);
                Marker {
                    label: "impact",
                    at: (
                        e.time,
                        1e3 * with.output("seat_travel").map_or(0.0, |d| d[k]),
                    ),
                }
            })
            .collect();
        let bands = [Band {
            label: "stroke +-50 mm",
            from: -stroke,
            to: stroke,
        }];
        let chart = Chart {
            bands: &bands,
            markers: &impacts,
            ..Chart::new(
                "Seat travel on the paper's bump (Table 3 seat)",
                "time (s)",
                "seat travel y5 - y - xp theta (mm)",
            )
        };
        let curves = [
            Curve {
                name: "linear (no stops)",
                points: plot::points(&t, without.output("seat_travel")?, 1e3, 4000),
            },
            Curve {
                name: "with end-stops",
                points: plot::points(&t, with.output("seat_travel")?, 1e3, 4000),
            },
        ];
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map_or_else(|| PathBuf::from("target"), PathBuf::from);
        let path = plot::plot_dir(target.join("endstops"))?.join("bump_travel.svg");
        plot::lines(&path, &chart, &curves)?;
        println!("\nwrote {}", path.display());
    }
    println!("done in {:.1} s", started.elapsed().as_secs_f64());
    Ok(())
}
