//! Printing and plots of the 9-DoF results (sections 1-3 of the output).

use std::path::{Path, PathBuf};

use lumped::models::{
    PAPER_BUMP_HEIGHT, PAPER_BUMP_LENGTH, PAPER_BUMP_SPEED, VehicleCrew, paper_bump,
    paper_vehicle as vehicle,
};
use lumped::plot::{self, Chart, Curve};

use crate::table::{Table, title};
use crate::{AnyResult, f4};

/// Natural frequency of the chassis the paper reports (Hz).
const PAPER_CHASSIS_HZ: f64 = 1.6731;
/// Natural frequency of the chassis of the earlier study the paper cites (Hz).
const EARLIER_CHASSIS_HZ: f64 = 1.2449;
/// Body parts, seat and chassis, as output names of `VehicleCrew`.
const BODY: [&str; 6] = [
    "head",
    "upper_torso",
    "lower_torso",
    "pelvis",
    "seat",
    "chassis",
];
/// Length of the bump record (s) and its sampling step (s).
const BUMP_RECORD: (f64, f64) = (10.0, 1e-3);
// ---------------------------------------------------------------- 9-DoF modes

pub fn print_modes(vehicle: &VehicleCrew) -> AnyResult<()> {
    title("1. Nine-DoF vehicle-crew model, Table 3 as printed: undamped modes");
    let mut t = Table::new(&["mode", "f (Hz)", "dominant", "energy share"]);
    for (i, m) in vehicle::undamped_modes(vehicle)?.iter().enumerate() {
        t.row(vec![
            format!("{}", i + 1),
            f4(m.hz),
            m.dominant.clone(),
            format!("{:.1} %", 100.0 * m.share),
        ]);
    }
    t.print();
    println!("\n  Damped modes (eigenvalues of [q; q'] state matrix)");
    let mut t = Table::new(&["pole", "wn (Hz)", "zeta"]);
    for (i, m) in vehicle::damped_modes(vehicle)?.iter().enumerate() {
        t.row(vec![
            format!("{}", i + 1),
            f4(m.wn_hz),
            format!("{:.3}", m.zeta),
        ]);
    }
    t.print();
    println!(
        "  zeta = 1 rows are real poles; the two at 0.0079 Hz are the chassis creeping on Cf = Cr = 1.043658e6 N s/m."
    );
    Ok(())
}

pub fn plot_mode_shapes(dir: &Path, vehicle: &VehicleCrew) -> AnyResult<PathBuf> {
    let path = dir.join("vehicle_mode_shapes.svg");
    plot::mode_shapes(
        &path,
        "First mode shapes of the 9-DoF vehicle-crew model",
        &lumped::modal::undamped_of(vehicle)?,
        &[0, 1, 2, 3],
    )?;
    Ok(path)
}

// ------------------------------------------------------ chassis investigation

pub fn print_chassis_investigation() -> AnyResult<()> {
    title("2. Chassis natural frequency: paper 1.6731 Hz, earlier study 1.2449 Hz");
    let mut t = Table::new(&[
        "reading of Table 3",
        "bounce",
        "pitch",
        "damped y-mode wn/zeta/wd",
        "damped theta-mode wn/zeta/wd",
        "peak |Y/a1|",
    ]);
    let damped = |d: Option<vehicle::Damped>| {
        d.map_or_else(
            || "none".to_owned(),
            |d| format!("{:.4} / {:.3} / {:.4}", d.wn_hz, d.zeta, d.wd_hz),
        )
    };
    for r in vehicle::readings() {
        let c = vehicle::chassis_modes(&r.model)?;
        t.row(vec![
            r.name.to_owned(),
            f4(c.bounce_hz),
            f4(c.pitch_hz),
            damped(c.bounce_damped),
            damped(c.pitch_damped),
            f4(c.frf_peak_hz),
        ]);
    }
    t.print();
    let swapped = vehicle::chassis_modes(&VehicleCrew::DEFAULT.with_suspension_values_swapped())?;
    let pct = |v: f64, r: f64| 100.0 * (v - r) / r;
    println!(
        "  (Hz; bounce, pitch: undamped modes dominated by y, theta; damped y-/theta-mode: the"
    );
    println!(
        "  oscillatory eigenvalue whose eigenvector has the largest y/theta share; peak: largest |Y/a1|)"
    );
    let (printed, swapped_model) = (
        VehicleCrew::DEFAULT,
        VehicleCrew::DEFAULT.with_suspension_values_swapped(),
    );
    println!("  As printed, Kf = 0.51905e5 N/m and Cf = 1.043658e6 N s/m give a static sag of");
    println!(
        "  m6 g / (Kf + Kr) = {:.2} m and a bounce damping ratio of {:.1}: the damper locks the suspension",
        static_sag(&printed),
        bounce_damping_ratio(&printed)
    );
    println!("  and the chassis oscillates only on the tyres (about 6 and 4.8 Hz).");
    println!(
        "  With the two values swapped (Kf = Kr = 1.043658e6, Cf = Cr = 51905) the sag is {:.3} m,",
        static_sag(&swapped_model)
    );
    println!(
        "  zeta {:.2}, and the chassis modes come near the printed figures:",
        bounce_damping_ratio(&swapped_model)
    );
    if let (Some(b), Some(p)) = (swapped.bounce_damped, swapped.pitch_damped) {
        println!(
            "    bounce {:.4} Hz undamped ({:+.1} % vs 1.6731), wn {:.4} Hz damped ({:+.1} %)",
            swapped.bounce_hz,
            pct(swapped.bounce_hz, PAPER_CHASSIS_HZ),
            b.wn_hz,
            pct(b.wn_hz, PAPER_CHASSIS_HZ)
        );
        println!(
            "    pitch  {:.4} Hz undamped ({:+.1} % vs 1.2449), wd {:.4} Hz damped ({:+.2} %)",
            swapped.pitch_hz,
            pct(swapped.pitch_hz, EARLIER_CHASSIS_HZ),
            p.wd_hz,
            pct(p.wd_hz, EARLIER_CHASSIS_HZ)
        );
    }
    println!("  No single reading reproduces 1.6731 Hz to four digits; see docs/validation.md.");
    Ok(())
}

