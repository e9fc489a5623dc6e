//! Printing and plots of the crew-seat results (sections 4-5 of the output).

use std::path::{Path, PathBuf};

use lumped::models::{CrewSeat, paper_seat as seat};
use lumped::nalgebra::{Complex, DMatrix};
use lumped::plot::{self, Chart, Curve};

use crate::table::{Table, title};
use crate::{AnyResult, complex};

/// The gain of Fig. 5, in units of 1e7.
const PAPER_GAIN: [f64; 5] = [0.1414, 0.0000, 2.5219, 0.0033, 5.7996];

// ---------------------------------------------------------------- crew seat

fn gain_row(name: &str, k: &DMatrix<f64>, scale: f64, digits: usize) -> Vec<String> {
    std::iter::once(name.to_owned())
        .chain(k.iter().map(|v| format!("{:.digits$}", v / scale)))
        .collect()
}

pub fn print_seat(dir: &Path, seat: &CrewSeat) -> AnyResult<Vec<PathBuf>> {
    let design = seat::paper_design(seat)?;
    title("4. Two-DoF crew seat: the paper's pole-placement design (Fig. 5)");
    println!(
        "  ZOH at Ts = {} s; zeros of u -> U1 - U2 (paper: -0.9477, 0.9984 +- 0.0177i)",
        seat::TS
    );
    let mut t = Table::new(&["zero", "paper's realization", "generated model"]);
    for (i, (a, b)) in design.zeros.iter().zip(&design.zeros_generated).enumerate() {
        t.row(vec![format!("z{}", i + 1), complex(a), complex(b)]);
    }
    t.print();
    println!("\n  Gain K (u = -K x), requested poles: the three zeros, 0.9992, 0.5");
    let mut t = Table::new(&["", "k1", "k2", "k3", "k4", "k5"]);
    t.row(
        std::iter::once("Fig. 5 (1.0e+07 *)".to_owned())
            .chain(PAPER_GAIN.iter().map(|v| format!("{v:.4}")))
            .collect(),
    );
    t.row(gain_row(
        "reproduced (1.0e+07 *)",
        &design.gain_tutorial,
        1e7,
        4,
    ));
    t.row(gain_row("reproduced (full)", &design.gain_tutorial, 1.0, 1));
    t.row(gain_row("physical K_t T", &design.gain_transformed, 1.0, 1));
    t.row(gain_row("physical, placed", &design.gain_direct, 1.0, 1));
    t.print();
    let printed = design
        .gain_tutorial
        .iter()
        .zip(PAPER_GAIN)
        .all(|(k, p)| ((k / 1e7 * 1e4).round() - p * 1e4).abs() < 0.5);
    println!(
        "  Every printed digit of K reproduced: {}",
        if printed { "yes" } else { "NO" }
    );
    println!(
        "  Paper's states: those of its realization; physical states [U1, U2, v1, v2, xi] with v = q' + M^-1 Cw w"
    );
    println!(
        "  (v1 = U1', v2 = U2' - (Cus/mus) U). |A_t T - T A| = {:.1e}; K_t T vs placed: {:.1e} relative.",
        design.similarity_residual,
        relative(&design.gain_transformed, &design.gain_direct)
    );
    let show = |p: &[Complex<f64>]| p.iter().map(complex).collect::<Vec<_>>().join(", ");
    println!(
        "  Requested poles:                     {}",
        show(&design.poles)
    );
    println!(
        "  Closed-loop poles (generated model): {}",
        show(&design.closed_loop)
    );

    let passive = seat::floor_step(seat, None)?;
    let paper = seat::floor_step(seat, Some(&design.gain_direct))?;
    let lqr = seat::lqr_design(seat, &seat::BRYSON)?;
    let optimal = seat::floor_step(seat, Some(&lqr.gain))?;
    print_lqr(&lqr, &design)?;
    print_comparison(&[
        ("passive", &passive),
        ("paper (placement)", &paper),
        ("DLQR", &optimal),
    ]);
    Ok(vec![
        plot_steps(
            dir,
            &[
                ("passive", &passive),
                ("paper (placement)", &paper),
                ("DLQR", &optimal),
            ],
        )?,
        plot_force(dir, &[("paper (placement)", &paper), ("DLQR", &optimal)])?,
    ])
}

