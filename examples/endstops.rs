//! Does the seat bottom out? The nine-DoF crew model with end-stops on the
//! seat mount (`VehicleCrewWithStops`: +-50 mm of stroke, an elastomer
//! buffer beyond), simulated exactly with `simulate::piecewise`, against the
//! same vehicle without stops: on the paper's bump and on ISO 8608 class C,
//! D and E roads at 20 and 40 km/h, for the Table 3 seat and the optimised
//! soft seat of `docs/comfort.md`.
//!
//! Printed per case: the Wk-weighted seat-surface acceleration's VDV, MTVV
//! (1 s linear running r.m.s.) and crest factor (ISO 2631-1), the peak seat
//! travel and the number of impacts. Drawn: the travel on the bump with the
//! stroke band and the impacts, `target/endstops/bump_travel.svg`.
//!
//! ```text
//! cargo run --release --example endstops
//! ```

#[path = "common/plots.rs"]
mod plots;

use lumped::comfort::{Exposure, RunningRms, Weighting};
use lumped::models::{VehicleCrew, VehicleCrewWithStops, paper_bump};
use lumped::nalgebra::DMatrix;
use lumped::road::{Iso8608, Profile};
use lumped::simulate::{self, ContactKind, PiecewiseResponse};
use plots::{Band, Chart, Curve, Marker};

/// Sampling rate of every record (Hz).
const FS: f64 = 2000.0;
/// Length of the random-road records (s).
const ROAD_SECONDS: f64 = 60.0;
/// Length of the bump record (s).
const BUMP_SECONDS: f64 = 4.0;

/// The seat suspension of a design: `(name, k5, c5)`.
const SEATS: [(&str, f64, f64); 2] = [
    ("Table 3 seat", 18_000.0, 200.0),
    // the seat optimisation's optimum for class C at 40 km/h (docs/comfort.md)
    ("optimised seat", 5_000.0, 302.4),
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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let base = VehicleCrewWithStops::DEFAULT.with_suspension_values_swapped();
    let l = base.l1 + base.l2;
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
        "| seat | road | VDV free | VDV stops | MTVV free | MTVV stops | crest free | crest stops | travel free (mm) | travel stops (mm) | impacts |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut bump_plot = None;
    for (seat, k5, c5) in SEATS {
        let stopped = VehicleCrewWithStops { k5, c5, ..base };
        let free = VehicleCrew::DEFAULT.with_suspension_values_swapped();
        let free = VehicleCrew { k5, c5, ..free };
        for (name, inputs) in &cases {
            let with = simulate::piecewise(&stopped, 1.0 / FS, inputs)?;
            let without = simulate::piecewise(&free, 1.0 / FS, inputs)?;
            let a = row(&without, 0)?;
            let b = row(&with, with.stops()[0].contacts)?;
            println!(
                "| {seat} | {name} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} | {:.1} | {:.1} | {:.1} | {} |",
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
                "bump_travel.svg",
                "Seat travel on the paper's bump (Table 3 seat)",
                "time (s)",
                "seat travel y5 - y - xp theta (mm)",
            )
        };
        let curves = [
            Curve {
                name: "linear (no stops)",
                points: plots::points(&t, without.output("seat_travel")?, 1e3, 4000),
            },
            Curve {
                name: "with end-stops",
                points: plots::points(&t, with.output("seat_travel")?, 1e3, 4000),
            },
        ];
        let path = plots::draw(&plots::plot_dir("endstops")?, &chart, &curves)?;
        println!("\nwrote {}", path.display());
    }
    Ok(())
}