/// Static deflection of the suspension under the chassis weight (m).
fn static_sag(v: &VehicleCrew) -> f64 {
    const G: f64 = 9.81; // Table 3
    v.m6 * G / (v.kf + v.kr)
}

/// Damping ratio of the chassis bounce on the suspension alone.
fn bounce_damping_ratio(v: &VehicleCrew) -> f64 {
    (v.cf + v.cr) / (2.0 * ((v.kf + v.kr) * v.m6).sqrt())
}

// ---------------------------------------------------------------- road bump

pub fn print_bump(dir: &Path, vehicle: &VehicleCrew) -> AnyResult<Vec<PathBuf>> {
    let bump = paper_bump(vehicle.l1 + vehicle.l2);
    let (height, length, speed) = (PAPER_BUMP_HEIGHT, PAPER_BUMP_LENGTH, PAPER_BUMP_SPEED);
    title("3. Road bump, Table 3 as printed");
    println!(
        "  a(t) = A/2 (1 - cos w t), 0 <= t <= 2 lambda/V: A = {height} m, lambda = {length} m, V = {speed} m/s"
    );
    println!(
        "  w = 2 pi V / lambda = {:.4} rad/s (paper 17.45), window {:.4} s = two bumps of {} m,",
        2.0 * std::f64::consts::PI * speed / length,
        2.0 * length / speed,
        length
    );
    println!(
        "  front wheel (a1) first, rear wheel (a2) alpha = (l1 + l2)/V = {:.4} s later (paper 0.45).",
        bump.delay(&bump.wheels()[1])
    );
    let record = vehicle::bump_response(vehicle, &bump, BUMP_RECORD.0, BUMP_RECORD.1)?;
    let stats = vehicle::peak_rms(&record, &BODY);
    let mut t = Table::new(&[
        "output",
        "peak |x| (mm)",
        "RMS x (mm)",
        "peak |a| (m/s^2)",
        "RMS a (m/s^2)",
    ]);
    for s in &stats {
        t.row(vec![
            s.name.clone(),
            format!("{:.2}", 1e3 * s.peak_disp),
            format!("{:.2}", 1e3 * s.rms_disp),
            format!("{:.2}", s.peak_acc),
            format!("{:.2}", s.rms_acc),
        ]);
    }
    t.print();
    println!(
        "  (absolute displacements from static equilibrium; RMS over {} s)",
        BUMP_RECORD.0
    );
    let chassis = stats.iter().find(|s| s.name == "chassis");
    let holds = chassis.is_some_and(|c| {
        stats
            .iter()
            .filter(|s| s.name != "chassis")
            .all(|s| s.peak_disp > c.peak_disp && s.peak_acc > c.peak_acc)
    });
    println!(
        "  Claim 'largest responses at the body parts, not the vehicle': {}",
        if holds { "holds" } else { "does not hold" }
    );
    Ok(vec![
        plot_bump(
            dir,
            &record,
            "",
            "bump_displacements.svg",
            1e3,
            "displacement (mm)",
        )?,
        plot_bump(
            dir,
            &record,
            "_acc",
            "bump_accelerations.svg",
            1.0,
            "acceleration (m/s^2)",
        )?,
    ])
}

fn plot_bump(
    dir: &Path,
    record: &vehicle::BumpRecord,
    suffix: &str,
    file: &str,
    scale: f64,
    y_label: &str,
) -> AnyResult<PathBuf> {
    let end = record
        .time
        .iter()
        .position(|&t| t > 3.0)
        .unwrap_or(record.time.len());
    let curves: Vec<Curve> = BODY
        .iter()
        .filter_map(|name| {
            let row = record
                .names
                .iter()
                .position(|n| *n == format!("{name}{suffix}"))?;
            let y: Vec<f64> = record.outputs.row(row).iter().copied().collect();
            Some(Curve {
                name,
                points: plot::points(&record.time[..end], &y[..end], scale, 1500),
            })
        })
        .collect();
    let chart = Chart::new(
        "Road bump: body parts, seat and chassis",
        "time t (s)",
        y_label,
    );
    let path = dir.join(file);
    plot::lines(&path, &chart, &curves)?;
    Ok(path)
}