fn relative(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

fn print_lqr(lqr: &seat::LqrDesign, design: &seat::PaperDesign) -> AnyResult<()> {
    title("5. DLQR with integral action vs the paper's design");
    let w = &seat::BRYSON;
    println!(
        "  Bryson weights on [U1, U2, v1, v2, xi]: Q = c'c/{:.0e}^2 + e5 e5'/{:.0e}^2, R = 1/{:.0}^2, c = [1 -1 0 0 0]",
        w.travel, w.integral, w.force
    );
    println!(
        "  (travel 0.2 mm = the 2 % band, integral of travel 1e-5 m s, force 5 kN); Riccati residual {:.1e}",
        lqr.residual
    );
    let mut t = Table::new(&["", "k1", "k2", "k3", "k4", "k5"]);
    t.row(gain_row("paper (placement)", &design.gain_direct, 1.0, 1));
    t.row(gain_row("DLQR", &lqr.gain, 1.0, 1));
    t.print();
    let poles: Vec<String> = lqr.closed_loop.iter().map(complex).collect();
    println!("  DLQR closed-loop poles: {}", poles.join(", "));
    Ok(())
}

fn print_comparison(records: &[(&str, &seat::StepRecord)]) {
    println!(
        "\n  Floor step of {} m, output U1 - U2; requirement: overshoot < 5 % of the step, settling < 5 s",
        seat::STEP
    );
    let mut t = Table::new(&[
        "design",
        "peak |U1-U2| (mm)",
        "overshoot (% of step)",
        "settling 2 % (s)",
        "settling 5 % (s)",
        "peak |u| (N)",
        "requirements",
    ]);
    let time = |t: Option<f64>| t.map_or_else(|| "never".to_owned(), |t| format!("{t:.4}"));
    for (name, r) in records {
        t.row(vec![
            (*name).to_owned(),
            format!("{:.4}", 1e3 * r.info.peak().abs()),
            format!("{:.2}", r.info.overshoot_percent()),
            time(r.info.settling_time()),
            time(r.settle_5),
            format!("{:.1}", r.peak_force()),
            if seat::meets_requirements(r) {
                "met"
            } else {
                "not met"
            }
            .to_owned(),
        ]);
    }
    t.print();
    println!("  (settling 0: the response never leaves the band)");
    println!(
        "  The paper's 'less than 0.004 m' matches its design's peak for a 0.1 m step (10 x the above)."
    );
}

fn plot_steps(dir: &Path, records: &[(&str, &seat::StepRecord)]) -> AnyResult<PathBuf> {
    let curves: Vec<Curve> = records
        .iter()
        .map(|(name, r)| Curve {
            name,
            points: plot::points(&r.time, &r.travel, 1e3, 2000),
        })
        .collect();
    let chart = Chart::new(
        "Crew seat: travel U1 - U2 after a 0.01 m floor step",
        "time t (s)",
        "seat travel U1 - U2 (mm)",
    );
    let path = dir.join("seat_step_travel.svg");
    plot::lines(&path, &chart, &curves)?;
    Ok(path)
}

fn plot_force(dir: &Path, records: &[(&str, &seat::StepRecord)]) -> AnyResult<PathBuf> {
    let end = records.first().map_or(0, |(_, r)| {
        r.time.iter().position(|&t| t > 1.0).unwrap_or(r.time.len())
    });
    let curves: Vec<Curve> = records
        .iter()
        .map(|(name, r)| Curve {
            name,
            points: plot::points(&r.time[..end], &r.force[..end], 1.0, 2000),
        })
        .collect();
    let chart = Chart::new(
        "Crew seat: actuator force after a 0.01 m floor step",
        "time t (s)",
        "actuator force u (N)",
    );
    let path = dir.join("seat_step_force.svg");
    plot::lines(&path, &chart, &curves)?;
    Ok(path)
}
